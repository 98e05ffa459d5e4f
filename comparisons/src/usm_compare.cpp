// usm-compare: runs every model each scene names, compares them and writes the report.
//
//   usm-compare comparisons/scenes/reference.json --out out/report
//
// Output: report.md and summary.json in the output folder, one subfolder per scene with each
// model's files. Exit status (contracts.md): 0 every model run converged, 1 bad input, 2 a run did
// not converge or failed its admissibility check, 3 other errors (I/O, memory).
#include <usm/cli.hpp>
#include <usm/exit_status.hpp>
#include <usm/compare/harness.hpp>
#include <usm/results.hpp>

#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/mesh_cache.hpp>
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <set>

int main(int argc, char **argv)
{
#ifdef USM_HAVE_FEM_MODAL
  usm::fem::ParallelEnvironment mpi(argc, argv); // PETSc/SLEPc for the modal analyses
#endif
  return usm::run_guarded("usm-compare", [&]() -> int {
    usm::CommandLine cl;
    int              code = 0;
    if (!usm::parse_command_line(argc, argv, "usm-compare", "Runs the models a scene names and writes the validation report",
                                 true, cl, code, true))
      return code;
#ifdef USM_HAVE_FEM_MODAL
    usm::fem::set_mesh_cache_directory(cl.mesh_cache);
#endif
    const std::string out = cl.out_dir.empty() ? "out/report" : cl.out_dir;
    std::vector<usm::Scene> scenes;
    std::set<std::string>   names;
    for (const auto &f : cl.scene_files)
    {
      scenes.push_back(usm::load_scene(cl, f)); // all scenes are validated before anything runs
      // each scene writes into out/<name>: two scenes of one name would overwrite each other
      if (!names.insert(scenes.back().name).second)
        throw usm::SceneError(fmt::format("{}: key 'name': '{}' is also the name of an earlier scene on the command line",
                                          f, scenes.back().name));
    }
    usm::remove_stale_results(out, {"summary.json", "report.md"});
    std::vector<nlohmann::json> results;
    bool ok = true;
    for (const auto &s : scenes)
    {
      if (!cl.quiet)
        usm::progress(fmt::format("usm-compare: scene '{}' ({}), studies: {}", s.name, s.source_file, fmt::join(s.studies.names(), ", ")));
      usm::remove_stale_results(out + "/" + s.name, {"reduced/summary.json"});
      usm::compare::Options options;
      options.out_dir       = out + "/" + s.name;
      options.show_progress = !cl.quiet;
#ifdef USM_HAVE_FEM_PLANAR
      // the program's processes (usm-compare runs as one; the FE solves get its communicator)
      options.fem.communicator              = MPI_COMM_WORLD;
      options.fem.solver.newton.state_trace = cl.state_trace;
#endif
      results.push_back(usm::compare::compare_scene(s, options));
      ok = ok && results.back()["converged"].get<bool>();
    }
    usm::compare::write_report(results, out);
    if (!cl.quiet)
      usm::progress("usm-compare: report written to " + out + "/report.md");
    if (!ok)
    {
      std::cerr << "usm-compare: some model runs did not converge (see " << out << "/report.md)\n";
      return usm::exit_not_converged;
    }
    return usm::exit_success;
  });
}

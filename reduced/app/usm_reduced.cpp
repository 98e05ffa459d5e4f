// usm-reduced: the paper's reduced Bernoulli-Euler / Fourier-Galerkin contact model on a scene.
//
//   usm-reduced comparisons/scenes/reference.json --study speed_force --out out/ref
//
// Writes summary.json (contracts), CSV tables and PNG plots into the output folder. Exit status
// (contracts.md): 0 every study converged; 1 bad input; 2 a study did not converge or failed its
// admissibility check (marked "converged": false); 3 other errors (I/O, memory).
#include <usm/cli.hpp>
#include <usm/exit_status.hpp>
#include <usm/reduced/studies.hpp>
#include <usm/results.hpp>

#include <fmt/format.h>

#include <iostream>

int main(int argc, char **argv)
{
  return usm::run_guarded("usm-reduced", [&]() -> int {
    usm::CommandLine cl;
    int              code = 0;
    if (!usm::parse_command_line(argc, argv, "usm-reduced",
                                 "Reduced (Bernoulli-Euler, Fourier-Galerkin) stator-rotor contact model", false, cl, code))
      return code;
    const usm::Scene scene = usm::load_scene(cl, cl.scene_files.front());
    if (!scene.reduced)
      throw usm::SceneError(scene.source_file + ": key 'models.reduced': the scene does not name the reduced model");
    usm::require_study_run_by(cl, scene, "usm-reduced", usm::reduced::studies_run());
    const std::string out = usm::output_directory(cl, scene);
    usm::remove_stale_results(out, {"summary.json"});
    if (!cl.quiet)
      usm::progress(fmt::format("usm-reduced: scene '{}' ({}), N = {}, studies: {}", scene.name, scene.source_file,
                                scene.reduced->harmonics, fmt::join(scene.studies.names(), ", ")));
    nlohmann::json summary = usm::reduced::run_reduced_studies(scene, out, !cl.quiet);
    summary["inputs"] = nlohmann::json::parse(scene.resolved_json);
    usm::write_json(out + "/summary.json", summary);
    if (!summary["converged"].get<bool>())
    {
      std::cerr << "usm-reduced: some studies did not converge (see " << out << "/summary.json)\n";
      return usm::exit_not_converged;
    }
    if (!cl.quiet)
      usm::progress(fmt::format("usm-reduced: done in {:.2f} s, results in {}", summary["wall_time_s"].get<double>(), out));
    return usm::exit_success;
  });
}

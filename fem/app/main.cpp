// usm-fem SCENE [--set K=V]... [--out DIR] [--study NAME] [--mesh-cache DIR] [--state-trace]
// Runs the scene's FE studies (planar steady contact; modal analyses when built with
// fem/modal) and writes summary.json (contracts.md), CSVs and VTU into the output folder.
// Sample: usm-fem comparisons/scenes/reference.json --set models.fem.degree=2
//           --set models.fem.cells_per_wavelength=256 --set models.fem.plane_condition=strain
//           --set models.fem.layer_model=foundation --study normal_contact --out out/fem-ref
// Under mpirun -np N every rank runs the planar studies and the sparse direct solves are
// distributed (PETSc, MUMPS); rank 0 writes the results.
// Exit status (contracts.md): 0 ok, 1 bad input, 2 a study did not converge or failed its
// admissibility check, 3 other errors (I/O, memory).
#include <usm/cli.hpp>
#include <usm/exit_status.hpp>
#include <usm/fem/planar.hpp>
#include <usm/results.hpp>
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/mesh_cache.hpp>
#include <usm/fem/modal.hpp>
#endif
#ifdef USM_HAVE_FEM_ANNULAR
#include <usm/fem/annular.hpp>
#endif

#include <deal.II/base/mpi.h>

#include <fmt/format.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <iostream>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  // every rank runs the planar studies (their direct solves are distributed by PETSc/MUMPS);
  // rank 0 alone writes files and progress, and runs the modal analyses (serial SLEPc)
  usm::set_writer(rank == 0);
  int status = usm::run_guarded(
    "usm-fem",
    [&]() -> int {
      usm::CommandLine cl;
      int              exit_code = 0;
      if (!usm::parse_command_line(argc, argv, "usm-fem",
                                   "Planar FE model of the stator-rotor contact of traveling-wave "
                                   "ultrasonic motors (steady state in the wave frame)",
                                   false, cl, exit_code, true))
        return exit_code;
#ifdef USM_HAVE_FEM_MODAL
      usm::fem::set_mesh_cache_directory(cl.mesh_cache);
#endif
      // the program's phases: deal.II's TimerOutput (rank 0's wall times), its table on stderr
      // unless --quiet, the same numbers in summary.json's phase_wall_time_s; the whole run's wall
      // time from deal.II's Timer (TimerOutput keeps its total to itself)
      const dealii::Timer program_timer;
      dealii::ConditionalOStream pcout(std::cerr, rank == 0 && !cl.quiet);
      dealii::TimerOutput        timer(pcout, dealii::TimerOutput::never, dealii::TimerOutput::wall_times);
      usm::Scene scene = usm::load_scene(cl, cl.scene_files[0]);
      if (!scene.fem)
        throw usm::SceneError(scene.source_file + ": key 'models.fem': the scene has no models.fem section");
      std::vector<std::string> runs = usm::fem::studies_run();
#ifdef USM_HAVE_FEM_ANNULAR
      runs.push_back("annular");
#endif
      usm::require_study_run_by(cl, scene, "usm-fem", runs);
      const std::string out = usm::output_directory(cl, scene);
      usm::remove_stale_results(out, {"summary.json"});
      if (!cl.quiet)
        usm::progress(fmt::format("usm-fem: scene '{}' -> {}; studies: {}; {} MPI process(es)", scene.name, out,
                                  fmt::join(scene.studies.names(), ", "),
                                  dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)));
      // models.fem.modulus_calibration = free_frequency: every FE study (planar and modal) runs with
      // the stator modulus factor that puts the 2D strip's free k-mode on the beam's free frequency
      // (issue 11); the modal study of the original scene calibrates and reports it itself
      const usm::Scene original = scene;
      nlohmann::json   calibration;
#ifdef USM_HAVE_FEM_MODAL
      if (scene.fem->modulus_calibration == "free_frequency")
      {
        if (!cl.quiet)
          usm::progress("usm-fem: calibrating the stator modulus factor to the beam's free frequency");
        usm::fem::ModulusCalibration c{};
        const dealii::TimerOutput::Scope phase(timer, "modulus calibration");
        scene = usm::fem::with_calibrated_modulus(scene, usm::fem::beam_free_frequency_hz(scene), &c);
        calibration = {{"calibrated_modulus_factor", c.factor}, {"scene_modulus_factor", original.motor.stator.modulus_factor},
                       {"target_hz", c.target_hz}, {"achieved_hz", c.achieved_hz}, {"iterations", c.iterations}};
      }
#else
      if (scene.fem->modulus_calibration != "none")
        throw usm::SceneError(scene.source_file + ": key 'models.fem.modulus_calibration': needs usm-fem built with fem/modal");
#endif
      // the program's settings of every planar solve: its processes, verbosity, debugging aids
      usm::fem::SolveOptions solve;
      solve.verbose                   = !cl.quiet;
      solve.communicator              = MPI_COMM_WORLD;
      solve.solver.newton.state_trace = cl.state_trace;
      nlohmann::json summary;
      {
        const dealii::TimerOutput::Scope phase(timer, "planar studies");
        summary = usm::fem::run_planar_studies(scene, out, solve);
      }
      if (!calibration.is_null())
        summary["modulus_calibration"] = calibration;
#ifdef USM_HAVE_FEM_ANNULAR
      // every rank: the harmonics are distributed over the ranks (issue 14); rank 0 writes
      if (scene.studies.annular)
      {
        const std::size_t mark = usm::output_mark();
        try
        {
          const dealii::TimerOutput::Scope phase(timer, "annular study");
          summary["annular"] = usm::fem::run_annular_study(original, out, !cl.quiet, MPI_COMM_WORLD);
        }
        catch (const usm::NotConvergedError &e)
        {
          // exit 2: a summary that only says so, no result of this run beside it (README)
          usm::discard_outputs_since(mark);
          if (rank == 0)
            usm::write_json(out + "/summary.json", {{"scene", scene.name}, {"model", "fem"}, {"converged", false},
                                                   {"failure", std::string("annular: ") + e.what()}});
          throw;
        }
      }
#endif
      if (rank == 0)
      {
#ifdef USM_HAVE_FEM_MODAL
        if (scene.studies.modal)
        {
          const dealii::TimerOutput::Scope phase(timer, "modal study");
          summary["modal"] = usm::fem::run_modal_study(original, out, !cl.quiet, MPI_COMM_WORLD);
        }
#else
        if (scene.studies.modal)
          summary["not_run"].push_back("modal: usm-fem was built without fem/modal");
#endif
        summary["mpi_processes"] = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
        summary["phase_wall_time_s"] = timer.get_summary_data(dealii::TimerOutput::total_wall_time);
        timer.print_summary();
        summary["wall_time_s"] = program_timer.wall_time();
        summary["peak_memory_mib"] = usm::peak_memory_mib(); // rank 0's
        usm::write_json(out + "/summary.json", summary);
        if (!cl.quiet)
          usm::progress("usm-fem: wrote " + out + "/summary.json");
      }
      return usm::exit_success;
    },
    rank == 0);
  // the contract's status on every rank: the worst one
  status = dealii::Utilities::MPI::max(status, MPI_COMM_WORLD);
  return status;
}

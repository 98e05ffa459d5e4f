// Timing printout (not a test): the free-stator eigenpair of the reference scene on its reference
// mesh (mesh from the cache, assembly, SLEPc shift-invert, classification), repeated; then the
// spectra of the three periodic cells and of the axisymmetric stator.
//   bench_fem_modal [SCENE] [--study OUT_DIR]
#include <usm/fem/modal.hpp>
#include <usm/scene.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

using namespace usm::fem;

int main(int argc, char **argv)
{
  ParallelEnvironment env(argc, argv);
  std::string scene_file = std::string(USM_SCENE_DIR) + "/reference.json", study_dir;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--study" && i + 1 < argc)
      study_dir = argv[++i];
    else
      scene_file = argv[i];
  const usm::Scene scene = usm::load_scene(scene_file);

  const PeriodicCellProblem free_problem = periodic_cell_problem(scene, PeriodicCellProblem::Partner::none);
  double best = 1e300, best_solve = 1e300, sum = 0;
  const int repetitions = 5;
  PeriodicCellResult r;
  for (int i = 0; i < repetitions; ++i)
  {
    r = solve_periodic_cell(free_problem);
    best       = std::min(best, r.wall_time_s);
    best_solve = std::min(best_solve, r.solve_time_s);
    sum += r.wall_time_s;
  }
  std::cout << "free stator eigenpair (" << r.n_dofs << " DoFs, degree " << free_problem.degree << ", "
            << free_problem.cells_per_wavelength << " x " << free_problem.stator_cells << " cells): "
            << "wall " << best << " s best, " << sum / repetitions << " s mean of " << repetitions
            << "; SLEPc solve " << best_solve << " s; f = " << r.frequency_symmetric_hz() << " Hz\n";

  const char *names[] = {"free", "rigid rotor, full contact", "flexible rotor, full contact"};
  for (const auto partner : {PeriodicCellProblem::Partner::none, PeriodicCellProblem::Partner::rigid,
                             PeriodicCellProblem::Partner::flexible})
  {
    const PeriodicCellResult c = solve_periodic_cell(periodic_cell_problem(scene, partner));
    std::cout << names[int(partner)] << ": " << c.n_dofs << " DoFs, beam estimate "
              << std::sqrt(c.beam_estimate_omega2) / (2 * M_PI) << " Hz, " << c.wall_time_s << " s\n";
    for (unsigned int i = 0; i < c.modes.size(); ++i)
      std::cout << "  " << c.modes[i].frequency_hz << " Hz  score " << c.modes[i].bending_score << "  cos "
                << c.modes[i].cos_share << "  residual " << c.modes[i].residual
                << (i == c.symmetric ? "  <- symmetric" : "") << (i == c.antisymmetric ? "  <- antisymmetric" : "")
                << "\n";
  }
  const AxisymmetricResult a = solve_axisymmetric(axisymmetric_problem(scene));
  std::cout << "axisymmetric n = " << scene.motor.n_waves << ": " << a.n_dofs << " DoFs, " << a.wall_time_s
            << " s, radial profile ratio " << a.radial_profile_ratio << "\n";
  for (unsigned int i = 0; i < a.modes.size(); ++i)
    std::cout << "  " << a.modes[i].frequency_hz << " Hz  shares r/theta/z " << a.component_shares[i][0] << " "
              << a.component_shares[i][1] << " " << a.component_shares[i][2]
              << (i == a.operational ? "  <- operational" : "") << "\n";
  if (!study_dir.empty())
    std::cout << run_modal_study(scene, study_dir).dump(1) << "\n";
}

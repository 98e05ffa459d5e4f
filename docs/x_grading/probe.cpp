// Measurement driver of docs/x_grading.md (not a test, not a product program): on a scene with
// dotted overrides key=value (those of usm-fem's --set), the FE normal contact, the stick/slip operating point at
// --probe V (m/s) and, with --no-load, the no-load speed (speed_force_study with 2 points up to the
// no-load speed); with --jumps, the resonance's jump frequencies (jump_frequencies_study: the sweeps
// to their first turning point); one JSON line on stdout with the values and the wall times. A
// scene with models.fem.modulus_calibration = free_frequency is calibrated on its own mesh first;
// --calibrate-to HZ calibrates it on its own mesh to HZ instead (the radial variation's rows: the
// annulus's free frequency, from the factor the overrides give).
//   x_grading_probe SCENE [--probe V] [--no-load] [--jumps up|down|both] [--calibrate-to HZ] [--samples FILE]
//                   [key=value...]   (overrides as usm-fem's --set: a bare word is a string)
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/modal.hpp>
#include <usm/fem/planar.hpp>
#include <usm/cli.hpp>
#include <usm/exit_status.hpp>
#include <usm/scene.hpp>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char **argv)
{
  usm::fem::ParallelEnvironment env(argc, argv);
  // the exit-code contract (contracts.md): bad input 1 (naming the key and the file), a solve that
  // does not converge 2, anything else 3; never an uncaught exception
  return usm::run_guarded("x_grading_probe", [&]() -> int {
  using nlohmann::json;
  using Clock = std::chrono::steady_clock;
  auto since  = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  // the command line by CLI11, as the programs' (usm::parse_arguments: --help 0, errors 1)
  CLI::App    app{"Measurement driver of docs/x_grading.md (FE normal contact, operating point, no-load speed, jumps)",
               "x_grading_probe"};
  std::string scene_file, samples_file, jump_sides;
  std::vector<std::string> assignments;
  double      probe = NAN, calibrate_to_hz = NAN;
  bool        no_load = false;
  app.add_option("scene", scene_file, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  app.add_option("overrides", assignments, "dotted scene keys KEY=VALUE, as usm-fem's --set");
  app.add_option("--probe", probe, "the stick/slip operating point at this rotor speed v_r [m/s]");
  app.add_flag("--no-load", no_load, "the no-load speed (speed_force_study with 2 points)");
  app.add_option("--jumps", jump_sides, "the resonance's jump frequencies")->check(CLI::IsMember({"up", "down", "both"}));
  app.add_option("--calibrate-to", calibrate_to_hz, "calibrate the stator modulus on this mesh to this free frequency [Hz]");
  app.add_option("--samples", samples_file, "write the operating point's F_N, F_T, u, v_rel and state per sample (CSV)");
  if (int exit_code = 0; !usm::parse_arguments(app, argc, argv, exit_code))
    return exit_code;
  const bool jumps = !jump_sides.empty(), jump_up = jumps && jump_sides != "down", jump_down = jumps && jump_sides != "up";
  std::vector<usm::Override> overrides;
  for (const auto &a : assignments)
    overrides.push_back(usm::parse_override(a));
  // the FE's settings only: the scene's reduced section is not read (its keys need not be valid here)
  std::ifstream in(scene_file);
  json          j;
  try
  {
    in >> j;
  }
  catch (const json::parse_error &e)
  {
    throw usm::InputError(scene_file + ": not JSON: " + e.what());
  }
  if (j.contains("models") && j["models"].is_object())
    j["models"].erase("reduced");
  const usm::Scene given = usm::parse_scene(j.dump(), scene_file, overrides);
  const usm::Scene scene = std::isfinite(calibrate_to_hz) ? usm::fem::with_calibrated_modulus(given, calibrate_to_hz)
                           : given.fem->modulus_calibration == "free_frequency"
                             ? usm::fem::with_calibrated_modulus(given, usm::fem::beam_free_frequency_hz(given))
                             : given;
  usm::fem::SolveOptions o;
  o.verbose = false;
  json out  = {{"degree", scene.fem->degree},
               {"modulus_factor", scene.motor.stator.modulus_factor},
               {"cells", scene.fem->cells_per_wavelength},
               {"stator_cells", scene.fem->stator_cells_through_height},
               {"fraction", scene.fem->contact_half_cell_fraction},
               {"top_ratio", scene.fem->stator_top_cell_ratio}};
  auto t0 = Clock::now();
  const auto n = usm::fem::normal_contact_study(scene, o);
  out["t_normal_s"] = since(t0);
  out["converged"]  = n.converged;
  out["n_dofs"]     = n.n_dofs;
  if (!n.converged)
  {
    out["failure"] = n.failure;
    std::cout << out.dump() << std::endl;
    return 2;
  }
  out["alpha"] = n.alpha, out["b_m"] = n.b_m, out["c_m"] = n.c_m, out["moment_amplitude_n"] = n.moment_amplitude_n;
  out["entry_normal_force_n_m"] = n.entry_normal_force_n_m;
  if (std::isfinite(probe))
  {
    usm::Scene st                      = scene;
    st.operating_point.rotor_speed_m_s = probe;
    t0                                 = Clock::now();
    const auto t                       = usm::fem::operating_point_study(st, o);
    out["t_operating_point_s"]         = since(t0); // normal contact and stick/slip, one model
    out["operating_point_converged"]   = t.converged;
    if (t.converged)
      out["motor_force_n"] = t.tangential.motor_force_n;
    if (t.converged && !samples_file.empty())
    {
      std::ofstream f(samples_file);
      f.precision(17);
      f << "x_m,normal_force_n_m,tangential_force_n_m,layer_tip_displacement_m,relative_velocity_m_s,state\n";
      for (const auto &r : t.tangential.samples)
        f << r[0] << ',' << r[1] << ',' << r[2] << ',' << r[3] << ',' << r[4] << ',' << r[5] << '\n';
    }
  }
  if (no_load)
  {
    t0            = Clock::now();
    const auto sf = usm::fem::speed_force_study(scene, o, 2, 1.0);
    out["t_no_load_s"] = since(t0);
    if (sf.converged)
      out["stall_force_n"] = sf.stall_force_n;
    if (sf.converged && sf.drives_at_stall)
      out["no_load_speed_m_s"] = sf.no_load_speed_m_s;
  }
  if (jumps)
  {
    t0            = Clock::now();
    const auto jf = usm::fem::jump_frequencies_study(scene, jump_up, jump_down, o);
    out["t_jumps_s"] = since(t0);
    out["jumps_converged"] = jf.converged;
    out["sweep_up_jump_hz"] = std::isfinite(jf.sweep_up_jump_hz) ? json(jf.sweep_up_jump_hz) : json(nullptr);
    out["sweep_down_jump_hz"] = std::isfinite(jf.sweep_down_jump_hz) ? json(jf.sweep_down_jump_hz) : json(nullptr);
    out["sweep_up_end"] = jf.sweep_up_end, out["sweep_down_end"] = jf.sweep_down_end, out["jump_steps"] = jf.steps;
  }
  std::cout << out.dump() << std::endl;
  return 0;
  });
}

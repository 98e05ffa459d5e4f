// Measurement driver of docs/x_grading.md (not a test, not a product program): on a scene with
// dotted overrides key=value (numbers), the FE normal contact, the stick/slip operating point at
// --probe V (m/s) and, with --no-load, the no-load speed (speed_force_study with 2 points up to the
// no-load speed); with --jumps, the resonance's jump frequencies (jump_frequencies_study: the sweeps
// to their first turning point); one JSON line on stdout with the values and the wall times. A
// scene with models.fem.modulus_calibration = free_frequency is calibrated on its own mesh first;
// --calibrate-to HZ calibrates it on its own mesh to HZ instead (the radial variation's rows: the
// annulus's free frequency, from the factor the overrides give).
//   x_grading_probe SCENE [--probe V] [--no-load] [--jumps up|down|both] [--calibrate-to HZ] key=value...
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/modal.hpp>
#include <usm/fem/planar.hpp>
#include <usm/exit_status.hpp>
#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char **argv)
{
  usm::fem::ParallelEnvironment env(argc, argv);
  // the exit-code contract (contracts.md): bad input 1 (naming the key and the file), a solve that
  // does not converge 2, anything else 3; never an uncaught exception
  return usm::run_guarded("x_grading_probe", [&]() -> int {
  if (argc < 2)
    throw usm::InputError("usage: x_grading_probe SCENE [--probe V] [--no-load] [--jumps up|down|both] [--calibrate-to HZ] key=value...");
  using nlohmann::json;
  using Clock = std::chrono::steady_clock;
  auto since  = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  std::ifstream in(argv[1]);
  if (!in)
    throw usm::InputError(std::string(argv[1]) + ": cannot read the scene");
  json j;
  try
  {
    in >> j;
  }
  catch (const json::parse_error &e)
  {
    throw usm::InputError(std::string(argv[1]) + ": not JSON: " + e.what());
  }
  double probe   = NAN, calibrate_to_hz = NAN;
  bool   no_load = false, jumps = false, jump_up = false, jump_down = false;
  std::string samples_file; // --samples FILE: the operating point's F_N, F_T, u, v_rel, state per sample
  auto next = [&](int &a) -> std::string {
    if (a + 1 >= argc)
      throw usm::InputError(std::string(argv[a]) + ": a value must follow");
    return argv[++a];
  };
  auto number = [&](int &a) {
    const std::string opt = argv[a], v = next(a);
    try
    {
      return std::stod(v);
    }
    catch (const std::exception &)
    {
      throw usm::InputError(opt + " " + v + ": not a number");
    }
  };
  for (int a = 2; a < argc; ++a)
  {
    const std::string s = argv[a];
    if (s == "--probe")
      probe = number(a);
    else if (s == "--no-load")
      no_load = true;
    else if (s == "--jumps") // up, down or both
    {
      const std::string w = next(a);
      jump_up = w != "down", jump_down = w != "up", jumps = true;
    }
    else if (s == "--calibrate-to")
      calibrate_to_hz = number(a);
    else if (s == "--samples")
      samples_file = next(a);
    else
    {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw usm::InputError("'" + s + "': neither an option nor an override key=value");
      json      *node = &j;
      std::stringstream path(s.substr(0, eq));
      for (std::string k; std::getline(path, k, '.');)
        node = &(*node)[k];
      try
      {
        *node = json::parse(s.substr(eq + 1));
      }
      catch (const json::parse_error &)
      {
        throw usm::InputError("override '" + s + "': the value is not JSON (a string needs its quotes)");
      }
    }
  }
  j["models"].erase("reduced");
  const usm::Scene given = usm::parse_scene(j.dump(), argv[1]);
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

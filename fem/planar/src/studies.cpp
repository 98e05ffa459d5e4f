// The scene's FE planar studies -> summary.json, CSV, VTU (contracts.md, "Results").
#include <usm/admissibility.hpp>
#include <usm/derived.hpp>
#include <usm/exit_status.hpp>
#include <usm/fem/planar.hpp>
#include <usm/results.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace usm::fem
{
namespace
{
/// Winkler limit of the reduced model: rigid rotor, sinusoidal stator of amplitude w, elastic
/// point layer k_z: sin th - th cos th = (F_axial / n_w) k / (2 k_z w), c~ = th / k.
double winkler_contact_half_length(const Scene &scene, double w)
{
  const Derived d   = derive(scene);
  const double  rhs = scene.motor.axial_force_n / scene.motor.n_waves * d.k / (2 * d.k_z * w);
  if (rhs >= M_PI)
    return 0.5 * scene.motor.wavelength_m; // full contact
  return winkler_half_angle(rhs) / d.k;
}

/// A study's failure path: a failed solve takes back the outputs written since `mark` and leaves a
/// summary that only says so (nothing that looks converged), then throws.
struct FailurePath
{
  const std::string                    &out_dir;
  const Scene                          &scene;
  std::chrono::steady_clock::time_point t0;
  std::size_t                           mark;

  [[noreturn]] void fail(const std::string &what, const std::string &failure, const int iterations,
                         const std::vector<double> &history) const
  {
    discard_outputs_since(mark); // no CSV or PNG of the failed run beside the failure
    nlohmann::json summary;
    summary["wall_time_s"]      = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary["scene"]            = scene.name;
    summary["model"]            = "fem";
    summary["converged"]        = false;
    summary["failure"]          = what + ": " + failure;
    summary["iterations"]       = iterations;
    summary["residual_history"] = history;
    write_json(out_dir + "/summary.json", summary);
    throw NotConvergedError("fem planar " + what + ": " + failure);
  }
  /// a Newton solve: its iterations and residual history go into the failure's summary
  void require(const std::string &what, const NormalContactResult &r) const
  {
    if (!r.converged)
      fail(what, r.failure, r.iterations, r.residual_history);
  }
  /// a sequence of solves (speed-force, resonance): its failure names the point
  template <typename SequenceResult>
  void require(const std::string &what, const SequenceResult &r) const
  {
    if (!r.converged)
      fail(what, r.failure, 0, {});
  }
};

Table tangential_table(const NormalContactResult &r)
{
  Table t({"x_m", "normal_force_n_m", "tangential_force_n_m", "layer_tip_displacement_m", "relative_velocity_m_s",
           "state"});
  for (const auto &s : r.tangential.samples)
    t.add({s[0], s[1], s[2], s[3], s[4], s[5]});
  return t;
}
} // namespace

/// Power balance per wavelength (NaN where the model does not compute it: null in JSON).
nlohmann::json power_balance_json(const PowerBalance &p)
{
  auto v = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"excitation_w", v(p.excitation)},
          {"stator_to_layer_normal_w", v(p.stator_to_layer_normal)},
          {"stator_to_layer_tangential_w", v(p.stator_to_layer_tangential)},
          {"normal_damping_w", v(p.normal_damping)},
          {"normal_relaxation_w", v(p.normal_relaxation)},
          {"output_w", v(p.output)},
          {"friction_w", v(p.friction)},
          {"tangential_damping_w", v(p.tangential_damping)},
          {"tangential_relaxation_w", v(p.tangential_relaxation)},
          {"note", "per wavelength, lab frame; the stator's balance (excitation = stator_to_layer_*) for every layer and rotor, "
                   "the layer's terms for the point layer on a rigid rotor only"}};
}

nlohmann::json tangential_contact_json(const NormalContactResult &r)
{
  const TangentialResult &t = r.tangential;
  nlohmann::json zones = nlohmann::json::array();
  for (const auto &z : t.subzones)
    zones.push_back({{"x_upstream_m", z.x_upstream}, {"x_downstream_m", z.x_downstream},
                     {"state", z.state == 0 ? "stick" : z.state > 0 ? "slip+" : "slip-"}});
  return {{"rotor_speed_m_s", t.rotor_speed_m_s},
          {"motor_force_n", t.motor_force_n},
          {"tangential_force_integral_n", t.tangential_force_integral_n},
          {"stator_reaction_n", t.stator_reaction_n},
          {"rotor_reaction_n", t.rotor_reaction_n},
          {"rotor_surface_speed_peak_m_s", t.rotor_surface_speed_peak_m_s},
          {"rotor_beam_surface_speed_peak_m_s", t.rotor_beam_surface_speed_peak_m_s},
          {"friction_power_w", t.friction_power_w},
          {"stator_surface_speed_peak_m_s", t.stator_surface_speed_peak_m_s},
          {"beam_surface_speed_peak_m_s", t.beam_surface_speed_peak_m_s},
          {"transition_points_m", t.transition_points_m},
          {"subzones", zones},
          {"b_m", r.b_m},
          {"c_m", r.c_m},
          {"alpha", r.alpha},
          {"stator_amplitude_m", r.stator_amplitude_m},
          {"power_balance", power_balance_json(r.power)},
          {"iterations", r.iterations},
          {"wall_time_s", r.wall_time_s}};
}

nlohmann::json normal_contact_json(const Scene &scene, const NormalContactResult &r)
{
  using nlohmann::json;
  json nc;
  nc["b_m"]                = r.b_m;
  nc["c_m"]                = r.c_m;
  nc["alpha"]              = r.alpha;
  nc["stator_amplitude_m"] = r.stator_amplitude_m;
  nc["rotor_mean_m"]       = r.rotor_mean_m;
  nc["rotor_amplitude_m"]  = r.rotor_amplitude_m;
  nc["power_balance"]      = power_balance_json(r.power);
  nc["stator_peak_m"]      = r.stator_peak_m;
  nc["stator_top_amplitude_m"] = r.stator_top_amplitude_m; // the top's first harmonic (Poisson thinning)
  nc["entry_normal_force_n_m"] = r.entry_normal_force_n_m; // the damped layer's jump of F_N at x~ = c~ (eq. 41)
  nc["stator_A1_m"]        = r.stator_A1_m;
  nc["stator_B1_m"]        = r.stator_B1_m;
  nc["stator_mean_m"]      = r.stator_mean_m;
  nc["moment_amplitude_n"] = r.moment_amplitude_n;
  nc["normal_force_integral_n"] = r.normal_force_integral_n;
  nc["w_s_at_c_m"]         = r.w_s_at_c_m; // stator mid-plane, as the beam's neutral axis
  nc["iterations"]         = r.iterations;
  nc["residual_history"]   = r.residual_history;
  nc["n_dofs"]             = r.n_dofs; // all unknowns of the model (one name in both programs)
  nc["n_cells"]            = r.n_cells;
  nc["wall_time_s"]        = r.wall_time_s;
  nc["assemble_time_s"]    = r.assemble_time_s; // where a Newton run spends its time
  nc["solve_time_s"]       = r.solve_time_s;
  json zones = json::array();
  for (const auto &z : r.zones)
    zones.push_back({{"x_begin_m", z.x_begin}, {"x_end_m", z.x_end}});
  nc["zones"] = zones;
  // the reduced model's Winkler limit at the FE's own stator amplitude (a sinusoidal stator)
  const double c_w = winkler_contact_half_length(scene, r.stator_amplitude_m);
  nc["winkler_limit"] = {{"c_m", c_w}, {"alpha", std::min(1.0, 2 * c_w / scene.motor.wavelength_m)}};
  nc["settings"] = {{"degree", scene.fem->degree},
                    {"cells_per_wavelength", scene.fem->cells_per_wavelength},
                    {"stator_cells_through_height", scene.fem->stator_cells_through_height},
                    {"layer_cells_through_height", scene.fem->layer_cells_through_height},
                    {"contact_half_cell_fraction", scene.fem->contact_half_cell_fraction},
                    {"stator_top_cell_ratio", scene.fem->stator_top_cell_ratio},
                    {"x_focus_m", scene.fem->x_focus_m},
                    {"x_focus_power", scene.fem->x_focus_power},
                    {"layer_model", scene.fem->layer_model},
                    {"plane_condition", scene.fem->plane_condition},
                    {"normal_penalty_factor", scene.fem->normal_penalty_factor}};
  return nc;
}

// the settings structs as summary.json records them: one key per field, named as the field
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NewtonSettings, residual_floor, stagnation_from, stagnation_window, stagnation_ratio,
                                   round_off_step, round_off_residual, round_off_row, line_search_steps, line_search_factor, armijo,
                                   state_trace)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ContinuationSettings, step_growth, step_cut, damping_min_step,
                                   coupling_min_step_continuum, coupling_min_step_point, eps_t_start, eps_t_growth_max,
                                   eps_t_growth_min, speed_step_cut, speed_min_step_relative, speed_min_step_m_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SpeedForceSettings, march_step, march_floor_m_s, march_steps, root_tolerance,
                                   root_iterations)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ResonanceSettings, derivative_step, tolerance_floor, arclength_tolerance,
                                   corrector_iterations, step_cut, min_step, fold_step_cut, amplitude_change,
                                   fold_min_step, step_growth, max_step, alpha_end, amplitude_end, range_margin, concurrent_traces)

nlohmann::json solver_settings_json(const SolverSettings &s)
{
  return {{"newton", s.newton}, {"continuation", s.continuation}, {"speed_force", s.speed_force}, {"resonance", s.resonance}};
}

void check_admissibility(const Scene &scene, NormalContactResult &r)
{
  if (!r.converged)
    return;
  const auto &m = scene.motor;
  AdmissibilityCheck check(scene.checks);
  if (scene.operating_point.stator_amplitude_m)
    check.amplitude(r.stator_amplitude_m, *scene.operating_point.stator_amplitude_m);
  check.force_balance(m.n_waves * r.normal_force_integral_n, m.axial_force_n);
  double compression = 0;
  for (const auto &s : r.samples)
    compression = std::max(compression, s[2]);
  check.layer_compression(compression, m.layer.height_m);
  check.bending_strain(r.stator_peak_m, 2 * M_PI / m.wavelength_m, m.stator.height_m);
  if (r.tangential.solved)
    check.motor_force(r.tangential.motor_force_n, m.friction_coefficient, m.axial_force_n);
  if (!check.ok())
  {
    r.converged = false;
    r.failure   = check.message("FE contact");
  }
}

void check_admissibility(const Scene &scene, SpeedForceResult &r)
{
  if (!r.converged)
    return;
  check_admissibility(scene, r.no_load);
  for (auto &p : r.points)
    check_admissibility(scene, p);
  AdmissibilityCheck check(scene.checks);
  check.motor_force(r.stall_force_n, scene.motor.friction_coefficient, scene.motor.axial_force_n);
  std::string failure = check.ok() ? "" : check.message("FE speed-force");
  if (!r.no_load.converged && r.no_load.tangential.solved)
    failure = "at the no-load speed: " + r.no_load.failure;
  for (const auto &p : r.points)
    if (!p.converged)
      failure = fmt::format("at v_r = {:.6g} m/s: {}", p.tangential.rotor_speed_m_s, p.failure);
  if (!failure.empty())
  {
    r.converged = false;
    r.failure   = failure;
  }
}

std::vector<std::string> studies_run()
{
  return {"normal_contact", "reference_state", "speed_force", "resonance", "modal"};
}

namespace
{
/// The speed-force study's summary section, its CSV tables and its plot.
nlohmann::json speed_force_outputs(const Scene &scene, const SpeedForceResult &sf, const std::string &out_dir)
{
  using nlohmann::json;
  json pts = json::array();
  Table t({"rotor_speed_m_s", "motor_force_n", "subzones", "alpha", "b_m", "c_m", "friction_power_w"});
  for (const auto &p : sf.points)
  {
    pts.push_back({{"rotor_speed_m_s", p.tangential.rotor_speed_m_s}, {"motor_force_n", p.tangential.motor_force_n},
                   {"subzones", p.tangential.subzones.size()}});
    t.add({p.tangential.rotor_speed_m_s, p.tangential.motor_force_n, double(p.tangential.subzones.size()), p.alpha,
           p.b_m, p.c_m, p.tangential.friction_power_w});
  }
  write_csv(out_dir + "/speed_force.csv", t);
  json s;
  s["stall_force_n"]     = sf.stall_force_n;
  s["no_load_speed_m_s"] = sf.drives_at_stall ? json(sf.no_load_speed_m_s) : json(nullptr);
  s["drives_at_stall"]   = sf.drives_at_stall;
  s["stall_over_mu_f_axial"] = sf.stall_force_n / (scene.motor.friction_coefficient * scene.motor.axial_force_n);
  s["points"]            = pts;
  s["solves"]            = sf.solves;
  s["wall_time_s"]       = sf.wall_time_s;
  s["tangential_coupling"] = scene.fem->tangential_coupling;
  if (sf.drives_at_stall)
  {
    s["no_load_state"] = tangential_contact_json(sf.no_load);
    write_csv(out_dir + "/tangential_no_load.csv", tangential_table(sf.no_load));
  }
  write_plot(out_dir + "/speed_force.png",
             {"FE speed-force curve", "rotor speed v_r [m/s]", "motor force [N]",
              {{&t, "rotor_speed_m_s", "motor_force_n", "FE (planar, stick/slip)", 1.0, 1.0, "linespoints"}}, ""});
  return s;
}

/// The resonance study's summary section, its CSV tables and its plot.
nlohmann::json resonance_outputs(const ResonanceResult &rr, const std::string &out_dir)
{
  using nlohmann::json;
  Table t({"frequency_hz", "stator_amplitude_m", "alpha", "stator_peak_m"});
  json  pts = json::array();
  for (const auto &p : rr.points)
  {
    t.add({p[0], p[1], p[2], p[3]});
    pts.push_back({{"frequency_hz", p[0]}, {"stator_amplitude_m", p[1]}, {"alpha", p[2]}});
  }
  write_csv(out_dir + "/resonance.csv", t);
  json  traces = json::array();
  Table sweeps({"trace", "frequency_hz", "stator_amplitude_m", "alpha", "stator_peak_m"});
  for (std::size_t i = 0; i < rr.traces.size(); ++i)
  {
    traces.push_back({{"name", rr.traces[i].name}, {"ended", rr.traces[i].end}, {"points", rr.traces[i].points.size()}});
    for (const auto &p : rr.traces[i].points)
      sweeps.add({double(i), p[0], p[1], p[2], p[3]});
  }
  write_csv(out_dir + "/resonance_traces.csv", sweeps);
  json folds = json::array();
  for (const auto &f : rr.folds)
    folds.push_back({{"frequency_hz", f[0]}, {"stator_amplitude_m", f[1]}});
  auto num = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  const json r = {{"sweep_down_jump_hz", num(rr.sweep_down_jump_hz)},
                  {"sweep_up_jump_hz", num(rr.sweep_up_jump_hz)},
                  {"moment_amplitude_n", rr.moment_amplitude_n},
                  {"folds", folds},
                  {"low_end", rr.low_end},
                  {"high_end", rr.high_end},
                  {"steps", rr.steps},
                  {"cells_per_wavelength", rr.cells_per_wavelength},
                  {"traces", traces},
                  {"wall_time_s", rr.wall_time_s},
                  {"points", pts}};
  write_plot(out_dir + "/resonance.png",
             {"FE resonance curve at fixed M^ (pseudo-arclength)", "f [kHz]", "first-harmonic amplitude [um]",
              {{&t, "frequency_hz", "stator_amplitude_m", "FE (planar)", 1e-3, 1e6}}, ""});
  return r;
}
} // namespace

nlohmann::json run_planar_studies(const Scene &scene, const std::string &out_dir, const SolveOptions &options)
{
  const bool verbose = options.verbose;
  auto say = [&](const std::string &m) { if (verbose) progress(m); };
  SolveOptions quiet_or_not = options;
  quiet_or_not.vtu_file.clear();
  using nlohmann::json;
  const auto t0 = std::chrono::steady_clock::now();
  if (!scene.fem)
    throw std::runtime_error(scene.source_file + ": the scene has no models.fem section");
  std::filesystem::create_directories(out_dir);
  write_atomically(out_dir + "/scene.json", scene.resolved_json + "\n");
  const FailurePath failure{out_dir, scene, t0, output_mark()}; // takes back everything after the inputs

  json summary;
  summary["scene"]     = scene.name;
  summary["model"]     = "fem";
  summary["converged"] = true;
  summary["checks"]    = json::parse(admissibility_limits_json(scene.checks)); // what "converged" was judged by
  summary["solver_settings"] = solver_settings_json(options.solver); // the constants the results were computed with
  json not_run         = json::array();

  if (scene.studies.normal_contact || scene.studies.reference_state)
  {
    say("fem planar: normal contact");
    SolveOptions opts = quiet_or_not;
    opts.vtu_file = out_dir + "/normal_contact.vtu";
    const NormalContactResult r = normal_contact_study(scene, opts);
    failure.require("normal contact", r);
    summary["normal_contact"] = normal_contact_json(scene, r);

    Table t({"x_m", "normal_force_n_m", "layer_compression_m", "stator_top_w_m"});
    for (const auto &s : r.samples)
      t.add({s[0], s[1], s[2], s[3]});
    write_csv(out_dir + "/normal_force.csv", t);
    if (scene.studies.reference_state)
    {
      // App. B (one definition for every model): rigid rotor, elastic layer, the reference frequency
      const NormalContactResult rs = reference_state_study(scene, quiet_or_not);
      failure.require("reference state", rs);
      summary["reference_state"] = {{"c_star_m", rs.c_m}, {"w_s_at_c_star_m", rs.w_s_at_c_m},
                                    {"note", "v_r_ref_m_s needs the tangential model (not implemented)"}};
    }
  }
  if (scene.studies.speed_force)
  {
    // stick/slip at the scene's operating speed: distributions F_N, F_T, u_c, v_rel and subzones
    say(fmt::format("fem planar: stick/slip contact at v_r = {} m/s", scene.operating_point.rotor_speed_m_s));
    SolveOptions opts = quiet_or_not;
    opts.vtu_file   = out_dir + "/tangential_contact.vtu";
    const NormalContactResult r = operating_point_study(scene, opts);
    failure.require("tangential contact", r);
    summary["tangential_contact"] = tangential_contact_json(r);
    write_csv(out_dir + "/tangential_contact.csv", tangential_table(r));

    say(fmt::format("fem planar: speed-force curve, {} points, stall to {} x no-load", scene.fem->speed_force_points,
                    scene.studies.speed_force->beyond_no_load));
    const SpeedForceResult sf = speed_force_study(scene, quiet_or_not);
    failure.require("speed-force", sf);
    summary["speed_force"] = speed_force_outputs(scene, sf, out_dir);
  }
  if (scene.studies.resonance)
  {
    say("fem planar: resonance curve at fixed M^");
    const ResonanceResult rr = resonance_study(scene, quiet_or_not);
    failure.require("resonance", rr);
    summary["resonance"] = resonance_outputs(rr, out_dir);
  }
  if (!not_run.empty())
    summary["not_run"] = not_run;
  summary["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_json(out_dir + "/summary.json", summary);
  return summary;
}
} // namespace usm::fem

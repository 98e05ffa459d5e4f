// Error bars of the compared values (see error_estimates.hpp). The FE family is the scene's mesh
// between its coarsening and its refinement by 2 in every direction (a coarsening alone would put
// a pre-asymptotic mesh into the family of a cheap default); the reduced family is N, 2N, 4N, so
// the estimate is that of its coarsest member, N.
#include <usm/compare/error_estimates.hpp>
#include "harness_support.h"
#include <usm/derived.hpp>
#include <usm/reduced/normal_contact.hpp>
#include <usm/reduced/studies.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>

namespace usm::compare
{
using nlohmann::json;
namespace
{
using support::Clock;
using support::num;
using support::seconds_since;
/// the scene's own value of an estimated quantity (its study ran: the key must be there)
double value_at(const json &j, const std::string &pointer) { return support::study_number(j, pointer); }

int scaled_count(const Scene &scene, const std::string &key, int count, int level, bool refine)
{
  const int f = 1 << level;
  if (refine)
    return count * f;
  if (count % f != 0 && count >= f)
    throw SceneError(fmt::format("{}: key 'models.fem.{}' = {} is not divisible by {}: the error estimate needs the "
                                 "mesh coarsened by 2 in every direction",
                                 scene.source_file, key, count, f));
  return std::max(1, count / f);
}

Scene scaled_fem_mesh(const Scene &scene, int level, bool refine)
{
  Scene s = scene;
  if (!s.fem || level == 0)
    return s;
  auto &f                       = *s.fem;
  f.cells_per_wavelength        = scaled_count(scene, "cells_per_wavelength", f.cells_per_wavelength, level, refine);
  f.stator_cells_through_height = scaled_count(scene, "stator_cells_through_height", f.stator_cells_through_height, level, refine);
  if (f.layer_model == "continuum")
    f.layer_cells_through_height = scaled_count(scene, "layer_cells_through_height", f.layer_cells_through_height, level, refine);
  if (!s.motor.rotor.rigid)
    f.rotor_cells_through_height = scaled_count(scene, "rotor_cells_through_height", f.rotor_cells_through_height, level, refine);
  if (f.resonance_cells_per_wavelength) // the resonance's own mesh along x
    f.resonance_cells_per_wavelength =
      scaled_count(scene, "resonance_cells_per_wavelength", *f.resonance_cells_per_wavelength, level, refine);
  if (f.cells_per_wavelength < 4)
    throw SceneError(fmt::format("{}: key 'models.fem.cells_per_wavelength' = {} is too coarse to be coarsened {} times",
                                 scene.source_file, scene.fem->cells_per_wavelength, level));
  return s;
}

} // namespace

std::string fem_mesh_name(const Scene &s)
{
  return fmt::format("p{} {}x{}", s.fem->degree, s.fem->cells_per_wavelength, s.fem->stator_cells_through_height);
}

Scene coarsened_fem_mesh(const Scene &scene, const int level) { return scaled_fem_mesh(scene, level, false); }
Scene refined_fem_mesh(const Scene &scene, const int level) { return scaled_fem_mesh(scene, level, true); }

json estimate_json(const std::vector<double> &values, const std::string &family, const std::size_t reported,
                   const ConvergenceEstimateSettings &settings)
{
  const ConvergenceEstimate e = estimate_discretisation_error(values, 2.0, settings);
  json v                      = json::array();
  for (double x : values)
    v.push_back(num(x));
  return json{{"values", v},
              {"family", family},
              {"reported_member", reported},
              {"behaviour", e.behaviour},
              {"observed_order", num(e.observed_order)},
              {"order_used", num(e.order_used)},
              {"safety_factor", num(e.safety_factor)},
              {"extrapolated", num(e.extrapolated)},
              {"error_estimate", num(reported < e.error.size() ? e.error[reported] : NAN)}};
}

double add_calibration_part(json &estimate, const double value, const double moved_value, const double step, const double factor_error)
{
  const double held        = estimate["error_estimate"].is_number() ? estimate["error_estimate"].get<double>() : NAN;
  const double sensitivity = (moved_value - value) / step;
  const double part        = std::abs(sensitivity) * factor_error;
  estimate["held_factor_error_estimate"] = num(held);
  estimate["calibration_part"]           = num(part);
  estimate["error_estimate"]             = num(held + part); // NaN (no bar) where either part is unknown
  return sensitivity;
}

void attach_error_estimates(json &model_summary, const json &estimates)
{
  if (!estimates.contains("quantities"))
    return;
  for (const auto &[key, q] : estimates["quantities"].items())
  {
    const auto slash = key.rfind('/');
    const json::json_pointer section("/" + key.substr(0, slash));
    if (model_summary.contains(section) && model_summary[section].is_object())
      model_summary[section][key.substr(slash + 1) + "_error_estimate"] = q["error_estimate"];
  }
}

namespace
{
#ifdef USM_HAVE_FEM_PLANAR
/// One mesh's planar solves, as the scene's run computed them (runs.cpp), for the studies the
/// scene's summary holds.
struct PlanarSolves
{
  fem::NormalContactResult normal, reference;
  fem::SpeedForceResult    speed, decoupled;
  fem::JumpFrequencyResult jumps;
};

struct PlanarStudies
{
  bool   normal = false, reference = false, speed = false, decoupled = false, up_jump = false, down_jump = false;
  double decoupled_time = 0, jump_time = 0;

  PlanarSolves solve(const Scene &s, const fem::SolveOptions &quiet)
  {
    PlanarSolves r;
    if (normal)
      r.normal = fem::normal_contact_study(s, quiet);
    if (reference)
      r.reference = fem::reference_state_study(s, quiet);
    if (speed)
      r.speed = fem::speed_force_study(s, quiet, 2, 1.0);
    if (decoupled)
    {
      // the paper's decoupling as runs.cpp computes it: F_T not fed back to the stator (on the
      // fine member about as costly as the coupled curve: 26 solves, 86 s at p2 128 x 32)
      const auto t1              = Clock::now();
      Scene      d               = s;
      d.fem->tangential_coupling = false;
      r.decoupled                = fem::speed_force_study(d, quiet, 2, 1.0);
      decoupled_time += seconds_since(t1);
    }
    if (up_jump || down_jump)
    {
      const auto t1 = Clock::now();
      r.jumps       = fem::jump_frequencies_study(s, up_jump, down_jump, quiet);
      jump_time += seconds_since(t1);
    }
    return r;
  }

  /// the estimated planar values of `r` ("<section>/<key>"), NaN where a solve did not converge
  std::map<std::string, double> values(const PlanarSolves &r) const
  {
    std::map<std::string, double> v;
    if (normal)
    {
      const auto &n  = r.normal;
      const bool  ok = n.converged;
      v["normal_contact/c_m"]                = ok ? n.c_m : NAN;
      v["normal_contact/b_m"]                = ok ? n.b_m : NAN;
      v["normal_contact/alpha"]              = ok ? n.alpha : NAN;
      v["normal_contact/moment_amplitude_n"] = ok ? n.moment_amplitude_n : NAN;
      v["normal_contact/stator_peak_m"]      = ok ? n.stator_peak_m : NAN;
    }
    if (reference)
    {
      v["reference_state/c_star_m"]        = r.reference.converged ? r.reference.c_m : NAN;
      v["reference_state/w_s_at_c_star_m"] = r.reference.converged ? r.reference.w_s_at_c_m : NAN;
    }
    if (speed)
    {
      const auto &d  = r.speed;
      const bool  ok = d.converged;
      v["speed_force/stall_force_n"]                 = ok ? d.stall_force_n : NAN;
      v["speed_force/no_load_speed_m_s"]             = ok && d.drives_at_stall ? d.no_load_speed_m_s : NAN;
      v["speed_force/stator_surface_speed_peak_m_s"] = ok ? d.points.front().tangential.stator_surface_speed_peak_m_s : NAN;
    }
    if (decoupled)
      v["speed_force/decoupled/no_load_speed_m_s"] =
        r.decoupled.converged && r.decoupled.drives_at_stall ? r.decoupled.no_load_speed_m_s : NAN;
    // NaN where the sweep met no turning point (its jump is then not defined)
    if (up_jump)
      v["resonance/sweep_up_jump_hz"] = r.jumps.converged ? r.jumps.sweep_up_jump_hz : NAN;
    if (down_jump)
      v["resonance/sweep_down_jump_hz"] = r.jumps.converged ? r.jumps.sweep_down_jump_hz : NAN;
    return v;
  }
};
#endif
} // namespace

json fem_error_estimates(const Scene &scene, const json &fem, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                         ,
                         const fem::SolveOptions &options
#endif
)
{
  const auto t0 = Clock::now();
  json       quantities = json::object();
  if (!scene.fem)
    return json{{"quantities", quantities}};
  // values per quantity, coarsest first: the mesh coarsened by 2, the scene's own (its values
  // from `fem`), the mesh refined by 2
  std::map<std::string, std::vector<double>> family;
  const bool normal = fem.contains("normal_contact"), speed = fem.contains("speed_force"),
             reference = fem.contains("reference_state"), modal = fem.contains("modal");
  // the paper's decoupled no-load speed, where the scene's run computed it (runs.cpp)
  const bool decoupled = speed && fem["speed_force"].contains("decoupled");
  // the resonance's jump frequencies, each where the scene's sweep found one: a member sweeps only
  // to its first turning point (fem::jump_frequencies_study), and not at all where the scene's
  // sweep has no jump (no bar could follow)
  const double scene_up_jump = value_at(fem, "/resonance/sweep_up_jump_hz"),
               scene_down_jump = value_at(fem, "/resonance/sweep_down_jump_hz");
  const bool   up_jump = std::isfinite(scene_up_jump), down_jump = std::isfinite(scene_down_jump);
  // the scene's own planar values, the middle members
  std::map<std::string, double> scene_values;
  for (const char *k : {"normal_contact/c_m", "normal_contact/b_m", "normal_contact/alpha", "normal_contact/moment_amplitude_n",
                        "normal_contact/stator_peak_m"})
    if (normal)
      scene_values[k] = value_at(fem, std::string("/") + k);
  for (const char *k : {"speed_force/stall_force_n", "speed_force/no_load_speed_m_s", "speed_force/stator_surface_speed_peak_m_s"})
    if (speed)
      scene_values[k] = value_at(fem, std::string("/") + k);
  if (decoupled)
    scene_values["speed_force/decoupled/no_load_speed_m_s"] = value_at(fem, "/speed_force/decoupled/no_load_speed_m_s");
  for (const char *k : {"reference_state/c_star_m", "reference_state/w_s_at_c_star_m"})
    if (reference)
      scene_values[k] = value_at(fem, std::string("/") + k);
  if (up_jump)
    scene_values["resonance/sweep_up_jump_hz"] = scene_up_jump;
  if (down_jump)
    scene_values["resonance/sweep_down_jump_hz"] = scene_down_jump;

  std::vector<std::string> names;
  // `member`: the planar solves' meshes; `modal_member`: the periodic cell's (the same meshes,
  // each with its own calibrated factor where the scene calibrates)
  std::array<Scene, 2> member{{coarsened_fem_mesh(scene, 1), refined_fem_mesh(scene, 1)}};
  std::array<Scene, 2> modal_member = member;
  for (const auto &s : member)
    names.push_back(fem_mesh_name(s));
  const std::string meshes = fmt::format("{}, {} (reported), {}", names[0], fem_mesh_name(scene), names[1]);
  const unsigned int degree = scene.fem->degree;
  // models.fem.modulus_calibration = free_frequency: the FE model is "the strip whose free k-mode
  // lies on the beam's free frequency" on every mesh, so its error has two parts: the strip's at
  // the scene's calibrated factor f (the members hold f) and the calibration's own mesh error e_f
  // carried by the value's sensitivity, |dq/df| e_f (as the decomposition's calibrated rows,
  // decomposition_rows.cpp). e_f is the bar of the factor calibrated on the three meshes, at the
  // eigenvalue's formal order 2p; dq/df a one-sided difference, the scene's studies solved again
  // at f (1 + 1e-4). Stop 29's members calibrated each on its own mesh and were estimated as one
  // family: that mixes the calibration's order 4 with the strip's lower one, and gave the
  // calibrated scene's sweep-up jump a bar of 25 Hz against an error of 1.26 Hz (256 x 64).
  // The periodic cell's frequencies (modal/*) keep the members calibrated on their own meshes:
  // there both parts have the order 2p, and f_free is the target on every mesh by construction.
  const bool calibrated = scene.fem->modulus_calibration == "free_frequency";
  json       calibration;
  double     held_factor = NAN, factor_error = NAN;
#ifdef USM_HAVE_FEM_MODAL
  if (calibrated)
  {
    if (progress)
      progress("error estimate: the modulus factor calibrated on the coarse, the scene's and the fine mesh");
    const double target_hz = fem::beam_free_frequency_hz(scene); // the scene's (the beam's) factor
    // the factor the scene's values were solved with (harness.cpp records it); calibrated here on
    // the scene's mesh, as the harness does, where the summary does not hold it
    const json::json_pointer recorded("/modulus_calibration/calibrated_modulus_factor");
    held_factor = fem.contains(recorded) ? fem[recorded].get<double>()
                                         : fem::with_calibrated_modulus(scene, target_hz).motor.stator.modulus_factor;
    std::vector<double> factors{NAN, held_factor, NAN};
    json                failures = json::array();
    for (std::size_t m = 0; m < 2; ++m)
    {
      try
      {
        modal_member[m] = fem::with_calibrated_modulus(member[m], target_hz);
        factors[2 * m]  = modal_member[m].motor.stator.modulus_factor;
      }
      catch (const std::exception &e)
      {
        failures.push_back(names[m] + ": " + e.what()); // no e_f: the planar bars are absent
      }
      member[m].motor.stator.modulus_factor = held_factor;
      member[m].fem->modulus_calibration    = "none";
    }
    const json e = estimate_json(factors, meshes, 1, fe_estimate_settings(FeQuantity::eigenvalue, degree));
    factor_error = e["error_estimate"].is_number() ? e["error_estimate"].get<double>() : NAN;
    calibration  = {{"held_modulus_factor", held_factor}, {"factor_estimate", e}, {"factor_step", 1e-4 * held_factor},
                    {"sensitivity", json::object()}};
    if (!failures.empty())
      calibration["failure"] = failures;
  }
#endif
#ifdef USM_HAVE_FEM_PLANAR
  // The members' planar solves, one after the other. They are independent (each builds its own
  // model), but at once this phase took longer (88-121 s against 83 s in four runs of the
  // reference report): the fine member's speed-force curve is three quarters of its work, and two
  // 128 x 32 solves beside each other slow each other 1.5-1.7 times (measured; shared memory
  // bandwidth is the likely cause, not isolated).
  PlanarStudies studies;
  studies.normal = normal, studies.reference = reference, studies.speed = speed, studies.decoupled = decoupled;
  studies.up_jump = up_jump, studies.down_jump = down_jump;
  std::array<PlanarSolves, 2> solved;
  if (progress)
    progress(fmt::format("error estimate: FE on the mesh coarsened and refined by 2 in every direction ({}, {})", names[0], names[1]));
  fem::SolveOptions quiet = options;
  quiet.verbose           = false;
  quiet.vtu_file.clear();
  for (std::size_t m = 0; m < 2; ++m)
    solved[m] = studies.solve(member[m], quiet);
  for (std::size_t m = 0; m < 2; ++m)
  {
    if (m > 0) // the scene's own values go between the coarse and the fine member
      for (const auto &[k, v] : scene_values)
        family[k].push_back(v);
    for (const auto &[k, v] : studies.values(solved[m]))
      family[k].push_back(v);
  }
#else
  for (const auto &[k, v] : scene_values)
    family[k] = {NAN, v, NAN};
#endif
#ifdef USM_HAVE_FEM_MODAL
  if (modal)
  {
    using Partner = fem::PeriodicCellProblem::Partner;
    for (std::size_t m = 0; m < 2; ++m)
    {
      if (m > 0)
        for (const char *k : {"modal/f_free_hz", "modal/f_full_contact_hz", "modal/f_full_contact_flexible_hz"})
          family[k].push_back(value_at(fem, std::string("/") + k));
      const Scene &s = modal_member[m];
      double       f_free = NAN, f_full = NAN, f_flexible = NAN;
      if (!calibrated || (std::isfinite(s.motor.stator.modulus_factor) && s.fem->modulus_calibration == "none"))
        try
        {
          auto f = [&](const Partner partner) {
            return fem::solve_periodic_cell(fem::periodic_cell_problem(s, partner)).frequency_symmetric_hz();
          };
          f_flexible = f(Partner::flexible);
          f_free     = f(Partner::none);
          f_full     = s.motor.rotor.rigid ? f(Partner::rigid) : f_flexible;
        }
        catch (const std::exception &)
        {
          f_free = f_full = f_flexible = NAN;
        }
      family["modal/f_free_hz"].push_back(f_free);
      family["modal/f_full_contact_hz"].push_back(f_full);
      family["modal/f_full_contact_flexible_hz"].push_back(f_flexible);
    }
  }
#endif
  // formal orders (fe_estimate_settings): 2 for the contact values, 2p for the frequencies
  for (const auto &[key, values] : family)
    quantities[key] = estimate_json(values, meshes, 1,
                                    fe_estimate_settings(key.rfind("modal/", 0) == 0 ? FeQuantity::eigenvalue : FeQuantity::contact, degree));
#ifdef USM_HAVE_FEM_PLANAR
  if (calibrated && !scene_values.empty())
  {
    // the calibration's part: the scene's studies again at the moved factor, on the scene's mesh
    double sensitivity_time = 0;
    std::map<std::string, double> moved;
    if (std::isfinite(factor_error))
    {
      if (progress)
        progress(fmt::format("error estimate: the scene's FE studies again at the modulus factor moved by 1e-4 ({})",
                             fem_mesh_name(scene)));
      const auto t1                       = Clock::now();
      Scene      s                        = scene;
      s.motor.stator.modulus_factor       = held_factor * (1 + 1e-4);
      s.fem->modulus_calibration          = "none";
      moved                               = studies.values(studies.solve(s, quiet));
      sensitivity_time                    = seconds_since(t1);
    }
    for (const auto &[key, v] : scene_values)
      calibration["sensitivity"][key] =
        num(add_calibration_part(quantities[key], v, moved.count(key) ? moved[key] : NAN, 1e-4 * held_factor, factor_error));
    calibration["wall_time_s"] = sensitivity_time; // the moved factor's solves, part of wall_time_s
  }
#endif
#ifdef USM_HAVE_FEM_MODAL
  if (modal)
  {
    // the axisymmetric stator has a mesh of its own: the reported value (no refinement) and two
    // global refinements
    std::vector<double> f;
    const ConvergenceEstimateSettings axisymmetric =
      fe_estimate_settings(FeQuantity::eigenvalue, fem::axisymmetric_problem(scene).degree);
    for (unsigned int r = 0; r <= 2; ++r)
    {
      auto p        = fem::axisymmetric_problem(scene);
      p.refinements = r;
      try
      {
        f.push_back(fem::solve_axisymmetric(p).frequency_hz());
      }
      catch (const std::exception &)
      {
        f.push_back(NAN);
      }
    }
    quantities["modal/f_axisymmetric_hz"] = estimate_json(f, "axisymmetric mesh, 0, 1, 2 global refinements", 0, axisymmetric);
  }
#endif
  json out{{"quantities", quantities}, {"meshes", meshes}, {"wall_time_s", seconds_since(t0)}};
  if (calibrated)
  {
    // the coarse and the fine mesh's own calibrated factors (the periodic cell's members)
    out["member_modulus_factors"] = json::array({num(modal_member[0].motor.stator.modulus_factor),
                                                 num(modal_member[1].motor.stator.modulus_factor)});
    out["modulus_calibration_error"] = calibration;
  }
#ifdef USM_HAVE_FEM_PLANAR
  if (decoupled)
    out["decoupled_wall_time_s"] = studies.decoupled_time; // the decoupled curves, part of wall_time_s
  if (up_jump || down_jump)
  {
    out["jump_frequencies_wall_time_s"] = studies.jump_time; // the sweeps, part of wall_time_s
    // why each member's sweep ended ("first turning point"; otherwise the member has no jump)
    json ends = json::array();
    for (std::size_t m = 0; m < 2; ++m)
    {
      const auto &j = solved[m].jumps;
      ends.push_back({{"mesh", names[m]},
                      {"sweep_up_end", j.converged ? j.sweep_up_end : j.failure},
                      {"sweep_down_end", j.converged ? j.sweep_down_end : j.failure}});
    }
    out["jump_sweep_ends"] = ends;
  }
#endif
  return out;
}

json reduced_error_estimates(const Scene &scene, const json &reduced, const ProgressFn &progress)
{
  const auto t0 = Clock::now();
  json       quantities = json::object();
  if (!scene.reduced)
    return json{{"quantities", quantities}};
  const int  N = scene.reduced->harmonics;
  std::map<std::string, std::vector<double>> family;
  const bool normal = reduced.contains("normal_contact"), speed = reduced.contains("speed_force"),
             reference = reduced.contains("reference_state"),
             resonance = reduced.contains("resonance") && scene.studies.resonance.has_value();
  for (const char *k : {"normal_contact/c_m", "normal_contact/b_m", "normal_contact/alpha", "normal_contact/moment_amplitude_n",
                        "normal_contact/stator_peak_m"})
    if (normal)
      family[k].push_back(value_at(reduced, std::string("/") + k));
  for (const char *k : {"speed_force/stall_force_n", "speed_force/no_load_speed_m_s"})
    if (speed)
      family[k].push_back(value_at(reduced, std::string("/") + k));
  // App. B's reference state (its frequencies are closed forms of the beam, without truncation)
  for (const char *k : {"reference_state/c_star_m", "reference_state/w_s_at_c_star_m", "reference_state/v_r_ref_m_s",
                        "reference_state/v_r_pure_stick_m_s", "reference_state/stall_force_n"})
    if (reference)
      family[k].push_back(value_at(reduced, std::string("/") + k));
  // The jump frequencies: a branch's jump is a truncation-dependent value only where the branch
  // ends at a turning point (refined to a parabola's vertex on a fine fixed step); a branch that
  // ends otherwise (range, tension, full contact) ends at its last continuation step, whose place
  // is the step's, not N's, so that member reads NaN (no bar).
  auto jump = [](const std::optional<double> &hz, const std::string &end) {
    return hz && end == "turning point" ? *hz : NAN;
  };
  if (resonance)
  {
    // NaN where the scene's resonance study did not converge (its section then holds only the
    // failure); a converged section must hold the jump (null where there is none)
    const json &q = reduced["resonance"];
    auto scene_jump = [&](const char *key, const char *end) {
      const double hz = value_at(reduced, std::string("/resonance/") + key);
      return std::isfinite(hz) ? jump(hz, q.value(end, std::string())) : NAN;
    };
    family["resonance/sweep_down_jump_hz"].push_back(scene_jump("sweep_down_jump_hz", "sweep_down_end"));
    family["resonance/sweep_up_jump_hz"].push_back(scene_jump("sweep_up_jump_hz", "sweep_up_end"));
  }
  for (int level = 1; level <= 2; ++level)
  {
    const int n = N << level;
    if (progress)
      progress(fmt::format("error estimate: reduced model with N = {}", n));
    try
    {
      if (normal)
      {
        const reduced::NormalContactModel m(scene, n);
        const reduced::NormalSolution     s = m.solve();
        family["normal_contact/c_m"].push_back(s.c);
        family["normal_contact/b_m"].push_back(s.b);
        family["normal_contact/alpha"].push_back(s.alpha(scene.motor.wavelength_m));
        family["normal_contact/moment_amplitude_n"].push_back(s.moment_amplitude);
        family["normal_contact/stator_peak_m"].push_back(m.stator_peak(s));
      }
      if (reference)
      {
        const reduced::ReferenceState r = reduced::reference_state(scene, n);
        family["reference_state/c_star_m"].push_back(r.c_star_m);
        family["reference_state/w_s_at_c_star_m"].push_back(r.w_s_at_c_star_m);
        family["reference_state/v_r_ref_m_s"].push_back(r.v_r_ref_eq_b1);
        family["reference_state/v_r_pure_stick_m_s"].push_back(r.v_r_pure_stick);
        family["reference_state/stall_force_n"].push_back(r.stall_force_n);
      }
      if (speed)
      {
        const auto c = reduced::speed_force_curve(scene, n, 5, 1.0);
        family["speed_force/stall_force_n"].push_back(c.stall_force_n);
        family["speed_force/no_load_speed_m_s"].push_back(c.drives_at_stall ? c.no_load_speed_m_s : NAN);
      }
      if (resonance)
      {
        const auto &q = *scene.studies.resonance;
        const auto  c = reduced::resonance_curve(scene, n, q.frequency_min_hz, q.frequency_max_hz, q.max_steps, q.step, false);
        family["resonance/sweep_down_jump_hz"].push_back(jump(c.sweep_down_jump_hz, c.sweep_down_end));
        family["resonance/sweep_up_jump_hz"].push_back(jump(c.sweep_up_jump_hz, c.sweep_up_end));
      }
    }
    catch (const std::exception &)
    {
      for (auto &[k, v] : family)
        if (int(v.size()) == level)
          v.push_back(NAN);
    }
  }
  // Fourier truncation: the contact force has kinks at the zone ends, its coefficients decay
  // like n^-2, and the zone ends converge like N^-2 (formal order 2)
  for (const auto &[key, values] : family)
    quantities[key] = estimate_json(values, fmt::format("N = {}, {}, {}", N, 2 * N, 4 * N), 0);
  return json{{"quantities", quantities}, {"wall_time_s", seconds_since(t0)}};
}
} // namespace usm::compare

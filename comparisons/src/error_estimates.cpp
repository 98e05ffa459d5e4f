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
  std::string                                meshes;
  auto add = [&](const std::string &key, double v) { family[key].push_back(v); };
  auto take_scene_value = [&](const std::string &key) { add(key, value_at(fem, "/" + key)); };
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
  std::vector<std::string> names;
  std::array<Scene, 2>     member{{coarsened_fem_mesh(scene, 1), refined_fem_mesh(scene, 1)}};
  json                     member_factors = json::array();
#ifdef USM_HAVE_FEM_MODAL
  // models.fem.modulus_calibration = free_frequency: the FE model is the strip whose free k-mode
  // lies on the beam's free frequency, so each member calibrates the factor on its own mesh (as
  // the scene's run did on the scene's: its values are the middle member); a factor held from the
  // scene's mesh would leave the calibration's own mesh error out of the bar (calibrated scene:
  // the 32 x 8 factor is 2.9e-4 below the 64 x 16 one, which moves the sweep-up jump by 20 Hz)
  if (scene.fem->modulus_calibration == "free_frequency")
  {
    const double target_hz = fem::beam_free_frequency_hz(scene); // the scene's (the beam's) factor
    for (auto &s : member)
    {
      s = fem::with_calibrated_modulus(s, target_hz);
      member_factors.push_back(s.motor.stator.modulus_factor);
    }
  }
#endif
#ifdef USM_HAVE_FEM_PLANAR
  // The members' planar solves, one after the other. They are independent (each builds its own
  // model), but at once this phase took longer (88-121 s against 83 s in four runs of the
  // reference report): the fine member's speed-force curve is three quarters of its work, and two
  // 128 x 32 solves beside each other slow each other 1.5-1.7 times (measured; shared memory
  // bandwidth is the likely cause, not isolated).
  std::array<fem::NormalContactResult, 2> normal_result, reference_result;
  std::array<fem::SpeedForceResult, 2>    speed_result, decoupled_result;
  std::array<fem::JumpFrequencyResult, 2> jump_result;
  double                                  decoupled_time = 0, jump_time = 0;
  if (progress)
    progress(fmt::format("error estimate: FE on the mesh coarsened and refined by 2 in every direction ({}, {})", fem_mesh_name(member[0]),
                         fem_mesh_name(member[1])));
  fem::SolveOptions quiet = options;
  quiet.verbose           = false;
  quiet.vtu_file.clear();
  for (std::size_t m = 0; m < 2; ++m)
  {
    if (normal)
      normal_result[m] = fem::normal_contact_study(member[m], quiet);
    if (reference)
      reference_result[m] = fem::reference_state_study(member[m], quiet);
    if (speed)
      speed_result[m] = fem::speed_force_study(member[m], quiet, 2, 1.0);
    if (decoupled)
    {
      // the paper's decoupling as runs.cpp computes it: F_T not fed back to the stator (on the
      // fine member about as costly as the coupled curve: 26 solves, 86 s at p2 128 x 32)
      const auto t1              = Clock::now();
      Scene      d               = member[m];
      d.fem->tangential_coupling = false;
      decoupled_result[m]        = fem::speed_force_study(d, quiet, 2, 1.0);
      decoupled_time += seconds_since(t1);
    }
    if (up_jump || down_jump)
    {
      const auto t1  = Clock::now();
      jump_result[m] = fem::jump_frequencies_study(member[m], up_jump, down_jump, quiet);
      jump_time += seconds_since(t1);
    }
  }
#endif
  for (std::size_t m = 0; m < 2; ++m)
  {
    const Scene &s = member[m];
    names.push_back(fem_mesh_name(s));
    // the scene's own values go between the coarse and the fine member
    if (m > 0)
    {
      for (const char *k : {"normal_contact/c_m", "normal_contact/b_m", "normal_contact/alpha", "normal_contact/moment_amplitude_n",
                            "normal_contact/stator_peak_m"})
        if (normal)
          take_scene_value(k);
      for (const char *k : {"speed_force/stall_force_n", "speed_force/no_load_speed_m_s", "speed_force/stator_surface_speed_peak_m_s"})
        if (speed)
          take_scene_value(k);
      if (decoupled)
        take_scene_value("speed_force/decoupled/no_load_speed_m_s");
      for (const char *k : {"reference_state/c_star_m", "reference_state/w_s_at_c_star_m"})
        if (reference)
          take_scene_value(k);
      if (up_jump)
        add("resonance/sweep_up_jump_hz", scene_up_jump);
      if (down_jump)
        add("resonance/sweep_down_jump_hz", scene_down_jump);
      for (const char *k : {"modal/f_free_hz", "modal/f_full_contact_hz", "modal/f_full_contact_flexible_hz"})
        if (modal)
          take_scene_value(k);
    }
#ifdef USM_HAVE_FEM_PLANAR
    if (normal)
    {
      const auto &r  = normal_result[m];
      const bool  ok = r.converged;
      add("normal_contact/c_m", ok ? r.c_m : NAN);
      add("normal_contact/b_m", ok ? r.b_m : NAN);
      add("normal_contact/alpha", ok ? r.alpha : NAN);
      add("normal_contact/moment_amplitude_n", ok ? r.moment_amplitude_n : NAN);
      add("normal_contact/stator_peak_m", ok ? r.stator_peak_m : NAN);
    }
    if (reference)
    {
      const auto &r = reference_result[m];
      add("reference_state/c_star_m", r.converged ? r.c_m : NAN);
      add("reference_state/w_s_at_c_star_m", r.converged ? r.w_s_at_c_m : NAN);
    }
    if (speed)
    {
      const auto &d  = speed_result[m];
      const bool  ok = d.converged;
      add("speed_force/stall_force_n", ok ? d.stall_force_n : NAN);
      add("speed_force/no_load_speed_m_s", ok && d.drives_at_stall ? d.no_load_speed_m_s : NAN);
      add("speed_force/stator_surface_speed_peak_m_s", ok ? d.points.front().tangential.stator_surface_speed_peak_m_s : NAN);
    }
    if (decoupled)
    {
      const auto &d = decoupled_result[m];
      add("speed_force/decoupled/no_load_speed_m_s", d.converged && d.drives_at_stall ? d.no_load_speed_m_s : NAN);
    }
    // NaN where the member's sweep met no turning point (its jump is then not defined)
    if (up_jump)
      add("resonance/sweep_up_jump_hz", jump_result[m].converged ? jump_result[m].sweep_up_jump_hz : NAN);
    if (down_jump)
      add("resonance/sweep_down_jump_hz", jump_result[m].converged ? jump_result[m].sweep_down_jump_hz : NAN);
#endif
#ifdef USM_HAVE_FEM_MODAL
    if (modal)
    {
      using Partner = fem::PeriodicCellProblem::Partner;
      try
      {
        auto f = [&](const Partner partner) {
          return fem::solve_periodic_cell(fem::periodic_cell_problem(s, partner)).frequency_symmetric_hz();
        };
        const double f_flexible = f(Partner::flexible);
        add("modal/f_free_hz", f(Partner::none));
        add("modal/f_full_contact_hz", s.motor.rotor.rigid ? f(Partner::rigid) : f_flexible);
        add("modal/f_full_contact_flexible_hz", f_flexible);
      }
      catch (const std::exception &)
      {
        for (const char *k : {"modal/f_free_hz", "modal/f_full_contact_hz", "modal/f_full_contact_flexible_hz"})
          if (family[k].size() < (m > 0 ? 3u : 1u)) // this member not yet added
            add(k, NAN);
      }
    }
#endif
  }
  meshes = fmt::format("{}, {} (reported), {}", names[0], fem_mesh_name(scene), names[1]);
  // formal orders (fe_estimate_settings): 2 for the contact values, 2p for the frequencies
  const unsigned int degree = scene.fem->degree;
  for (const auto &[key, values] : family)
    quantities[key] = estimate_json(values, meshes, 1,
                                    fe_estimate_settings(key.rfind("modal/", 0) == 0 ? FeQuantity::eigenvalue : FeQuantity::contact, degree));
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
  if (!member_factors.empty())
    out["member_modulus_factors"] = member_factors; // the coarse and the fine member's calibrated factor
#ifdef USM_HAVE_FEM_PLANAR
  if (decoupled)
    out["decoupled_wall_time_s"] = decoupled_time; // the members' decoupled curves, part of wall_time_s
  if (up_jump || down_jump)
  {
    out["jump_frequencies_wall_time_s"] = jump_time; // the members' sweeps, part of wall_time_s
    // why each member's sweep ended ("first turning point"; otherwise the member has no jump)
    json ends = json::array();
    for (std::size_t m = 0; m < 2; ++m)
      ends.push_back({{"mesh", names[m]},
                      {"sweep_up_end", jump_result[m].converged ? jump_result[m].sweep_up_end : jump_result[m].failure},
                      {"sweep_down_end", jump_result[m].converged ? jump_result[m].sweep_down_end : jump_result[m].failure}});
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

// The reduced-vs-FE difference taken apart one change at a time (issue 11 §2). Every row is solved
// in this run; the README's hand-computed table is what this study replaces.
#include <usm/compare/decomposition.hpp>
#include <usm/compare/error_estimates.hpp>
#include "harness_support.h"
#include <usm/exit_status.hpp>
#include <usm/reduced/studies.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <map>
#include <new>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::seconds_since;

namespace
{
using support::num;

/// Processor time of this process since c0: the cost of a row apart from what other programs on
/// the machine take from its wall time.
double cpu_seconds_since(std::clock_t c0) { return double(std::clock() - c0) / CLOCKS_PER_SEC; }

/// The quantities of a row, in the order of the table; a row's delta has the same keys.
const std::vector<std::string> &quantities()
{
  static const std::vector<std::string> q{"alpha",         "b_m",          "c_m", "moment_amplitude_n",
                                          "stall_force_n", "no_load_speed_m_s", "stator_surface_speed_peak_m_s"};
  return q;
}

std::string excitation_name(const Excitation e) { return e == Excitation::square_wave ? "square-wave" : "first-harmonic"; }

std::string setting_name(const DecompositionSetting s)
{
  switch (s)
  {
  case DecompositionSetting::none: return "none";
  case DecompositionSetting::excitation: return "excitation";
  case DecompositionSetting::model: return "model";
  case DecompositionSetting::modulus: return "modulus";
  case DecompositionSetting::plane_condition: return "plane_condition";
  case DecompositionSetting::layer_model: return "layer_model";
  case DecompositionSetting::rotor: return "rotor";
  case DecompositionSetting::tangential_coupling: return "tangential_coupling";
  }
  return "?";
}

/// The FE settings the chain moves one at a time, from the beam-like row 1 to the scene's own.
struct FemConfiguration
{
  Excitation  excitation;
  bool        calibrated_modulus;
  std::string plane_condition, layer_model;
  bool        rigid_rotor, tangential_coupling;
};

/// A row that could not be computed, or the start of one: every value absent (null), never 0.
json blank_row()
{
  json r{{"converged", false}, {"failure", ""}};
  for (const auto &q : quantities())
    r[q] = nullptr;
  return r;
}

/// A failure inside a row is that row's (shown as not computed with the reason), except memory
/// and I/O, which end the run as everywhere else. A scene the FE refuses for a row (e.g. a
/// flexible rotor strip where its steady problem is hyperbolic) is the row's reason too.
bool ends_the_decomposition(const std::exception &e)
{
  return dynamic_cast<const std::bad_alloc *>(&e) || dynamic_cast<const IOError *>(&e);
}

/// As the reduced model's normal_contact and speed_force studies compute them (run_reduced_studies).
json reduced_row(const Scene &s)
{
  json       r  = blank_row();
  const auto t0 = Clock::now();
  const auto c0 = std::clock();
  const int  n  = s.reduced->harmonics;
  r["harmonics"] = n;
  std::string part = "normal contact";
  try
  {
    const reduced::NormalContactModel m(s, n);
    const reduced::NormalSolution     sol = m.solve();
    r["alpha"]              = sol.alpha(m.wavelength());
    r["b_m"]                = sol.b;
    r["c_m"]                = sol.c;
    r["moment_amplitude_n"] = sol.moment_amplitude;
    if (!sol.full_contact)
    {
      // the beam's surface speed (h_s/2) v_w w_s'' (eq. 12) with all its harmonics; its largest
      // value over the wavelength, as the FE takes the largest -v_w du_x/dx on the stator top
      const reduced::TangentialContactModel t(m, sol, 0.0);
      double peak = -INFINITY;
      const int samples = 64 * n + 64;
      for (int i = 0; i < samples; ++i)
        peak = std::max(peak, t.stator_surface_velocity(m.wavelength() * (double(i) / samples - 0.5)));
      r["stator_surface_speed_peak_m_s"] = peak;
    }
    part = "speed-force";
    // stall force and no-load root do not depend on the number of curve points (speed_force_curve)
    const reduced::SpeedForceCurve c = reduced::speed_force_curve(s, n, 2, 1.0);
    r["stall_force_n"]     = c.stall_force_n;
    r["no_load_speed_m_s"] = num(c.drives_at_stall ? c.no_load_speed_m_s : NAN);
    r["drives_at_stall"]   = c.drives_at_stall;
    r["converged"]         = true;
  }
  catch (const std::exception &e)
  {
    if (ends_the_decomposition(e))
      throw;
    r["failure"] = part + ": " + e.what();
  }
  r["wall_time_s"] = seconds_since(t0);
  r["cpu_time_s"]  = cpu_seconds_since(c0);
  return r;
}

#ifdef USM_HAVE_FEM_PLANAR
/// As the harness's FE normal_contact and speed_force studies compute them (SceneRun::run_fem):
/// normal contact at the scene's rotor speed, then stall and no-load speed by continuation in v_r.
json fem_row(const Scene &s)
{
  json       r  = blank_row();
  const auto t0 = Clock::now();
  const auto c0 = std::clock();
  r["cells_per_wavelength"] = s.fem->cells_per_wavelength;
  r["degree"]               = s.fem->degree;
  std::string part = "normal contact";
  try
  {
    fem::SolveOptions o;
    o.verbose = false;
    const fem::NormalContactResult n = fem::normal_contact_study(s, o);
    r["n_dofs"] = n.n_dofs;
    if (!n.converged)
      r["failure"] = part + ": " + n.failure;
    else
    {
      r["alpha"]              = n.alpha;
      r["b_m"]                = n.b_m;
      r["c_m"]                = n.c_m;
      r["moment_amplitude_n"] = n.moment_amplitude_n;
      part                    = "speed-force";
      // stall and no-load speed do not depend on the number of curve points (solve_speed_force);
      // two points as the harness's rotor_switched block
      const fem::SpeedForceResult sf = fem::speed_force_study(s, o, 2, 1.0);
      r["solves"] = 1 + sf.solves;
      if (!sf.converged)
        r["failure"] = part + ": " + sf.failure;
      else
      {
        const auto &stall = sf.points.front(); // v_r = 0
        r["stall_force_n"]                 = sf.stall_force_n;
        r["no_load_speed_m_s"]             = num(sf.drives_at_stall ? sf.no_load_speed_m_s : NAN);
        r["drives_at_stall"]               = sf.drives_at_stall;
        r["stator_surface_speed_peak_m_s"] = stall.tangential.stator_surface_speed_peak_m_s;
        r["beam_surface_speed_peak_m_s"]   = stall.tangential.beam_surface_speed_peak_m_s;
        // with F_T fed back the zone at stall moves off the normal-contact zone above
        r["alpha_at_stall"] = stall.alpha;
        r["converged"]      = true;
      }
    }
  }
  catch (const std::exception &e)
  {
    if (ends_the_decomposition(e))
      throw;
    r["failure"] = part + ": " + e.what();
  }
  r["wall_time_s"] = seconds_since(t0);
  r["cpu_time_s"]  = cpu_seconds_since(c0);
  return r;
}
#endif

json settings_json(const DecompositionStep &st)
{
  const Scene &s = st.scene;
  json j{{"excitation", excitation_name(s.operating_point.excitation)},
         {"modulus_factor", s.motor.stator.modulus_factor},
         {"rigid_rotor", s.motor.rotor.rigid}};
  if (st.model == "fem" && s.fem)
  {
    j["modulus_calibrated"]  = st.calibrated_modulus;
    j["plane_condition"]     = s.fem->plane_condition;
    j["layer_model"]         = s.fem->layer_model;
    j["tangential_coupling"] = s.fem->tangential_coupling;
  }
  return j;
}

void add_deltas(json &row, const json &previous) { add_row_deltas(row, previous, quantities()); }

/// The family a row's error bar comes from (coarsest first) and which member the row itself is.
struct RowFamily
{
  std::vector<Scene> members;
  std::size_t        reported = 0;
  std::string        description, unavailable;
};

RowFamily row_family(const DecompositionStep &st, const std::string &kind)
{
  RowFamily f;
  const Scene &s = st.scene;
  if (st.model == "reduced")
  {
    // Fourier truncation, as reduced_error_estimates: N, 2N, 4N, the row being N
    const int n = s.reduced->harmonics;
    for (int level = 0; level < 3; ++level)
    {
      f.members.push_back(s);
      f.members.back().reduced->harmonics = n << level;
    }
    f.description = fmt::format("N = {}, {}, {}", n, 2 * n, 4 * n);
    return f;
  }
  // The coarsened family is trusted only where its coarsest member is no coarser than the FE
  // convergence study's coarsest level (16 cells per wavelength, 4 through the stator), where
  // the estimates were checked against much finer meshes. Below that it was seen to fail: on 32 x
  // 16 its c bar (observed order 8.4 from a pre-asymptotic 8 x 4 member) was half the difference
  // to 64 x 32. Such a row takes the bracketing family instead.
  const bool coarse_enough = s.fem->cells_per_wavelength >= 4 * 16 && s.fem->stator_cells_through_height >= 4 * 4;
  try
  {
    if (kind == "bracketing" || !coarse_enough)
      f.members = {coarsened_fem_mesh(s, 1), s, refined_fem_mesh(s, 1)}, f.reported = 1;
    else
      f.members = {coarsened_fem_mesh(s, 2), coarsened_fem_mesh(s, 1), s}, f.reported = 2;
  }
  catch (const SceneError &e)
  {
    f.unavailable = e.what();
    f.members.clear();
    return f;
  }
  for (std::size_t i = 0; i < f.members.size(); ++i)
    f.description += fmt::format("{}{}x{}{}", i ? ", " : "", f.members[i].fem->cells_per_wavelength,
                                 f.members[i].fem->stator_cells_through_height, i == f.reported ? " (the row)" : "");
  f.description = fmt::format("p{} ", s.fem->degree) + f.description +
                  (kind != "bracketing" && !coarse_enough ? " (bracketing: coarsened by 4 would leave fewer than 16 x 4 cells)" : "");
  return f;
}
/// Solves the other members of the row's family and writes "<q>_error_estimate" (absolute, as
/// studies.error_estimates) beside every value of the row, with the family in `error_estimates`.
void add_error_bars(json &row, const DecompositionStep &st, const std::string &kind)
{
  if (kind == "none" || !row.value("converged", false))
    return;
  const auto t0 = Clock::now();
  const auto c0 = std::clock();
  const RowFamily f = row_family(st, kind);
  if (!f.unavailable.empty())
  {
    row["error_estimates_failure"] = f.unavailable;
    return;
  }
  std::vector<json> members;
  for (std::size_t i = 0; i < f.members.size(); ++i)
  {
    if (i == f.reported)
      members.push_back(row);
    else if (st.model == "reduced")
      members.push_back(reduced_row(f.members[i]));
#ifdef USM_HAVE_FEM_PLANAR
    else
      members.push_back(fem_row(f.members[i]));
#endif
  }
  json estimates = json::object();
  for (const auto &q : quantities())
  {
    if (!row[q].is_number())
      continue;
    std::vector<double> values;
    for (const auto &m : members)
      values.push_back(m.value(q, json()).is_number() ? m[q].get<double>() : NAN);
    estimates[q]                = estimate_json(values, f.description, f.reported);
    row[q + "_error_estimate"]  = estimates[q]["error_estimate"];
  }
  row["error_estimates"]            = estimates;
  row["error_estimates_wall_time_s"] = seconds_since(t0);
  row["error_estimates_cpu_time_s"]  = cpu_seconds_since(c0);
}
} // namespace

namespace
{
/// The label of the last row that was solved ("no change" rows repeat it).
std::string last_solved(const std::vector<DecompositionStep> &chain)
{
  return chain.back().recomputed ? chain.back().step : chain.back().same_as;
}

/// Rows 0, 0b: the reduced model as given and its own sensitivity to the excitation shape.
void add_reduced_rows(const Scene &scene, std::vector<DecompositionStep> &chain)
{
  DecompositionStep s;
  s.step   = "0";
  s.model  = "reduced";
  s.scene  = scene;
  s.change = fmt::format("reduced (beam) model, the scene as given ({} excitation)", excitation_name(scene.operating_point.excitation));
  if (!scene.reduced)
    s.unavailable = "the scene names no reduced model (models.reduced)";
  chain.push_back(s);
  s.step    = "0b";
  s.setting = DecompositionSetting::excitation;
  if (scene.operating_point.excitation == Excitation::first_harmonic)
  {
    s.recomputed = false;
    s.same_as    = last_solved(chain);
    s.change     = "no change (scene has first-harmonic excitation)";
  }
  else
  {
    s.scene.operating_point.excitation = Excitation::first_harmonic;
    s.change = "first-harmonic excitation (M^ cos kx) instead of the square wave";
  }
  chain.push_back(s);
}

/// The FE rows' scenes: the scene with one FE configuration, the modulus calibrated where the
/// configuration asks. The free stator's periodic cell sees the stator, its discretisation and the
/// plane condition; of the settings the chain moves only the plane condition, so one calibration
/// per condition (cached).
class FeRowMaker
{
public:
  FeRowMaker(const Scene &scene, const ModulusCalibrator &calibrate) : scene(scene), calibrate(calibrate) {}

  DecompositionStep step(const std::string &label, const DecompositionSetting setting, const FemConfiguration &c)
  {
    DecompositionStep s;
    s.step               = label;
    s.model              = "fem";
    s.setting            = setting;
    s.calibrated_modulus = c.calibrated_modulus;
    calibration_failure.clear();
    s.scene = scene_for(c);
#ifndef USM_HAVE_FEM_PLANAR
    s.unavailable = "this build has no FE planar model";
#endif
    if (!scene.fem)
      s.unavailable = "the scene names no FE model (models.fem)";
    else if (c.calibrated_modulus && !calibrate)
      s.unavailable = "this build cannot calibrate the modulus (no FE modal model)";
    else if (c.calibrated_modulus && !std::isfinite(s.scene.motor.stator.modulus_factor))
      s.unavailable = calibration_failure.empty() ? "modulus calibration failed (see the row that calibrated it)" : calibration_failure;
    return s;
  }

private:
  Scene scene_for(const FemConfiguration &c)
  {
    Scene s = scene;
    if (!s.fem)
      return s;
    s.operating_point.excitation = c.excitation;
    s.fem->plane_condition       = c.plane_condition;
    s.fem->layer_model           = c.layer_model;
    s.motor.rotor.rigid          = c.rigid_rotor;
    s.fem->tangential_coupling   = c.tangential_coupling;
    s.fem->modulus_calibration   = "none"; // the row itself says whether the factor is calibrated
    if (c.calibrated_modulus && calibrate)
    {
      if (!calibrated_factor.count(c.plane_condition))
      {
        try
        {
          calibrated_factor[c.plane_condition] = calibrate(s).motor.stator.modulus_factor;
        }
        catch (const std::exception &e)
        {
          if (ends_the_decomposition(e))
            throw;
          calibration_failure = std::string("modulus calibration: ") + e.what();
          calibrated_factor[c.plane_condition] = NAN;
        }
      }
      s.motor.stator.modulus_factor = calibrated_factor[c.plane_condition];
    }
    return s;
  }

  const Scene                  &scene;
  const ModulusCalibrator      &calibrate;
  std::map<std::string, double> calibrated_factor;
  std::string                   calibration_failure;
};

/// One move of the chain: sets one FE setting to the scene's value; where it already is, the row
/// is "no change".
struct Move
{
  std::string                                          step;
  DecompositionSetting                                 setting;
  std::function<bool(const FemConfiguration &)>        differs;
  std::function<void(FemConfiguration &)>              apply;
  std::function<std::string(const FemConfiguration &)> change, same; ///< of the configuration before the move
};

/// Moves 2..7 from the beam-like configuration towards the scene's own (`own`); `chain` is read
/// when a move describes itself (the calibrated factor of the row before it).
std::vector<Move> moves_towards(const FemConfiguration &own, const Scene &scene, const std::vector<DecompositionStep> &chain)
{
  return {
    {"2", DecompositionSetting::excitation, [&](const FemConfiguration &x) { return x.excitation != own.excitation; },
     [&](FemConfiguration &x) { x.excitation = own.excitation; },
     [&](const FemConfiguration &x) {
       return fmt::format("{} excitation instead of {}", excitation_name(own.excitation), excitation_name(x.excitation));
     },
     [&](const FemConfiguration &x) { return fmt::format("no change (scene has {} excitation)", excitation_name(x.excitation)); }},
    {"3", DecompositionSetting::modulus,
     [&](const FemConfiguration &x) { return x.calibrated_modulus != own.calibrated_modulus; },
     [&](FemConfiguration &x) { x.calibrated_modulus = own.calibrated_modulus; },
     [&](const FemConfiguration &) {
       return fmt::format("the scene's modulus factor {:g} (uncalibrated) instead of the calibrated {:.4f}",
                          scene.motor.stator.modulus_factor, chain.back().scene.motor.stator.modulus_factor);
     },
     [&](const FemConfiguration &) {
       return std::string("no change (scene has the modulus calibrated to the beam's free frequency)");
     }},
    {"4", DecompositionSetting::plane_condition, [&](const FemConfiguration &x) { return x.plane_condition != own.plane_condition; },
     [&](FemConfiguration &x) { x.plane_condition = own.plane_condition; },
     [&](const FemConfiguration &x) {
       return fmt::format("plane {} instead of plane {}{}", own.plane_condition, x.plane_condition,
                          x.calibrated_modulus ? " (modulus calibrated again for it)" : "");
     },
     [&](const FemConfiguration &x) { return fmt::format("no change (scene has plane {})", x.plane_condition); }},
    {"5", DecompositionSetting::layer_model, [&](const FemConfiguration &x) { return x.layer_model != own.layer_model; },
     [&](FemConfiguration &x) { x.layer_model = own.layer_model; },
     [&](const FemConfiguration &) { return std::string("continuum layer instead of the point (foundation) layer"); },
     [&](const FemConfiguration &) { return std::string("no change (scene has the point (foundation) layer)"); }},
    {"6", DecompositionSetting::rotor, [&](const FemConfiguration &x) { return x.rigid_rotor != own.rigid_rotor; },
     [&](FemConfiguration &x) { x.rigid_rotor = own.rigid_rotor; },
     [&](const FemConfiguration &) { return std::string("flexible rotor strip instead of the rigid rotor"); },
     [&](const FemConfiguration &) { return std::string("no change (scene has a rigid rotor)"); }},
    {"7", DecompositionSetting::tangential_coupling,
     [&](const FemConfiguration &x) { return x.tangential_coupling != own.tangential_coupling; },
     [&](FemConfiguration &x) { x.tangential_coupling = own.tangential_coupling; },
     [&](const FemConfiguration &) { return std::string("F_T fed back to the stator"); },
     [&](const FemConfiguration &) { return std::string("no change (scene has F_T not fed back, the paper's decoupling)"); }},
  };
}
} // namespace

std::vector<DecompositionStep> decomposition_chain(const Scene &scene, const ModulusCalibrator &calibrate)
{
  std::vector<DecompositionStep> chain;
  add_reduced_rows(scene, chain);

  // 1..7: the FE strip, from the configuration closest to the beam's assumptions to the scene's own
  const FemConfiguration beam_like{Excitation::first_harmonic, true, "stress", "foundation", true, false};
  const FemConfiguration own =
    scene.fem ? FemConfiguration{scene.operating_point.excitation, scene.fem->modulus_calibration == "free_frequency",
                                 scene.fem->plane_condition,        scene.fem->layer_model,
                                 scene.motor.rotor.rigid,           scene.fem->tangential_coupling}
              : beam_like;
  FeRowMaker fe(scene, calibrate);
  FemConfiguration c = beam_like;
  {
    DecompositionStep s = fe.step("1", DecompositionSetting::model, c);
    s.change = fmt::format("FE strip instead of the beam, in the configuration closest to the beam's assumptions: "
                           "stator modulus factor {} calibrated so that the strip's free k-mode lies on the beam's "
                           "free frequency, first-harmonic excitation, plane stress, point (foundation) layer, "
                           "rigid rotor{}, F_T not fed back",
                           std::isfinite(s.scene.motor.stator.modulus_factor) && calibrate
                             ? fmt::format("{:.4f}", s.scene.motor.stator.modulus_factor)
                             : std::string("(not calibrated)"),
                           scene.motor.rotor.rigid ? "" : " (the reduced rows: the scene's flexible rotor)");
    chain.push_back(s);
  }
  for (const auto &m : moves_towards(own, scene, chain))
  {
    if (!scene.fem) // nothing to move towards: every FE row says why it is missing
    {
      DecompositionStep s = fe.step(m.step, m.setting, c);
      s.change = "FE row (no FE model in the scene)";
      chain.push_back(s);
      continue;
    }
    if (!m.differs(c))
    {
      DecompositionStep s = chain.back();
      s.step       = m.step;
      s.setting    = m.setting;
      s.change     = m.same(c);
      s.same_as    = last_solved(chain);
      s.recomputed = false;
      chain.push_back(s);
      continue;
    }
    const std::string change = m.change(c);
    m.apply(c);
    DecompositionStep s = fe.step(m.step, m.setting, c);
    s.change = change;
    chain.push_back(s);
  }
  return chain;
}

void add_row_deltas(json &row, const json &previous, const std::vector<std::string> &names)
{
  json d = json::object(), dr = json::object(), de = json::object(), resolved = json::object();
  for (const auto &q : names)
  {
    const json &a = row[q], &b = previous[q];
    d[q] = dr[q] = de[q] = resolved[q] = nullptr;
    if (!a.is_number() || !b.is_number())
      continue;
    const double x = a.get<double>(), y = b.get<double>();
    d[q]  = x - y;
    // (x - y) / y: for a negative no-load speed, + means faster (the magnitude grows)
    dr[q] = num(y != 0 ? (x - y) / y : NAN);
    const json &ea = row.value(q + "_error_estimate", json()), &eb = previous.value(q + "_error_estimate", json());
    if (ea.is_number() && eb.is_number())
    {
      const double bar = ea.get<double>() + eb.get<double>();
      de[q]            = bar;
      resolved[q]      = std::abs(x - y) > bar;
    }
  }
  row["delta"]                = d;
  row["delta_relative"]       = dr;
  row["delta_error_estimate"] = de;
  row["delta_resolved"]       = resolved;
}

json solve_decomposition_row(const DecompositionStep &st, const std::string &error_bars)
{
  json r;
  if (st.model == "reduced")
    r = reduced_row(st.scene);
#ifdef USM_HAVE_FEM_PLANAR
  else
    r = fem_row(st.scene);
#else
  else
  {
    r = blank_row();
    r["failure"] = "this build has no FE planar model";
  }
#endif
  if (r.value("converged", false) && error_bars != "none")
    add_error_bars(r, st, error_bars);
  return r;
}

json run_decomposition(const Scene &scene, const std::function<void(const std::string &)> &progress)
{
  const auto t0  = Clock::now();
  const auto c0  = std::clock();
  auto       say = [&](const std::string &m) {
    if (progress)
      progress(m);
  };
  json              calibrations = json::array();
  ModulusCalibrator calibrate;
#if defined(USM_HAVE_FEM_PLANAR) && defined(USM_HAVE_FEM_MODAL)
  calibrate = [&](const Scene &s) {
    const double target = fem::beam_free_frequency_hz(s);
    say(fmt::format("decomposition: FE stator modulus calibrated to the beam's free frequency {:.2f} kHz (plane {})",
                    1e-3 * target, s.fem->plane_condition));
    const auto              tc = Clock::now();
    fem::ModulusCalibration c{};
    Scene                   calibrated = fem::with_calibrated_modulus(s, target, &c);
    calibrations.push_back({{"plane_condition", s.fem->plane_condition}, {"modulus_factor", c.factor}, {"target_hz", c.target_hz},
                            {"achieved_hz", c.achieved_hz}, {"cell_solves", c.iterations}, {"wall_time_s", seconds_since(tc)}});
    return calibrated;
  };
#endif
  const std::vector<DecompositionStep> chain = decomposition_chain(scene, calibrate);

  json                        rows = json::array();
  std::map<std::string, json> solved; // by step, for the "no change" rows
  for (const auto &st : chain)
  {
    json r;
    if (!st.recomputed)
    {
      r                  = solved.at(st.same_as);
      r["wall_time_s"]   = 0.0;
      r["cpu_time_s"]    = 0.0;
      if (r.contains("error_estimates_wall_time_s")) // its bar is the solved row's, not solved again either
        r["error_estimates_wall_time_s"] = r["error_estimates_cpu_time_s"] = 0.0;
      r["same_as"]       = st.same_as;
      r.erase("solves");
    }
    else if (!st.unavailable.empty())
    {
      r                = blank_row();
      r["failure"]     = st.unavailable;
      r["wall_time_s"] = 0.0;
      r["cpu_time_s"]  = 0.0;
    }
    else
    {
      say(fmt::format("decomposition: row {} ({}): {}{}", st.step, st.model, st.change,
                      scene.studies.decomposition_error_bars == "none"
                        ? std::string()
                        : ", with error bars (" + (st.model == "reduced" ? std::string("truncation") : scene.studies.decomposition_error_bars + " mesh") + " family)"));
      r = solve_decomposition_row(st, scene.studies.decomposition_error_bars);
      if (!r.value("converged", false))
        say(fmt::format("decomposition: row {} not computed: {}", st.step, r.value("failure", std::string())));
    }
    r["step"]       = st.step;
    r["change"]     = st.change;
    r["model"]      = st.model;
    r["setting"]    = setting_name(st.setting);
    r["recomputed"] = st.recomputed;
    r["settings"]   = settings_json(st);
    if (st.recomputed)
      solved[st.step] = r;
    if (!rows.empty())
      add_deltas(r, rows.back());
    rows.push_back(r);
  }
  bool all = true;
  for (const auto &r : rows)
    all = all && r.value("converged", false);
  return json{{"rows", rows}, {"converged", all}, {"modulus_calibrations", calibrations},
              {"error_bars", scene.studies.decomposition_error_bars}, {"wall_time_s", seconds_since(t0)},
              {"cpu_time_s", cpu_seconds_since(c0)}};
}

} // namespace usm::compare

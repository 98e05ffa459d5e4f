// The reduced-vs-FE difference taken apart one change at a time (issue 11 §2). Every row is solved
// in this run; the README's hand-computed table is what this study replaces.
#include <usm/compare/decomposition.hpp>
#include "decomposition_rows.h"
#include "harness_support.h"
#include <usm/compare/error_estimates.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/independent_solves.hpp>
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <ctime>
#include <functional>
#include <map>
#include <vector>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::seconds_since;
using namespace decomposition_rows;

namespace
{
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
/// per condition and mesh (cached): the rows' mesh and their error-bar families' members.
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
    if (s.unavailable.empty() && c.calibrated_modulus) // the bar's members calibrated on their own meshes
      calibrate_row_family(s, scene.studies.decomposition_error_bars, [&](Scene member) {
        member.motor.stator.modulus_factor = scene.motor.stator.modulus_factor; // from where the row's calibration started
        return factor_on(member);
      });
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
      try
      {
        s.motor.stator.modulus_factor = factor_on(s);
      }
      catch (const std::exception &e)
      {
        if (support::ends_the_harness_run(e))
          throw;
        calibration_failure = std::string("modulus calibration: ") + e.what();
        s.motor.stator.modulus_factor = NAN;
      }
    }
    return s;
  }

  /// The calibrated factor of a scene's plane condition and mesh, calibrated once: the first call
  /// throws what the calibration throws, later ones return NaN for it
  double factor_on(const Scene &s)
  {
    const std::string k = key(s);
    if (!calibrated_factor.count(k))
    {
      calibrated_factor[k] = NAN; // a failure is not tried again
      calibrated_factor[k] = calibrate(s).motor.stator.modulus_factor;
    }
    return calibrated_factor[k];
  }
  static std::string key(const Scene &s) { return s.fem->plane_condition + " " + fem_mesh_name(s); }

  const Scene                  &scene;
  const ModulusCalibrator      &calibrate;
  std::map<std::string, double> calibrated_factor; ///< by plane condition and mesh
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

json run_decomposition(const Scene &scene, const std::function<void(const std::string &)> &progress, const bool concurrent)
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
    say(fmt::format("decomposition: FE stator modulus calibrated to the beam's free frequency {:.2f} kHz (plane {}, {})",
                    1e-3 * target, s.fem->plane_condition, fem_mesh_name(s)));
    // a failure: recorded, then the row's (or its member's)
    return recorded_calibration(s, target, {{"plane_condition", s.fem->plane_condition}}, calibrations);
  };
#endif
  const std::vector<DecompositionStep> chain = decomposition_chain(scene, calibrate);

  // the rows to solve, each on its own (independent: at once where `concurrent`); the chain's
  // other rows are copies or blanks
  auto bars_note = [&](const DecompositionStep &st) {
    return scene.studies.decomposition_error_bars == "none"
             ? std::string()
             : ", with error bars (" + (st.model == "reduced" ? std::string("truncation") : scene.studies.decomposition_error_bars + " mesh") +
                 " family)";
  };
  std::vector<json>        solved_rows(chain.size());
  std::vector<std::size_t> to_solve;
  std::size_t              rows_at_once = 1;
  for (std::size_t i = 0; i < chain.size(); ++i)
    if (chain[i].recomputed && chain[i].unavailable.empty())
      to_solve.push_back(i);
  say(fmt::format("decomposition: {} rows to solve{}", to_solve.size(), concurrent ? ", independent rows at once" : ""));
  {
    // a row's progress line when it ends (one at a time)
    auto finished = [&](const std::size_t k) {
      const DecompositionStep &st = chain[to_solve[k]];
      const json              &r  = solved_rows[to_solve[k]];
      if (r.value("converged", false))
        say(fmt::format("decomposition: row {} ({}): {}{}: {:.1f} s", st.step, st.model, st.change, bars_note(st),
                        r.value("wall_time_s", 0.0) + r.value("error_estimates_wall_time_s", 0.0)));
      else
        say(fmt::format("decomposition: row {} not computed: {}", st.step, r.value("failure", std::string())));
    };
#ifdef USM_HAVE_FEM_PLANAR
    // the rows' FE solves are on MPI_COMM_SELF (fem_row's options): the helper's options unused
    std::vector<fem::IndependentSolve> tasks;
    for (const std::size_t i : to_solve)
      tasks.push_back([&, i](const fem::SolveOptions &) {
        solved_rows[i] = solve_decomposition_row(chain[i], scene.studies.decomposition_error_bars);
      });
    rows_at_once = fem::independent_solve_workers(fem::SolveOptions{}, concurrent, tasks.size());
    fem::run_independent_solves(tasks, fem::SolveOptions{}, concurrent, finished);
#else
    for (std::size_t k = 0; k < to_solve.size(); ++k)
    {
      solved_rows[to_solve[k]] = solve_decomposition_row(chain[to_solve[k]], scene.studies.decomposition_error_bars);
      finished(k);
    }
#endif
  }

  json                        rows = json::array();
  std::map<std::string, json> solved; // by step, for the "no change" rows
  for (std::size_t i = 0; i < chain.size(); ++i)
  {
    const DecompositionStep &st = chain[i];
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
      r = solved_rows[i];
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
              {"error_bars", scene.studies.decomposition_error_bars}, {"rows_solved_at_once", rows_at_once},
              {"wall_time_s", seconds_since(t0)},
              {"cpu_time_s", cpu_seconds_since(c0)}};
}

} // namespace usm::compare

// The rooms of one scene's run in the harness (compare_scene, harness.cpp), internal to
// comparisons/src: the run's state that every room reads (SceneRunState), the model runs
// (runs.cpp), the summary rows (comparison_table.cpp), the overlay plots (plots.cpp), the
// assumption audit (audit.cpp), convergence and cost (convergence_and_cost.cpp) and the stability
// suite (stability.cpp). No deal.II header here: the FE parts are reached through usm/fem/planar.hpp.
#pragma once

#include "harness_support.h"
#include <usm/compare/harness.hpp>
#include <usm/results.hpp>
#include <usm/scene.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace usm::compare::rooms
{
/// A study's result in a model summary (NaN: the study was not run or did not converge; a key
/// missing from a section that is there throws, naming it)
inline double get(const nlohmann::json &j, const std::string &pointer) { return support::study_number(j, pointer); }

/// The relative change of a against b, support::relative_change: (a - b) / b.
inline double rel(double a, double b) { return support::relative_change(a, b); }

/// The scene with one change.
Scene with(const Scene &base, const std::function<void(Scene &)> &change);

/// What the harness keeps of a scene's run: the scene (and as the FE runs it), the options, the
/// models' summaries and the FE curves the overlay plots draw. Filled by the model runs, read by
/// the studies after them.
struct SceneRunState
{
  SceneRunState(const Scene &scene, const Options &o) : scene(scene), fem_scene(scene), o(o) {}

  Scene          scene;
  Scene          fem_scene; ///< the scene as the FE runs it (modulus calibrated if the scene asks)
  nlohmann::json calibration;
  Options        o;
  nlohmann::json reduced;
  nlohmann::json fem;
  nlohmann::json decomposition_rows = nlohmann::json::array(); ///< the decomposition study's rows, when it ran
  nlohmann::json radial_variation; ///< assumption 7 measured (radial_variation.hpp), when the annular study ran
  Table          fem_samples{{"x_m", "normal_force_n_m", "compression_m", "stator_top_m"}};
  Table          fem_speed_force{{"rotor_speed_m_s", "motor_force_n", "subzones"}};
  std::vector<Table> fem_resonance;

  /// Progress line "compare [<scene>]: m" if the options ask for progress.
  void say(const std::string &m) const;
#ifdef USM_HAVE_FEM_PLANAR
  /// The settings of the harness's FE solves: the program's (communicator, solver settings), quiet
  fem::SolveOptions fem_options() const;
#endif
};

// runs.cpp: the reduced model at one point and the FE model's studies
struct ReducedPoint
{
  bool        converged = false;
  std::string error;
  double      alpha = NAN, b = NAN, c = NAN, amplitude_peak = NAN, moment = NAN, condition = NAN;
  int         iterations = 0;
  double      stall = NAN, no_load = NAN, relaxation = NAN;
  double      time = 0;
};

/// Normal state (+ speed-force if asked) of the reduced model, with a conditioning estimate of
/// the Newton matrix at the solution (2-norm condition number of the scaled Jacobian).
ReducedPoint   reduced_point(const Scene &scene, bool speed_force, int harmonics);
nlohmann::json point_json(const ReducedPoint &p);

#ifdef USM_HAVE_FEM_PLANAR
/// The FE normal contact as usm-fem writes it (fem::normal_contact_json: one formatting, one name
/// per quantity), with converged and failure; a value that was not computed is absent (null), never
/// a zero that looks like a result.
nlohmann::json fem_normal_json(const Scene &scene, const fem::NormalContactResult &r);
#endif

/// The FE studies the scene names (normal contact, modal, reference state, speed-force,
/// resonance), their CSV files in out_dir/fem; fills the state's FE curves.
nlohmann::json run_fem(SceneRunState &st);

// comparison_table.cpp
/// The summary table's rows (quantity | paper | reduced | FE), the paper's values as data; rows no
/// model filled are dropped.
nlohmann::json comparison_rows(const SceneRunState &st);

// report.cpp
/// The report's "Error bars" section of a scene's result: every family behind the bars (values,
/// behaviour, observed order, estimate), how the FE jump members' sweeps ended, and for a
/// calibrated scene the two parts of each planar bar.
std::string error_bars_section(const nlohmann::json &scene_result);

// plots.cpp
/// The overlays of reduced and FE (normal force, resonance, speed-force) where both ran.
void write_overlay_plots(const SceneRunState &st);

// audit.cpp
/// The assumption audit (formulation §7): base point and one or more items per assumption.
nlohmann::json audit(const SceneRunState &st);
/// Assumption 1's note on the thickness: the dispersion diagnostics' beams of the strip's material
/// at n = 1 against the strip's branch, one thickness effect at a time, and the FE stator top's
/// first harmonic against the mid-plane's beside the first-order Poisson thinning (each "" where
/// the FE summary has none).
std::string thickness_effects_note(const nlohmann::json &fem_summary, const Scene &scene);

// convergence_and_cost.cpp
nlohmann::json convergence_and_cost(const SceneRunState &st);

// stability.cpp
/// Stiff and extreme cases of the reduced model: parameter sweeps and rotor speeds.
nlohmann::json stability(const SceneRunState &st);
} // namespace usm::compare::rooms

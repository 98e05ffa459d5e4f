// Causal decomposition of the reduced-vs-FE difference (issue 11 §2): a chain of runs from the
// reduced model on the scene as given to the FE model in the scene's own configuration, each row
// changing exactly one thing against the row before, every row computed in this run.
#pragma once

#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace usm::compare
{
/// The one setting a row of the chain changes against the row before.
enum class DecompositionSetting
{
  none,                ///< row 0: the scene as given
  excitation,          ///< operating_point.excitation
  model,               ///< the reduced beam model -> the FE strip in its configuration closest to the beam
  modulus,             ///< motor.stator.modulus_factor: calibrated to the beam's free frequency <-> the scene's
  plane_condition,     ///< models.fem.plane_condition
  layer_model,         ///< models.fem.layer_model
  rotor,               ///< motor.rotor.rigid
  tangential_coupling, ///< models.fem.tangential_coupling
};

/// One row of the chain: the scene it solves and what it changes.
struct DecompositionStep
{
  std::string          step;   ///< "0", "0b", "1", ..., "7"
  std::string          change; ///< against the row before; "no change (scene has ...)" where it would change nothing
  std::string          model;  ///< "reduced" | "fem"
  DecompositionSetting setting = DecompositionSetting::none;
  /// false: on this scene the row changes nothing, so it is not solved again and repeats the
  /// values of row `same_as`
  bool        recomputed = true;
  std::string same_as;
  /// FE rows: the stator modulus factor is calibrated so that the 2D strip's free k-mode lies on
  /// the beam's free frequency (the factor is then in `scene`)
  bool        calibrated_modulus = false;
  /// FE rows with calibrated_modulus: the factor calibrated on each mesh of the row's error-bar
  /// family (coarsest first, as the family's members; the row's own mesh holds the row's factor).
  /// Such a row's FE model is "the strip whose free k-mode lies on the target" on every mesh: its
  /// bar adds the calibration's own mesh error, this family's bar times the row's sensitivity to
  /// the factor (solve_decomposition_row). Empty: no such part. NaN: that mesh's calibration
  /// failed (the row's bars are then absent).
  std::vector<double> family_modulus_factors;
  std::string unavailable; ///< non-empty: why the row cannot be computed (no such model in the scene or build)
  Scene       scene;       ///< what the row solves
};

/// Returns the scene with motor.stator.modulus_factor calibrated to the beam's free frequency
/// (the harness passes fem::with_calibrated_modulus; a test may pass a stand-in, so that the chain
/// can be checked without solving). Empty: this build cannot calibrate, the rows that need it are
/// marked unavailable.
using ModulusCalibrator = std::function<Scene(const Scene &)>;

/// The chain of rows for a scene, without solving anything but the modulus calibrations:
///   0  reduced, the scene as given;  0b  reduced, first-harmonic excitation;
///   1  FE strip closest to the beam's assumptions: modulus calibrated to the beam's free frequency,
///      first-harmonic excitation, plane stress, point (foundation) layer, rigid rotor, F_T not fed back;
///   2..7  towards the scene's own FE settings one at a time: excitation, the scene's modulus factor,
///      plane condition, layer model, rotor model, F_T fed back.
/// The last row is the scene's own FE configuration (with models.fem.modulus_calibration =
/// free_frequency: calibrated as usm-fem does). Where the calibration is kept across a change of the
/// plane condition, the factor is calibrated again for the new condition (the 2D strip's free
/// frequency depends on it), so that row changes the factor with the plane condition.
std::vector<DecompositionStep> decomposition_chain(const Scene &scene, const ModulusCalibrator &calibrate);

/// Solves the chain (decomposition_chain) and returns
///   {rows: [{step, change, model, converged, failure, alpha, b_m, c_m, moment_amplitude_n,
///            stall_force_n, no_load_speed_m_s, stator_surface_speed_peak_m_s, wall_time_s,
///            delta: {...}, delta_relative: {...}, ...}], wall_time_s}
/// Each solved row carries "<q>_error_estimate" for its values and `error_estimates` (the family,
/// studies.decomposition.error_bars: FE mesh coarsened by 4 and 2, or by 2 and refined by 2;
/// reduced N, 2N, 4N); each change its bar `delta_error_estimate` (the two rows' bars summed) and
/// `delta_resolved` (|delta| larger than that bar).
/// Reduced rows as the reduced model's normal_contact and speed_force studies compute them; FE rows
/// by the FE drivers the harness's FE studies use (fem::normal_contact_study and
/// fem::speed_force_study, each checked for admissibility). A value not computed is null, never 0.
/// The rows' solves are independent and, with `concurrent` (the harness: where it runs as one
/// process), run at once (fem::run_independent_solves); the rows are those solved one after the
/// other, their cpu_time_s each row's own thread's.
nlohmann::json run_decomposition(const Scene &scene, const std::function<void(const std::string &)> &progress,
                                 bool concurrent = true);

/// The change of each quantity `names` of `row` against `previous` (absent where either is
/// absent): delta, delta_relative, and the bar of the change delta_error_estimate, the sum of the
/// two rows' "<q>_error_estimate" (conservative: rows on one mesh family share part of their
/// discretisation error), with delta_resolved = |delta| larger than that bar.
void add_row_deltas(nlohmann::json &row, const nlohmann::json &previous, const std::vector<std::string> &names);

/// Text of a row of a one-change-at-a-time chain (the decomposition's and the radial variation's
/// tables): "x ± e" of row[q] times scale (x by `format`, e, the row's q_error_estimate, to two
/// significant digits), "x" without a bar, "—" without x.
std::string row_value_with_bar(const nlohmann::json &row, const std::string &q, double scale, const char *format);

/// The relative change of row[q] against the row above ("+x.x %", "0" for the same state, "—"
/// without one), marked " (within bars)" where delta_resolved says it is not larger than the two
/// rows' bars (add_row_deltas).
std::string row_change(const nlohmann::json &row, const std::string &q);

/// row_change's parts: the relative change alone ("+x.x %", "0", "—") and whether it is a change
/// that the two rows' bars do not resolve (nonzero, delta_resolved false).
std::string row_change_percent(const nlohmann::json &row, const std::string &q);
bool        row_change_within_bars(const nlohmann::json &row, const std::string &q);

/// The row of `rows` whose "step" is `step` (nullptr: none).
const nlohmann::json *row_of_step(const nlohmann::json &rows, const std::string &step);

/// One row solved as run_decomposition solves it (the reduced model's or the FE's studies, values
/// as the rows above), with its error bars from the family `error_bars` (coarsened | bracketing |
/// none; reduced rows: N, 2N, 4N). For other chains of one change at a time (radial_variation.hpp).
nlohmann::json solve_decomposition_row(const DecompositionStep &step, const std::string &error_bars);

/// Assumption 1 of the audit split by the rows (issue 11 §2), as audit items {assumption, test,
/// contact_length, stall_force, no_load_speed (relative changes), resonance_frequency (null),
/// note}: 1a the model change at matched free k-mode (row 1 against 0b), 1b the excitation's
/// harmonics at matched k-mode (2 against 1), 1c the dispersion mismatch of the modulus factor (3
/// against 2). A change the later row's `delta_resolved` marks as not larger than the two rows'
/// bars is named in the note (each part's rows are neighbours in the chain; if not, logic_error).
/// Missing or failed rows: no item.
nlohmann::json assumption_1_parts(const nlohmann::json &rows);

/// The report section: the table, and a paragraph generated from the numbers naming the steps
/// with the largest change of alpha and of the no-load speed.
std::string decomposition_markdown(const nlohmann::json &decomposition);
} // namespace usm::compare

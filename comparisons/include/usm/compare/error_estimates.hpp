// Discretisation-error estimates of the values the summary table compares (issue 11): the FE
// values on the scene's mesh from the family {mesh coarsened by 2, the mesh, refined by 2} in
// every direction (the scene's value is the middle member); the reduced values at N harmonics
// from N, 2N and 4N. Richardson / GCI (usm/convergence.hpp).
#pragma once

#include <usm/convergence.hpp>
#include <usm/scene.hpp>
#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace usm::compare
{
using ProgressFn = std::function<void(const std::string &)>;

/// The scene with every FE cell count divided by 2^level: along the wavelength and through the
/// stator, layer and rotor (never below one cell). Level 0 is the scene. Throws SceneError when
/// the wavelength would have fewer than 4 cells or a count is not divisible (the family would
/// not be a refinement by 2 in every direction).
Scene coarsened_fem_mesh(const Scene &scene, int level);

/// The scene with every FE cell count multiplied by 2^level (the refinement family of the
/// convergence study).
Scene refined_fem_mesh(const Scene &scene, int level);

/// "p<degree> <cells per wavelength>x<stator cells through the height>": an FE scene's mesh, as the
/// error estimates name their members.
std::string fem_mesh_name(const Scene &s);

/// One estimated quantity: the values of the family (coarsest first), the estimate and which
/// member of the family the summary reports.
nlohmann::json estimate_json(const std::vector<double> &values, const std::string &family, std::size_t reported,
                             const ConvergenceEstimateSettings &settings = {});

/// A calibrated FE value's bar: the family's at the held factor (`estimate`'s error_estimate) plus
/// the calibration's own mesh error `factor_error` carried by the value's sensitivity to the
/// factor, |dq/df| factor_error, with dq/df = (moved_value - value) / step. Writes
/// held_factor_error_estimate, calibration_part and the sum as error_estimate into `estimate`
/// (null where either part is unknown) and returns dq/df (NaN where unknown).
double add_calibration_part(nlohmann::json &estimate, double value, double moved_value, double step, double factor_error);

/// FE: `fem` is the harness's FE summary of the scene (models.fem); its values are the middle
/// members (the paper's decoupled no-load speed, speed_force/decoupled, too, where `fem` holds
/// it: each member computes its own decoupled curve). Returns {quantities: {"<section>/<key>":
/// estimate_json}, wall_time_s}. `options`: the program's settings of the FE planar solves
/// (communicator, solver settings; run quiet). The FE jump frequencies (resonance/sweep_*_jump_hz,
/// where `fem` has one) from each member's sweep traced to its first turning point. `scene` is the
/// scene as given: with models.fem.modulus_calibration = free_frequency the planar members hold the
/// factor calibrated on the scene's mesh, and each planar bar adds the calibration's mesh error
/// times the value's sensitivity to the factor (modulus_calibration_error in the result:
/// the factor's family, the sensitivities; each quantity's held_factor_error_estimate and
/// calibration_part); the periodic cell's frequencies come from members calibrated on their own
/// meshes (member_modulus_factors).
nlohmann::json fem_error_estimates(const Scene &scene, const nlohmann::json &fem, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                                   ,
                                   const fem::SolveOptions &options = {}
#endif
);

/// Reduced model: `reduced` is models.reduced; its values (N = models.reduced.harmonics) are the
/// coarsest members of N, 2N, 4N. The jump frequencies (resonance/sweep_*_jump_hz) from the
/// resonance curve of each member: a member whose sweep does not end at a turning point reads NaN.
nlohmann::json reduced_error_estimates(const Scene &scene, const nlohmann::json &reduced, const ProgressFn &progress);

/// Writes "<key>_error_estimate" beside every estimated value of a model summary.
void attach_error_estimates(nlohmann::json &model_summary, const nlohmann::json &estimates);
} // namespace usm::compare

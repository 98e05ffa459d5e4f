// The slender limit at a fixed beam (issue 11 §2, the cause of the FE-reduced differences at
// matched dispersion): one change, the stator's slenderness s, with the reduced model's beam held.
// The stator height becomes s h_s, its modulus E / s^3 and its density rho / s, so that rho A, E I
// and the foundation are those of the scene: the reduced model (eqs. 36-37, normal contact; F_T is
// not fed back into the normal problem) sees the same beam on every row, while the 2D strip's
// thickness corrections (shear, rotary inertia, through-thickness compliance, the surface's
// distance from the mid-plane) fall with s. Where the FE-reduced differences vanish as s -> 0, their
// cause is the strip's thickness; where they do not, something else.
#pragma once

#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif

namespace usm::compare
{
/// The scene at slenderness s: motor.stator.height_m x s, youngs_modulus_pa / s^3, density_kg_m3
/// / s (rho A and E I of the beam unchanged, to round-off); everything else as given.
Scene slender_scene(const Scene &scene, double s);

/// The rows {slenderness, stator_height_m, reduced: {alpha, b_m, c_m, moment_amplitude_n,
/// sweep_up_jump_hz, each with "<q>_error_estimate"}, fem: {the same, modulus_factor,
/// calibration_error}, delta: {q: {value, error_estimate, resolved}}, order: {q: observed order
/// in s against the row before}} for every factor of `settings` (studies.slenderness), in order,
/// and wall_time_s. The jump only where settings.resonance is set (the scene's studies.resonance). FE rows on the scene's mesh,
/// calibrated on their own mesh where models.fem.modulus_calibration = free_frequency; their
/// bars from the mesh coarsened by 4 and 2 (settings.error_bar_family "coarsened") or coarsened
/// and refined by 2 ("bracketing") at the held factor plus the calibration's mesh error
/// carried by the value's sensitivity to the factor (add_calibration_part); reduced bars from N,
/// 2N, 4N; settings.error_bars false: no bars (the tests' cheap form). A member of a bar's family
/// that cannot be solved leaves the row's values and its bars null, the reasons in the model's
/// error_bar_failures; a row whose own solve fails is "converged": false with its failure.
nlohmann::json run_slenderness(const Scene &scene, const StudySettings::Slenderness &settings,
                               const std::function<void(const std::string &)> &progress
#ifdef USM_HAVE_FEM_PLANAR
                               ,
                               const fem::SolveOptions &options = {}
#endif
);

/// The report section: the rows as a table (FE, reduced, their difference with its bar, the
/// observed order in s) and a paragraph generated from the rows ("" without rows).
std::string slenderness_markdown(const nlohmann::json &slenderness);
} // namespace usm::compare

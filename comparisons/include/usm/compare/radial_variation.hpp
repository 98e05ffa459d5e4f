// Assumption 7 measured (issue 14): the planar models assume that nothing varies across the
// contact strip. Two chains of rows, one change at a time, from the annular model (the stator
// annulus in 3D elasticity, a zone per radius) to the planar FE strip and the reduced beam at one
// radius: at the strip's mean radius r_m and at its outer radius r_a. Every row is computed in this
// run and carries its error bar; a change no larger than the two rows' bars makes no claim.
#pragma once

#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace usm::compare
{
/// The scene a planar row solves at radius r: wavelength 2 pi r / n_w, first-harmonic excitation,
/// plane stress, point (foundation) layer, rigid rotor, F_T not fed back (the annular model's
/// settings), the stator modulus factor `modulus_factor` (1: the annulus's material).
Scene planar_scene_at_radius(const Scene &scene, double radius_m, double modulus_factor);

/// Rows {chain ("mean_radius" | "outer_radius"), step, change, model, radius_m, alpha, b_m, c_m,
/// stall_torque_n_m, no_load_speed_rad_s, each with "<q>_error_estimate", delta, delta_relative,
/// delta_error_estimate, delta_resolved against the row before in its chain}, from the annular
/// study's summary `annular` (its rows A and A_u: as computed and with the drive uniform across
/// the strip) and planar rows solved here (FE strip with the modulus calibrated to the annulus's
/// free frequency, then with the annulus's material; reduced beam with the annulus's material).
/// Planar torque = -F_motor r (the annular model's sign), speed = v / r. Needs the FE planar model (else its rows say why not).
nlohmann::json run_radial_variation(const Scene &scene, const nlohmann::json &annular,
                                    const std::function<void(const std::string &)> &progress);

/// The audit's items for assumption 7 from the rows: 7a the drive's radial variation (A_u against
/// A), 7b annulus -> strip at one radius, 7c the radius the planar model is evaluated at. Empty
/// without rows.
nlohmann::json assumption_7_items(const nlohmann::json &radial_variation);

/// The report section of the annular study (models.fem.annular): headline values with their bars,
/// the zone per radius.
std::string annular_markdown(const nlohmann::json &annular);

/// The convergence section's part of the annular study: every headline value's two families (M/2,
/// M, 2M harmonics; the (r, z) mesh family) with their members, behaviour, observed order and bar
/// ("" when the study did not run or converge).
std::string annular_convergence_markdown(const nlohmann::json &annular);

/// The report section: both chains as tables with bars and a paragraph generated from the rows.
std::string radial_variation_markdown(const nlohmann::json &radial_variation);
} // namespace usm::compare

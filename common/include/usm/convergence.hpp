// Discretisation-error estimates from a sequence of solutions on systematically refined meshes
// (Richardson extrapolation with Roache's grid convergence index). One place for both models: the
// FE meshes refined in every direction together, the reduced model's Fourier truncation N.
#pragma once

#include <string>
#include <vector>

namespace usm
{
/// Rules of the estimate. Roache (1998): safety factor 1.25 where three meshes show the formal
/// order, 3 where the order is not established (oscillating, out of range, two meshes only).
struct ConvergenceEstimateSettings
{
  double formal_order       = 2.0;  ///< the order the method should show for this quantity
  double safety_factor      = 1.25; ///< monotone convergence with an order close to formal_order
  double safety_factor_poor = 3.0;  ///< anything else
  double min_order          = 0.5;  ///< an observed order below this is not trusted (used: min_order)
  /// the observed order is accepted with safety_factor if within this fraction of formal_order;
  /// the extrapolation then uses min(observed, formal) (an order above the formal one, seen on
  /// three meshes, is luck rather than a property to rely on)
  double order_tolerance    = 0.5;
  /// differences below this multiple of |value| count as round-off (converged to it)
  double round_off          = 1e-12;
};

/// What three (or two) solutions say about the finest one and about each member.
struct ConvergenceEstimate
{
  /// "monotone", "monotone_above_formal" (an order far above the formal one: bounded by the data
  /// range), "oscillatory", "divergent", "round_off", "two_levels", "one_level"
  std::string behaviour;
  double observed_order = 0; ///< NaN unless monotone
  double order_used     = 0; ///< in the extrapolation and the error bars
  double safety_factor  = 0;
  double extrapolated   = 0; ///< Richardson value (the finest value where the order is not used)
  /// estimated |error| of each input value (same order as the input), including the safety factor
  std::vector<double> error;
  bool reliable() const { return behaviour == "monotone" && safety_factor < 2.0; }
};

/// What an FE family estimates, for its formal order in h (fe_estimate_settings).
enum class FeQuantity
{
  contact,   ///< zone ends, contact fraction, forces, torques, speeds, amplitudes of the contact state
  eigenvalue ///< a frequency
};

/// The estimate's settings for an FE quantity of degree p: formal order 2 for the contact values
/// whatever p (F_N has a kink at the zone ends, eqs. 40-41), 2p for an eigenvalue (a frequency
/// converges like the energy norm squared). The one place where both FE models decide it.
ConvergenceEstimateSettings fe_estimate_settings(FeQuantity kind, unsigned int degree);

/// values[i] on meshes with spacing h_i = h_0 / ratio^i (coarsest first). Uses the finest three.
/// Every error is F_s |f_i - f_ext|: for the finest value the GCI, F_s |f_n - f_{n-1}| / (r^p - 1).
/// Oscillatory or divergent sequences (no order): |f_i - f_n| plus F_s times the larger of the
/// last two changes. An order far above the formal one: at least F_s times the range of the finest
/// three (Eca & Hoekstra 2014). Two levels: the formal order with the poor safety factor. Non-finite inputs
/// give NaN errors.
ConvergenceEstimate estimate_discretisation_error(const std::vector<double> &values, double ratio,
                                                  const ConvergenceEstimateSettings &settings = {});
} // namespace usm

// Checks that a converged solution must pass before it is reported as converged (issue 12, item 6):
// a Newton residual below tolerance is not enough where the scene sits outside the range in which
// the model means something (a target amplitude not met, a layer compressed beyond its height,
// bending strains far from linear theory, a motor force beyond the Coulomb bound).
#pragma once

#include <string>
#include <vector>

namespace usm
{
/// The limits, named and recorded with the results they judged.
struct AdmissibilityLimits
{
  double amplitude_relative   = 1e-6; ///< |achieved - target| / target of the first-harmonic amplitude
  double layer_strain_max     = 1.0;  ///< peak layer compression / layer height (penetration through the layer)
  double bending_strain_max   = 1e-2; ///< k^2 w_peak h_s / 2: linear (small-strain) theory
  double coulomb_relative     = 1e-6; ///< |F_motor| <= mu F_axial (1 + this)
  double force_balance_relative = 1e-6; ///< |n_w int F_N - F_axial| / F_axial
};

/// The limits as written into summary.json beside the results they judged (keys of the scene's "checks").
std::string admissibility_limits_json(const AdmissibilityLimits &limits);

/// Collects the violated conditions of one solution; `throw_if_violated` turns them into a
/// NotConvergedError (exit status 2) whose message names each condition and its numbers.
class AdmissibilityCheck
{
public:
  explicit AdmissibilityCheck(AdmissibilityLimits limits = {}) : limits_(limits) {}

  void amplitude(double achieved_m, double target_m);
  void layer_compression(double peak_compression_m, double layer_height_m);
  void bending_strain(double peak_deflection_m, double wave_number, double stator_height_m);
  void motor_force(double motor_force_n, double friction_coefficient, double axial_force_n);
  void force_balance(double normal_force_total_n, double axial_force_n);
  void finite(const std::string &name, double value);

  bool                            ok() const { return violations_.empty(); }
  const std::vector<std::string> &violations() const { return violations_; }
  /// "<what>: solution not admissible: <each violation>".
  std::string message(const std::string &what) const;
  /// Throws NotConvergedError(message(what)) if anything is violated.
  void throw_if_violated(const std::string &what) const;

private:
  AdmissibilityLimits      limits_;
  std::vector<std::string> violations_;
};
} // namespace usm

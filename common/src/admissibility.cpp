#include <usm/admissibility.hpp>
#include <usm/exit_status.hpp>

#include <fmt/format.h>

#include <cmath>

namespace usm
{
void AdmissibilityCheck::finite(const std::string &name, const double value)
{
  if (!std::isfinite(value))
    violations_.push_back(fmt::format("{} is not finite ({})", name, value));
}

void AdmissibilityCheck::amplitude(const double achieved_m, const double target_m)
{
  finite("stator amplitude", achieved_m);
  const double d = std::abs(achieved_m - target_m) / std::abs(target_m);
  if (!(d <= limits_.amplitude_relative))
    violations_.push_back(fmt::format("first-harmonic stator amplitude {:.6g} m misses its target {:.6g} m "
                                      "(relative {:.2e} > {:.0e})",
                                      achieved_m, target_m, d, limits_.amplitude_relative));
}

void AdmissibilityCheck::layer_compression(const double peak_compression_m, const double layer_height_m)
{
  finite("layer compression", peak_compression_m);
  const double strain = peak_compression_m / layer_height_m;
  if (!(strain <= limits_.layer_strain_max))
    violations_.push_back(fmt::format("peak layer compression {:.4g} m exceeds {:g} x the layer height {:.4g} m "
                                      "(the stator would pass through the layer)",
                                      peak_compression_m, limits_.layer_strain_max, layer_height_m));
}

void AdmissibilityCheck::bending_strain(const double peak_deflection_m, const double wave_number,
                                        const double stator_height_m)
{
  finite("stator deflection", peak_deflection_m);
  const double strain = wave_number * wave_number * std::abs(peak_deflection_m) * 0.5 * stator_height_m;
  if (!(strain <= limits_.bending_strain_max))
    violations_.push_back(fmt::format("bending strain k^2 w h_s / 2 = {:.3g} exceeds the linear-theory limit {:g} "
                                      "(peak deflection {:.4g} m)",
                                      strain, limits_.bending_strain_max, peak_deflection_m));
}

void AdmissibilityCheck::motor_force(const double motor_force_n, const double friction_coefficient,
                                     const double axial_force_n)
{
  finite("motor force", motor_force_n);
  const double bound = friction_coefficient * axial_force_n;
  if (!(std::abs(motor_force_n) <= bound * (1 + limits_.coulomb_relative)))
    violations_.push_back(fmt::format("|F_motor| = {:.6g} N exceeds the Coulomb bound mu F_axial = {:.6g} N",
                                      std::abs(motor_force_n), bound));
}

void AdmissibilityCheck::force_balance(const double normal_force_total_n, const double axial_force_n)
{
  finite("normal force", normal_force_total_n);
  const double d = std::abs(normal_force_total_n - axial_force_n) / axial_force_n;
  if (!(d <= limits_.force_balance_relative))
    violations_.push_back(fmt::format("axial force balance: n_w int F_N = {:.8g} N against F_axial = {:.8g} N "
                                      "(relative {:.2e} > {:.0e})",
                                      normal_force_total_n, axial_force_n, d, limits_.force_balance_relative));
}

std::string admissibility_limits_json(const AdmissibilityLimits &l)
{
  return fmt::format("{{\"amplitude_relative\": {:.17g}, \"layer_strain_max\": {:.17g}, \"bending_strain_max\": {:.17g}, "
                     "\"coulomb_relative\": {:.17g}, \"force_balance_relative\": {:.17g}}}",
                     l.amplitude_relative, l.layer_strain_max, l.bending_strain_max, l.coulomb_relative,
                     l.force_balance_relative);
}

std::string AdmissibilityCheck::message(const std::string &what) const
{
  return fmt::format("{}: solution not admissible: {}", what, fmt::join(violations_, "; "));
}

void AdmissibilityCheck::throw_if_violated(const std::string &what) const
{
  if (!violations_.empty())
    throw NotConvergedError(message(what));
}
} // namespace usm

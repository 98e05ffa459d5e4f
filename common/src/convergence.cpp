// Richardson extrapolation and Roache's grid convergence index (see convergence.hpp).
#include <usm/convergence.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace usm
{
ConvergenceEstimate estimate_discretisation_error(const std::vector<double> &values, const double ratio,
                                                  const ConvergenceEstimateSettings &s)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ConvergenceEstimate e;
  const std::size_t n = values.size();
  e.error.assign(n, nan);
  e.observed_order = e.order_used = e.extrapolated = nan;
  if (n == 0)
  {
    e.behaviour = "one_level";
    return e;
  }
  for (double v : values)
    if (!std::isfinite(v))
    {
      e.behaviour = "not_finite";
      return e;
    }
  const double fn = values[n - 1];
  e.extrapolated  = fn;
  if (n == 1 || !(ratio > 1))
  {
    e.behaviour = "one_level";
    return e;
  }
  const double scale = std::max(std::abs(fn), std::numeric_limits<double>::min());
  const double e_fine = fn - values[n - 2];
  // Richardson with order p: f_ext = f_n + (f_n - f_{n-1}) / (r^p - 1); errors F_s |f_i - f_ext|
  auto with_order = [&](double p, double fs) {
    e.order_used    = p;
    e.safety_factor = fs;
    e.extrapolated  = fn + e_fine / (std::pow(ratio, p) - 1.0);
    for (std::size_t i = 0; i < n; ++i)
      e.error[i] = fs * std::abs(values[i] - e.extrapolated);
  };
  if (n == 2)
  {
    e.behaviour = std::abs(e_fine) <= s.round_off * scale ? "round_off" : "two_levels";
    if (e.behaviour == "round_off")
    {
      e.safety_factor = 1.0;
      std::fill(e.error.begin(), e.error.end(), s.round_off * scale);
      return e;
    }
    with_order(s.formal_order, s.safety_factor_poor);
    return e;
  }
  const double e_coarse = values[n - 2] - values[n - 3];
  if (std::abs(e_fine) <= s.round_off * scale && std::abs(e_coarse) <= s.round_off * scale)
  {
    e.behaviour     = "round_off";
    e.safety_factor = 1.0;
    for (std::size_t i = 0; i < n; ++i)
      e.error[i] = std::abs(values[i] - fn) + s.round_off * scale;
    return e;
  }
  const double R = e_coarse != 0 ? e_fine / e_coarse : std::numeric_limits<double>::infinity();
  if (R > 0 && R < 1)
  {
    e.behaviour        = "monotone";
    e.observed_order   = std::log(1.0 / R) / std::log(ratio);
    const bool near    = std::abs(e.observed_order - s.formal_order) <= s.order_tolerance * s.formal_order;
    // an order above the formal one is not relied on (Roache: p = min(p_observed, p_formal))
    const double p     = near ? std::min(e.observed_order, s.formal_order) : std::clamp(e.observed_order, s.min_order, s.formal_order);
    with_order(p, near ? s.safety_factor : s.safety_factor_poor);
    if (!near && e.observed_order > s.formal_order)
    {
      // Far above the formal order, three members usually show an error that changes sign near the
      // middle one (a small last change by luck), not a faster rate: the data range bounds the error
      // instead (Eca & Hoekstra 2014, J. Comput. Phys. 262, p > formal: U = max(U(p_formal), F_s range)).
      const double range = std::abs(values[n - 1] - values[n - 3]);
      for (std::size_t i = 0; i < n; ++i)
        e.error[i] = std::max(e.error[i], s.safety_factor * range);
      e.behaviour = "monotone_above_formal";
    }
    return e;
  }
  // no order: the change between the finest two is not a reliable measure of the error left
  e.behaviour     = R <= 0 ? "oscillatory" : "divergent";
  e.safety_factor = s.safety_factor_poor;
  const double band = s.safety_factor_poor * std::max(std::abs(e_fine), std::abs(e_coarse));
  for (std::size_t i = 0; i < n; ++i)
    e.error[i] = std::abs(values[i] - fn) + band;
  return e;
}
ConvergenceEstimateSettings fe_estimate_settings(const FeQuantity kind, const unsigned int degree)
{
  ConvergenceEstimateSettings s;
  s.formal_order = kind == FeQuantity::eigenvalue ? 2.0 * degree : 2.0;
  return s;
}
} // namespace usm

// Shared helpers of the reduced-model tests: the reference scene with modifications, and an
// independent Gauss-Legendre quadrature.
#pragma once

#include <usm/scene.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace fixtures
{
inline usm::Scene reference(const std::vector<std::string> &sets = {})
{
  std::vector<usm::Override> o;
  for (const auto &s : sets)
    o.push_back(usm::parse_override(s));
  return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json", o);
}

/// Composite 10-point Gauss-Legendre rule with `pieces` panels on [a, b].
inline double integrate(const std::function<double(double)> &f, const double a, const double b, const int pieces = 64)
{
  static const double x[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244, 0.8650633666889845,
                              0.9739065285171717};
  static const double w[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820, 0.1494513491505806,
                              0.0666713443086881};
  double sum = 0.0;
  for (int p = 0; p < pieces; ++p)
  {
    const double lo = a + (b - a) * p / pieces, hi = a + (b - a) * (p + 1) / pieces;
    const double m = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    for (int i = 0; i < 5; ++i)
      sum += w[i] * h * (f(m - h * x[i]) + f(m + h * x[i]));
  }
  return sum;
}

/// Observed order: least-squares slope of log(error) against log(n).
inline double observed_order(const std::vector<double> &n, const std::vector<double> &err)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double m = n.size();
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    const double a = std::log(n[i]), b = std::log(err[i]);
    sx += a; sy += b; sxx += a * a; sxy += a * b;
  }
  return -(m * sxy - sx * sy) / (m * sxx - sx * sx);
}
} // namespace fixtures

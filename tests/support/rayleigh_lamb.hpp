// Independent references for the modal tests: a scalar root scan and the Rayleigh-Lamb A0 root
// of a free plate, derived here and not from the model code.
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>

namespace usm::test
{
/// First sign change of f on (a, b) by a uniform scan, refined by bisection.
inline double first_root(const std::function<double(double)> &f, const double a, const double b, const int n_scan = 4000)
{
  double x0 = a, f0 = f(a);
  for (int i = 1; i <= n_scan; ++i)
  {
    const double x1 = a + (b - a) * i / n_scan, f1 = f(x1);
    if ((f0 < 0) != (f1 < 0))
    {
      double lo = x0, hi = x1;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        ((f(mid) < 0) == (f0 < 0) ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    x0 = x1;
    f0 = f1;
  }
  throw std::runtime_error("no root in the scanned interval");
}

/// Lowest antisymmetric (flexural) Rayleigh-Lamb root of a free plate of thickness h at wave
/// number k in 2D elastodynamics with Lame constants (lambda, mu): below the shear speed,
/// (k^2 + qb^2)^2 tanh(pb d) = 4 k^2 pb qb tanh(qb d), d = h/2,
/// pb^2 = k^2 - w^2/c_L^2, qb^2 = k^2 - w^2/c_T^2. Returns omega.
inline double rayleigh_lamb_a0_omega(const double lambda, const double mu, const double rho, const double h, const double k)
{
  const double cl2 = (lambda + 2 * mu) / rho, ct2 = mu / rho, d = 0.5 * h;
  auto F = [&](const double w) {
    const double pb = std::sqrt(k * k - w * w / cl2), qb = std::sqrt(k * k - w * w / ct2);
    return std::pow(k * k + qb * qb, 2) * std::tanh(pb * d) - 4 * k * k * pb * qb * std::tanh(qb * d);
  };
  // omega = 0 is a trivial root; start the scan just above it.
  return first_root(F, 1e-4 * std::sqrt(ct2) * k, std::sqrt(ct2) * k * (1 - 1e-12));
}
} // namespace usm::test

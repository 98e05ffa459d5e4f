// Polynomials on the unit interval (fem/planar): the roots that cut the contact integrals.
#include "polynomials.h"

#include <cmath>
#include <limits>

namespace usm::fem::planar
{
namespace
{
constexpr double eps = std::numeric_limits<double>::epsilon();

/// The root of p in [lo, hi], where p is monotone and changes sign (f_lo = p(lo)): Newton's method
/// kept inside the shrinking bracket (bisection when it leaves it), iterated to round-off.
double bracketed_root(const std::vector<double> &p, double lo, double hi, double f_lo)
{
  double t = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it)
  {
    const double f = poly(p, t);
    if (f == 0)
      return t;
    if ((f < 0) == (f_lo < 0))
      lo = t, f_lo = f;
    else
      hi = t;
    const double df = dpoly(p, t);
    double       tn = df != 0 ? t - f / df : 0.5 * (lo + hi);
    if (!(tn > lo && tn < hi))
      tn = 0.5 * (lo + hi);
    if (std::abs(tn - t) <= 2 * eps * std::abs(t) || hi - lo <= 2 * eps * std::abs(hi))
      return tn;
    t = tn;
  }
  return t;
}

/// Appends p's roots in the open interval (a, b) to r, sorted, a multiple root once: the roots of
/// p' split (a, b) into pieces where p is monotone, so each holds at most one simple root, found
/// where p changes sign; a critical point where p vanishes to round-off is a multiple root.
void roots_between(const std::vector<double> &c, const double a, const double b, std::vector<Root> &r)
{
  std::size_t n = c.size();
  while (n > 0 && c[n - 1] == 0)
    --n;
  if (n <= 1) // a constant: no isolated roots
    return;
  const std::vector<double> p(c.begin(), c.begin() + n);
  double size = 0;
  for (double x : p)
    size += std::abs(x);
  // a bound on the round-off of Horner's scheme for |t| <= 1: about 2 (n - 1) eps sum |c_m|
  const double zero = 4.0 * n * eps * size;
  std::vector<Root> critical;
  if (n > 2)
  {
    std::vector<double> dp(n - 1);
    for (std::size_t m = 1; m < n; ++m)
      dp[m - 1] = m * p[m];
    roots_between(dp, a, b, critical);
  }
  std::vector<double> pts = {a};
  for (const Root &x : critical)
    pts.push_back(x.t);
  pts.push_back(b);
  std::vector<double> f(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    f[i] = poly(p, pts[i]);
  auto vanishes = [&](std::size_t i) { return std::abs(f[i]) <= zero; };
  for (std::size_t i = 0; i + 1 < pts.size(); ++i)
  {
    if (i > 0 && vanishes(i))
      r.push_back({pts[i], true});
    if (!vanishes(i) && !vanishes(i + 1) && (f[i] < 0) != (f[i + 1] < 0))
      r.push_back({bracketed_root(p, pts[i], pts[i + 1], f[i]), false});
  }
}
} // namespace

std::vector<Root> classified_roots_in_unit_interval(const std::vector<double> &c)
{
  std::vector<Root> all, r;
  roots_between(c, 0.0, 1.0, all);
  for (const Root &x : all)
    if (x.t > 1e-13 && x.t < 1 - 1e-13)
      r.push_back(x);
  return r;
}

std::vector<double> roots_in_unit_interval(const std::vector<double> &c)
{
  std::vector<double> r;
  for (const Root &x : classified_roots_in_unit_interval(c))
    r.push_back(x.t);
  return r;
}

std::vector<double> simple_roots_in_unit_interval(const std::vector<double> &c)
{
  std::vector<double> r;
  for (const Root &x : classified_roots_in_unit_interval(c))
    if (!x.multiple)
      r.push_back(x.t);
  return r;
}
} // namespace usm::fem::planar

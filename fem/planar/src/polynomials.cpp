// Polynomials on the unit interval (fem/planar): the roots that cut the contact integrals.
#include "polynomials.h"

#include <algorithm>
#include <cmath>

namespace usm::fem::planar
{
std::vector<double> roots_in_unit_interval(const std::vector<double> &c)
{
  auto eval = [&](double t) { return poly(c, t); };
  double scale = 0;
  for (double x : c)
    scale = std::max(scale, std::abs(x));
  std::vector<double> r;
  if (scale == 0)
    return r;
  constexpr int n = 64;
  double        t0 = 0, f0 = eval(0);
  for (int i = 1; i <= n; ++i)
  {
    const double t1 = double(i) / n, f1 = eval(t1);
    if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0))
    {
      double a = t0, b = t1, fa = f0;
      for (int it = 0; it < 100 && b - a > 1e-15; ++it)
      {
        const double m = 0.5 * (a + b), fm = eval(m);
        if ((fm < 0) == (fa < 0))
          a = m, fa = fm;
        else
          b = m;
      }
      const double root = 0.5 * (a + b);
      if (root > 1e-13 && root < 1 - 1e-13)
        r.push_back(root);
    }
    else if (f1 == 0 && i < n)
      r.push_back(t1);
    t0 = t1, f0 = f1;
  }
  return r;
}
} // namespace usm::fem::planar

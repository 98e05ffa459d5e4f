// Bracketed root finding (see roots.hpp).
#include <usm/roots.hpp>

#include <boost/math/tools/toms748_solve.hpp>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace usm
{
double bracketed_root(const std::function<double(double)> &f, double a, double fa, double b, double fb, const double tolerance,
                      const int max_evaluations)
{
  if (fa == 0)
    return a;
  if (fb == 0)
    return b;
  if (!(std::signbit(fa) != std::signbit(fb)))
    throw std::runtime_error(fmt::format("bracketed_root: f({:.6g}) = {:.4g} and f({:.6g}) = {:.4g} do not bracket a root", a, fa, b, fb));
  if (a > b)
    std::swap(a, b), std::swap(fa, fb);
  boost::uintmax_t evaluations = max_evaluations;
  const auto       r           = boost::math::tools::toms748_solve(
    f, a, b, fa, fb, [tolerance](double x, double y) { return std::abs(x - y) < tolerance; }, evaluations);
  if (std::abs(r.second - r.first) >= tolerance && evaluations >= boost::uintmax_t(max_evaluations))
    throw std::runtime_error(fmt::format("bracketed_root: bracket [{:.9g}, {:.9g}] still wider than {:.3g} after {} evaluations",
                                         r.first, r.second, tolerance, max_evaluations));
  return 0.5 * (r.first + r.second);
}
} // namespace usm

// Internal (fem/planar): polynomials in monomial coefficients (c[m] t^m) on a cell's reference
// coordinate t in [0, 1]: values, derivatives and the real roots that cut the contact integrals.
#pragma once

#include <cstddef>
#include <vector>

namespace usm::fem::planar
{
inline double poly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 0;)
    v = v * t + c[m];
  return v;
}
inline double dpoly(const std::vector<double> &c, double t)
{
  double v = 0;
  for (std::size_t m = c.size(); m-- > 1;)
    v = v * t + m * c[m];
  return v;
}

/// A real root of a polynomial; multiple: a critical point where the value vanishes to round-off
/// (a touch, or a crossing with zero slope), else a simple root where the sign changes.
struct Root
{
  double t;
  bool   multiple;
};

/// The real roots of a polynomial (monomial coefficients, any degree) in the open unit interval,
/// sorted; a multiple root once. Roots within 1e-13 of 0 or 1 are left out (the callers cut at
/// 0 and 1 anyway). Exact in the bracketing: the roots of the derivative split [0, 1] into
/// monotone pieces, each holding at most one simple root (found by safeguarded Newton); a
/// critical point where the value vanishes to round-off is a multiple root.
std::vector<Root> classified_roots_in_unit_interval(const std::vector<double> &c);

/// All the roots' positions (integration cuts).
std::vector<double> roots_in_unit_interval(const std::vector<double> &c);

/// The simple roots only: where c changes sign with a nonzero slope (a contact zone's ends, whose
/// motion with the unknowns enters the Jacobian as dt/dU = -(dc/dU) / c').
std::vector<double> simple_roots_in_unit_interval(const std::vector<double> &c);
} // namespace usm::fem::planar

// Tests of the trace-polynomial roots (fem/planar/src/polynomials.h) that cut the contact
// integrals: a plain case, a double root and a pair of roots closer than any fixed sampling (the
// former sign scan on 64 sub-intervals missed the last two).
#include "polynomials.h"

#include <boost/test/unit_test.hpp>

#include <vector>

namespace
{
using usm::fem::planar::roots_in_unit_interval;
using usm::fem::planar::simple_roots_in_unit_interval;

/// Monomial coefficients of prod (t - r_i), scaled by s.
std::vector<double> from_roots(const std::vector<double> &roots, double s = 1.0)
{
  std::vector<double> c = {s};
  for (double r : roots)
  {
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t m = 0; m < c.size(); ++m)
      next[m + 1] += c[m], next[m] -= r * c[m];
    c = next;
  }
  return c;
}

void check_roots(const std::vector<double> &c, const std::vector<double> &expected, double tol)
{
  const auto r = roots_in_unit_interval(c);
  BOOST_REQUIRE_EQUAL(r.size(), expected.size());
  for (std::size_t i = 0; i < r.size(); ++i)
    BOOST_CHECK_SMALL(r[i] - expected[i], tol);
}
} // namespace

BOOST_AUTO_TEST_CASE(polynomial_roots_plain)
{
  check_roots({0.3, -1.0}, {0.3}, 1e-15);                           // linear
  check_roots(from_roots({0.25, 0.75}), {0.25, 0.75}, 1e-14);       // quadratic
  check_roots(from_roots({0.75, 0.1, 0.5}, -3e5), {0.1, 0.5, 0.75}, 1e-13); // cubic, sorted, any scale
  check_roots(from_roots({-1.0, 2.0}), {}, 0);                      // roots outside [0, 1]
  check_roots(from_roots({0.0, 0.5}), {0.5}, 1e-15);                // a root at the end is left out
  check_roots({1.0, 0.0, 1.0}, {}, 0);                              // no real roots
  check_roots({0.0, 0.0, 0.0}, {}, 0);                              // zero polynomial
  check_roots({2.0, -4.0, 0.0, 0.0}, {0.5}, 1e-15);                 // zero leading coefficients
}

BOOST_AUTO_TEST_CASE(polynomial_roots_double)
{
  // a touching contact: c = (t - 0.3)^2 (s), once; and a double root beside a simple one
  check_roots(from_roots({0.3, 0.3}, 2e-7), {0.3}, 1e-12);
  check_roots(from_roots({0.6, 0.6, 0.2}), {0.2, 0.6}, 1e-12);
  check_roots(from_roots({0.4, 0.4, 0.4}), {0.4}, 1e-5); // triple root (a crossing), once
  // a touch is no zone end: the simple roots alone
  const auto s = simple_roots_in_unit_interval(from_roots({0.3, 0.3, 0.7}));
  BOOST_REQUIRE_EQUAL(s.size(), 1u);
  BOOST_CHECK_SMALL(s[0] - 0.7, 1e-12);
}

BOOST_AUTO_TEST_CASE(polynomial_roots_close_pair)
{
  // closer than 1/64: a sign scan on 64 sub-intervals sees neither root
  check_roots(from_roots({0.5, 0.5001}), {0.5, 0.5001}, 1e-12);
  check_roots(from_roots({0.2, 0.2005, 0.9}, 5.0), {0.2, 0.2005, 0.9}, 1e-12);
  check_roots(from_roots({0.7, 0.7 + 1e-6}), {0.7, 0.7 + 1e-6}, 1e-10);
}

// Resonance curve by pseudo-arclength continuation (Fig. 5): every point solves the equations,
// and the turning point of the sweep up agrees with an independent construction from the
// amplitude-controlled problem.
#define BOOST_TEST_MODULE resonance
#include <boost/test/unit_test.hpp>

#include "fixtures.hpp"

#include <usm/reduced/studies.hpp>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

using namespace usm::reduced;
namespace tt = boost::test_tools;

BOOST_AUTO_TEST_CASE(turning_point_against_level_set_of_the_amplitude_problem)
{
  const usm::Scene scene = fixtures::reference();
  const int        n     = 8;
  const ResonanceCurve c = resonance_curve(scene, n, 38000, 52000, 400, 0.02, false);
  BOOST_REQUIRE(c.sweep_up_jump_hz.has_value());
  BOOST_TEST(c.sweep_up_end == "turning point");

  // On the in-phase branch M_hat(f, w) (amplitude-controlled solve) is monotone in f; the fixed-M
  // curve is the level set M_hat(f, w) = M*, and its turning point is the largest f(w).
  NormalContactModel m(scene, n);
  const double M = c.moment_amplitude;
  auto f_of_w = [&](const double w) {
    auto g = [&](const double f) {
      m.set_operating_point(f, 0.0);
      return m.solve_for_amplitude(w).moment_amplitude - M;
    };
    boost::uintmax_t it = 100;
    const auto r = boost::math::tools::toms748_solve(g, 41000.0, 44000.0, [](double a, double b) { return std::abs(a - b) < 1e-7; }, it);
    return 0.5 * (r.first + r.second);
  };
  const auto best = boost::math::tools::brent_find_minima([&](double w) { return -f_of_w(w); }, 0.2e-6, 1.0e-6, 40);
  BOOST_TEST_MESSAGE("turning point: continuation " << *c.sweep_up_jump_hz << " Hz, level set " << -best.second << " Hz");
  BOOST_TEST(*c.sweep_up_jump_hz == -best.second, tt::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(every_point_of_the_curve_solves_the_equations)
{
  const usm::Scene scene = fixtures::reference({"motor.stator.loss_factor=0.002"});
  const int        n     = 8;
  const ResonanceCurve c = resonance_curve(scene, n, 38000, 52000, 400, 0.02, false);
  NormalContactModel m(scene, n);
  BOOST_TEST(c.partial.rows.size() > 50u);
  for (const auto &row : c.partial.rows)
  {
    // rebuild y from the stored state by re-solving at the stored amplitude and frequency; the
    // moment must come out as the curve's fixed M_hat
    m.set_operating_point(row[1], 0.0);
    const NormalSolution s = m.solve_for_amplitude(row[2]);
    // (an antiphase state comes back half a wavelength away, with -M_hat)
    BOOST_TEST(std::abs(s.moment_amplitude) == std::abs(c.moment_amplitude), tt::tolerance(1e-6));
    BOOST_TEST(s.alpha(scene.motor.wavelength_m) == row[3], tt::tolerance(1e-6));
  }
  // with stator damping the sweep down ends at a turning point too (no divergence at f_free)
  BOOST_REQUIRE(c.sweep_down_jump_hz.has_value());
  BOOST_TEST(c.sweep_down_end == "turning point");
  BOOST_TEST(*c.sweep_down_jump_hz < *c.sweep_up_jump_hz);
}

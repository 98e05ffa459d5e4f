// Richardson extrapolation / grid convergence index on sequences whose limit is known.
#define BOOST_TEST_MODULE convergence
#include <usm/convergence.hpp>

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

using usm::estimate_discretisation_error;

namespace
{
std::vector<double> sequence(double limit, double c, double p, int levels, double higher = 0.0)
{
  std::vector<double> v;
  for (int i = 0; i < levels; ++i)
  {
    const double h = std::pow(0.5, i);
    v.push_back(limit + c * std::pow(h, p) + higher * std::pow(h, p + 1));
  }
  return v;
}
} // namespace

BOOST_AUTO_TEST_CASE(pure_power_law_is_extrapolated_exactly)
{
  const auto e = estimate_discretisation_error(sequence(3.0, 0.4, 2.0, 4), 2.0);
  BOOST_TEST(e.behaviour == "monotone");
  BOOST_TEST(e.reliable());
  BOOST_TEST(e.observed_order == 2.0, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(e.extrapolated == 3.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e.safety_factor == 1.25);
  // finest: 1.25 times its true error
  BOOST_TEST(e.error.back() == 1.25 * 0.4 / 64.0, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(error_bars_bracket_the_true_error_of_perturbed_power_laws)
{
  std::mt19937                           gen(7);
  std::uniform_real_distribution<double> order(1.0, 3.0), coeff(-1.0, 1.0), higher(-0.3, 0.3);
  for (int trial = 0; trial < 200; ++trial)
  {
    const double p = order(gen), c = coeff(gen);
    const auto   v = sequence(1.0, c, p, 3 + trial % 3, higher(gen) * c);
    usm::ConvergenceEstimateSettings s;
    s.formal_order = p;
    const auto e   = estimate_discretisation_error(v, 2.0, s);
    for (std::size_t i = 0; i < v.size(); ++i)
      BOOST_TEST(std::abs(v[i] - 1.0) <= e.error[i] * (1 + 1e-12), "trial " << trial << " level " << i);
    // and not absurdly wide for the finest value
    BOOST_TEST(e.error.back() <= 10.0 * std::abs(v.back() - 1.0) + 1e-14, "trial " << trial);
  }
}

BOOST_AUTO_TEST_CASE(slow_order_is_not_trusted_and_gets_the_large_safety_factor)
{
  // order 0.45, formal 2: monotone, but the order is far from formal -> F_s = 3, p clamped to 0.5
  const auto e = estimate_discretisation_error(sequence(2.0, 0.01, 0.45, 3), 2.0);
  BOOST_TEST(e.behaviour == "monotone");
  BOOST_TEST(!e.reliable());
  BOOST_TEST(e.observed_order == 0.45, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(e.order_used == 0.5);
  BOOST_TEST(e.safety_factor == 3.0);
  BOOST_TEST(std::abs(e.extrapolated - 2.0) > 0); // not the true limit, but:
  for (std::size_t i = 0; i < 3; ++i)
    BOOST_TEST(std::abs(sequence(2.0, 0.01, 0.45, 3)[i] - 2.0) <= e.error[i]);
}

BOOST_AUTO_TEST_CASE(oscillating_sequence_has_no_order_and_a_wide_band)
{
  const std::vector<double> v{1.0 + 4e-3, 1.0 - 1e-3, 1.0 + 3e-4};
  const auto                e = estimate_discretisation_error(v, 2.0);
  BOOST_TEST(e.behaviour == "oscillatory");
  BOOST_TEST(std::isnan(e.observed_order));
  BOOST_TEST(e.extrapolated == v.back());
  BOOST_TEST(e.error.back() == 3.0 * 5e-3, boost::test_tools::tolerance(1e-9)); // the larger of the last two changes
  BOOST_TEST(e.error.front() == 3.7e-3 + 3.0 * 5e-3, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(two_levels_use_the_formal_order_with_the_large_factor)
{
  const auto e = estimate_discretisation_error({1.1, 1.025}, 2.0);
  BOOST_TEST(e.behaviour == "two_levels");
  BOOST_TEST(e.extrapolated == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(e.error.back() == 3.0 * 0.025, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(round_off_and_bad_input)
{
  const auto r = estimate_discretisation_error({5.0, 5.0, 5.0}, 2.0);
  BOOST_TEST(r.behaviour == "round_off");
  BOOST_TEST(r.error.back() <= 1e-10);
  const auto n = estimate_discretisation_error({1.0, NAN, 1.0}, 2.0);
  BOOST_TEST(n.behaviour == "not_finite");
  BOOST_TEST(std::isnan(n.error.back()));
  const auto one = estimate_discretisation_error({1.0}, 2.0);
  BOOST_TEST(one.behaviour == "one_level");
  BOOST_TEST(std::isnan(one.error.front()));
}

BOOST_AUTO_TEST_CASE(order_far_above_formal_is_a_sign_change_and_the_data_range_bounds_the_error)
{
  // f(h) = 1 + a h^2 + b h^3 with b close to -12 a / 7: the change from h = 1/2 to 1/4 nearly
  // vanishes (observed order ~ 6 against a formal 2) although f(1/4) is still a/28 off the limit.
  // The GCI with p = 2 from that tiny change would claim ~1e-4 of it; the range of the data holds.
  const double a = 1e-2, b = -12.0 * a / 7.0 * 1.01;
  std::vector<double> v;
  for (double h : {1.0, 0.5, 0.25})
    v.push_back(1.0 + a * h * h + b * h * h * h);
  const auto e = estimate_discretisation_error(v, 2.0);
  BOOST_TEST(e.behaviour == "monotone_above_formal");
  BOOST_TEST(e.observed_order > 4.0);
  BOOST_TEST(!e.reliable());
  for (std::size_t i = 0; i < v.size(); ++i)
    BOOST_TEST(std::abs(v[i] - 1.0) <= e.error[i], "level " << i);
  BOOST_TEST(e.error.back() == 1.25 * std::abs(v[2] - v[0]), boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(annular_stall_torque_family_brackets_its_refinement)
{
  // measured (reference scene, annular study, M = 8): the stall torque on the (r, z) meshes
  // (10 + 4) x 4, (20 + 8) x 8, (40 + 16) x 16 and one global refinement of the last. The first three
  // look converged at order 5.5 (changes 3.2e-4, 6.9e-6 N m); the refinement moved the last by
  // 1.3e-4 N m, 8 times the bar the formal-order rule gave (1.6e-5 with the harmonics' part).
  const std::vector<double> family{-2.279119618999515, -2.2794386341417803, -2.279445569306511};
  const double              refined = -2.2793154956076953;
  const auto                e       = estimate_discretisation_error(family, 2.0);
  BOOST_TEST(e.behaviour == "monotone_above_formal");
  BOOST_TEST(std::abs(family.back() - refined) <= e.error.back());
}

BOOST_AUTO_TEST_CASE(fe_frequencies_have_formal_order_2p_and_contact_values_2)
{
  using usm::FeQuantity;
  BOOST_TEST(usm::fe_estimate_settings(FeQuantity::contact, 3).formal_order == 2.0);
  BOOST_TEST(usm::fe_estimate_settings(FeQuantity::eigenvalue, 1).formal_order == 2.0);
  BOOST_TEST(usm::fe_estimate_settings(FeQuantity::eigenvalue, 3).formal_order == 6.0);
  // a Q2 eigenvalue's h^4 family: the formal order as a frequency, far above it as a contact value
  const auto f = sequence(30137.0, 50.0, 4.0, 3);
  const auto as_frequency = estimate_discretisation_error(f, 2.0, usm::fe_estimate_settings(FeQuantity::eigenvalue, 2));
  const auto as_contact   = estimate_discretisation_error(f, 2.0, usm::fe_estimate_settings(FeQuantity::contact, 2));
  BOOST_TEST(as_frequency.behaviour == "monotone");
  BOOST_TEST(as_frequency.extrapolated == 30137.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(as_contact.behaviour == "monotone_above_formal");
  BOOST_TEST(as_contact.error.back() > as_frequency.error.back());
}

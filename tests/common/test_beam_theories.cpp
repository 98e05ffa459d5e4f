// The flexural branches of usm::flexural_branch_omega2 (common/derived.hpp): the four beam theories
// against their closed-form limits (the thin beam's first-order corrections, the short-wave phase
// speeds) and against the Rayleigh-Lamb A0 root of the free plate (tests/support), which the code
// does not use.
#define BOOST_TEST_MODULE beam_theories
#include <usm/derived.hpp>
#include <usm/scene.hpp>

#include "../support/rayleigh_lamb.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

using usm::BeamSection;
using usm::BeamTheory;
using usm::flexural_branch_omega2;

namespace
{
/// The reference scene's stator section (modulus factor applied, plane stress): k h_s = 1.76.
BeamSection reference_section(const double foundation = -1)
{
  const usm::Scene scene = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
  const auto      &s     = scene.motor.stator;
  const double     E     = s.effective_modulus_pa();
  return BeamSection{E, E / (2 * (1 + s.poisson_ratio)), usm::cowper_shear_coefficient(s.poisson_ratio), s.density_kg_m3,
                     s.width_m, s.height_m, foundation < 0 ? s.foundation_n_m2 : foundation};
}
} // namespace

BOOST_AUTO_TEST_CASE(bernoulli_euler_is_the_reduced_models_beam)
{
  // eq. (24) with the reduced model's own section properties (derive): the free frequency 41.97 kHz
  const usm::Scene   scene = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
  const usm::Derived d     = usm::derive(scene);
  const double       beam  = (d.EI_s * std::pow(d.k, 4) + scene.motor.stator.foundation_n_m2) / d.rhoA_s;
  BOOST_TEST(flexural_branch_omega2(reference_section(), d.k, BeamTheory::bernoulli_euler) == beam,
             boost::test_tools::tolerance(1e-13));
  BOOST_TEST(usm::cowper_shear_coefficient(0.3) == 13.0 / 15.3, boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(thin_beams_have_the_classical_first_order_corrections)
{
  // omega^2 / omega_BE^2 = 1 - (q r)^2 (rotary inertia), 1 - (q r)^2 E / (kappa G) (shear), and
  // 1 - (q r)^2 (1 + E / (kappa G)) (both) to first order in (q r)^2, r^2 = h^2 / 12 (no foundation)
  const BeamSection s = reference_section(0);
  const double      r2 = s.height_m * s.height_m / 12, ratio = s.youngs_modulus_pa / (s.shear_coefficient * s.shear_modulus_pa);
  for (const double qh : {1e-2, 2e-2})
  {
    const double q = qh / s.height_m, e = q * q * r2, be = flexural_branch_omega2(s, q, BeamTheory::bernoulli_euler);
    const double ri = flexural_branch_omega2(s, q, BeamTheory::rotary_inertia) / be;
    const double sh = flexural_branch_omega2(s, q, BeamTheory::shear) / be;
    const double ti = flexural_branch_omega2(s, q, BeamTheory::timoshenko) / be;
    BOOST_TEST(std::abs(ri - (1 - e)) < 2 * e * e);
    BOOST_TEST(std::abs(sh - (1 - e * ratio)) < 2 * e * e * ratio * ratio);
    BOOST_TEST(std::abs(ti - (1 - e * (1 + ratio))) < 2 * e * e * (1 + ratio) * (1 + ratio));
    BOOST_TEST(ti < std::min(ri, sh)); // each effect softens the branch; together more
  }
}

BOOST_AUTO_TEST_CASE(short_waves_travel_at_their_closed_form_speeds)
{
  // q h >> 1: rotary inertia alone tends to the bar speed sqrt(E / rho), shear alone and Timoshenko
  // to sqrt(kappa G / rho); Bernoulli-Euler's phase speed grows without bound
  const BeamSection s = reference_section(0);
  const double      q = 400 / s.height_m;
  auto speed = [&](const BeamTheory t) { return std::sqrt(flexural_branch_omega2(s, q, t)) / q; };
  BOOST_TEST(speed(BeamTheory::rotary_inertia) / std::sqrt(s.youngs_modulus_pa / s.density_kg_m3) == 1.0,
             boost::test_tools::tolerance(1e-4));
  const double shear_speed = std::sqrt(s.shear_coefficient * s.shear_modulus_pa / s.density_kg_m3);
  BOOST_TEST(speed(BeamTheory::shear) / shear_speed == 1.0, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(speed(BeamTheory::timoshenko) / shear_speed == 1.0, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(speed(BeamTheory::bernoulli_euler) > 50 * shear_speed);
}

BOOST_AUTO_TEST_CASE(timoshenko_follows_the_rayleigh_lamb_a0_root_of_the_thick_stator)
{
  // The reference stator (plane stress, modulus factor 0.3) at k, 3k, 8k: the free plate's A0 root
  // (independent, tests/support) against the four beams. At k h = 1.76 the Bernoulli-Euler beam is
  // 39 % above it; the Timoshenko beam within 1.5 % at every q (1.3 % at 3k; Cowper's kappa: its short-wave speed
  // sqrt(kappa G / rho) is within 0.3 % of the Rayleigh speed for nu = 0.34).
  const BeamSection s  = reference_section(0);
  const usm::Scene  sc = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
  const double      nu = sc.motor.stator.poisson_ratio, E = s.youngs_modulus_pa, mu = s.shear_modulus_pa;
  const double      lambda_star = E * nu / (1 - nu * nu); // plane stress
  const double      k           = 2 * M_PI / sc.motor.wavelength_m;
  for (const int n : {1, 3, 8})
  {
    const double a0 = usm::test::rayleigh_lamb_a0_omega(lambda_star, mu, s.density_kg_m3, s.height_m, n * k);
    auto rel = [&](const BeamTheory t) { return std::sqrt(flexural_branch_omega2(s, n * k, t)) / a0 - 1; };
    BOOST_TEST_MESSAGE("n = " << n << ": BE " << rel(BeamTheory::bernoulli_euler) << ", rotary " << rel(BeamTheory::rotary_inertia)
                              << ", shear " << rel(BeamTheory::shear) << ", Timoshenko " << rel(BeamTheory::timoshenko));
    BOOST_TEST(std::abs(rel(BeamTheory::timoshenko)) < 0.015);
    BOOST_TEST(std::abs(rel(BeamTheory::shear)) < std::abs(rel(BeamTheory::rotary_inertia)));
    if (n == 1)
      BOOST_TEST(rel(BeamTheory::bernoulli_euler) > 0.35);
  }
}

BOOST_AUTO_TEST_CASE(a_section_without_stiffness_or_mass_is_refused)
{
  BeamSection s = reference_section();
  s.shear_modulus_pa = 0;
  BOOST_CHECK_THROW(flexural_branch_omega2(s, 1.0, BeamTheory::timoshenko), std::invalid_argument);
  s                 = reference_section();
  s.foundation_n_m2 = -1;
  BOOST_CHECK_THROW(flexural_branch_omega2(s, 1.0, BeamTheory::bernoulli_euler), std::invalid_argument);
}

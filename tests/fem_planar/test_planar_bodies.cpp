// Tests of the planar FE model (fem/planar), the bodies (stage 1): the stator operator on a manufactured solution, the moment excitation against the
// Bernoulli-Euler beam, the target amplitude, the Kelvin-Voigt continuum layer's dissipation; with
// test_polynomials.cpp, the trace-polynomial roots.
#define BOOST_TEST_MODULE fem_planar_bodies
#include "planar_fixtures.hpp"

using namespace planar_test;

// Stage 1: the stator operator (elasticity, convected inertia, foundation, periodicity, mean-u_x
// multiplier) on a manufactured solution; optimal rates for degrees 1-3.
BOOST_AUTO_TEST_CASE(manufactured_solution_rates)
{
  for (int p = 1; p <= 3; ++p)
    for (bool plane_stress : {false, true})
    {
      std::vector<usm::fem::ManufacturedErrors> e;
      for (int r : {1, 2, 4})
        e.push_back(usm::fem::run_manufactured(p, 8 * r, 2 * r, plane_stress));
      for (std::size_t i = 1; i < e.size(); ++i)
      {
        const double rl2 = std::log2(e[i - 1].l2_error / e[i].l2_error);
        const double rh1 = std::log2(e[i - 1].h1_error / e[i].h1_error);
        BOOST_TEST_MESSAGE("degree " << p << (plane_stress ? " stress" : " strain") << " level " << i
                                     << ": L2 rate " << rl2 << ", H1 rate " << rh1 << ", L2 error "
                                     << e[i].l2_error);
        BOOST_TEST(rl2 > p + 1 - 0.25);
        BOOST_TEST(rh1 > p - 0.25);
      }
    }
}

// Stage 1: a slender strip under the moment eigenstress against Bernoulli-Euler, eq. (36) without
// contact: A_1 = <M'', cos kx> / (EI k^4 + k_s - rho A v_w^2 k^2) / (lambda/2); for M = M^ cos kx
// the projection gives -k^2 M^, for the square wave of eq. (22) -k^2 (4/pi) M^.
BOOST_AUTO_TEST_CASE(slender_strip_vs_beam)
{
  const double M_hat = 0.5;
  for (const std::string excitation : {"first_harmonic", "square_wave"})
  {
    std::vector<double> err;
    for (int div : {10, 20, 40})
    {
      json j = reference_json();
      const double h = 0.0234 / div, h0 = 0.00654;
      j["motor"]["stator"]["height_m"]          = h;
      j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * std::pow(h0 / h, 3); // EI fixed
      j["motor"]["stator"]["density_kg_m3"]     = 8800 * h0 / h;                 // rho A fixed
      j["operating_point"]["frequency_hz"]      = 20000.0;
      j["operating_point"].erase("stator_amplitude_m");
      j["operating_point"]["moment_amplitude_n"] = M_hat;
      j["operating_point"]["excitation"]         = excitation;
      j["models"]["fem"]["cells_per_wavelength"] = 64;
      const usm::Scene s = scene_from(j);
      auto             o = quiet();
      o.contact          = false;
      const auto r       = usm::fem::solve_normal_contact(s, o);
      BOOST_REQUIRE(r.converged);
      const usm::Derived d = usm::derive(s);
      const double den = d.EI_s * std::pow(d.k, 4) + s.motor.stator.foundation_n_m2 - d.rhoA_s * d.v_w * d.v_w * d.k * d.k;
      const double proj = excitation == "square_wave" ? 4 / M_PI : 1.0;
      const double A1   = -d.k * d.k * proj * M_hat / den;
      err.push_back(std::abs(r.stator_A1_m - A1) / std::abs(A1));
      BOOST_TEST_MESSAGE(excitation << " h = lambda/" << div << ": A1 FE " << r.stator_A1_m << ", beam " << A1
                                    << ", rel. difference " << err.back());
      BOOST_TEST(std::abs(r.stator_B1_m) < 1e-8 * std::abs(A1)); // undamped: in phase
      BOOST_TEST(std::abs(r.moment_amplitude_n - M_hat) < 1e-12);
    }
    // shear and rotary inertia vanish as (kh)^2: the difference falls by ~4 per halving of h
    for (std::size_t i = 1; i < err.size(); ++i)
      BOOST_TEST(err[i - 1] / err[i] > 3.0);
    BOOST_TEST(err.back() < 5e-3);
  }
}

// Target amplitude mode: M^ is solved for so that |A_1, B_1| equals the scene's value.
BOOST_AUTO_TEST_CASE(target_amplitude_inverts_moment)
{
  json j = reference_json();
  j["operating_point"]["frequency_hz"] = 30000.0;
  const usm::Scene s = scene_from(j);
  auto o = quiet();
  o.contact = false;
  const auto r = usm::fem::solve_normal_contact(s, o);
  BOOST_REQUIRE(r.converged);
  BOOST_TEST(std::abs(r.stator_amplitude_m - 2e-6) < 1e-12 * 2e-6 + 1e-18);
  // linearity: the prescribed-moment run with the solved M^ reproduces the amplitude
  j["operating_point"].erase("stator_amplitude_m");
  j["operating_point"]["moment_amplitude_n"] = r.moment_amplitude_n;
  const auto r2 = usm::fem::solve_normal_contact(scene_from(j), o);
  BOOST_TEST(std::abs(r2.stator_amplitude_m - 2e-6) / 2e-6 < 1e-9);
}

// Stage 1: the Kelvin-Voigt continuum layer's discrete strain rate (u_dot = v_d M_L^-1 C_x u) on a
// traveling field in the bonded layer dissipates per material cycle what tan(delta) says,
// D_cycle / (4 pi <U>) = theta omega, converging with the mesh.
BOOST_AUTO_TEST_CASE(kelvin_voigt_layer_dissipation_per_cycle)
{
  std::vector<double> err;
  for (int cells : {16, 32, 64, 128})
  {
    json j = reference_json();
    j["models"]["fem"]["layer_model"]          = "continuum";
    j["models"]["fem"]["cells_per_wavelength"] = cells;
    j["operating_point"]["frequency_hz"]       = 30000.0; // away from the reference frequency of tan(delta)
    j["operating_point"]["rotor_speed_m_s"]    = -0.4;
    const usm::Scene s = scene_from(j);
    const auto r = usm::fem::layer_dissipation_per_cycle(s);
    // omega = k |v_d| of the layer material, theta = tan(delta) / omega_ref (eq. 28)
    const double k = 2 * M_PI / s.motor.wavelength_m, v_d = -0.4 - 2 * M_PI * 30000.0 / k;
    const double expected = s.motor.layer.loss_tangent * k * std::abs(v_d) / (2 * M_PI * s.motor.reference_frequency_hz);
    BOOST_TEST(std::abs(r.expected / expected - 1) < 1e-12);
    err.push_back(std::abs(r.loss_factor / expected - 1));
    BOOST_TEST_MESSAGE(cells << " cells/lambda: loss factor " << r.loss_factor << ", theta omega " << r.expected
                             << ", rel. error " << err.back());
    BOOST_TEST(r.power_w > 0);
  }
  for (std::size_t i = 1; i < err.size(); ++i)
    BOOST_TEST(err[i - 1] / err[i] > 3.0); // order >= 2 in h
  BOOST_TEST(err.back() < 1e-4);
}

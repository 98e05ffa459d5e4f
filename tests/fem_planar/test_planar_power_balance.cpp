// Tests of the planar FE model (fem/planar), the power balance (lab frame, one wavelength) of operating points, point and continuum layer,
// rigid and flexible rotor.
#define BOOST_TEST_MODULE fem_planar_power_balance
#include "planar_fixtures.hpp"

using namespace planar_test;

// Power balance (lab frame, one wavelength) of an operating point with stick/slip and F_T fed
// back: the excitation's power leaves the (lossless) stator through the contact, and the point
// layer turns what it receives into dashpot and friction losses, the elastic energy it carries out
// of the zone, and the power delivered to the rotor. The discrete model is not exactly
// translation invariant, so the balances close as the mesh is refined.
BOOST_AUTO_TEST_CASE(power_balance_of_an_operating_point)
{
  for (const std::string excitation : {"square_wave", "first_harmonic"})
  {
    std::vector<double> stator_err, layer_err;
    for (int cells : {64, 128, 256})
    {
      json j = reference_json();
      j["operating_point"]["rotor_speed_m_s"]    = -0.3;
      j["operating_point"]["excitation"]         = excitation;
      j["models"]["fem"]["cells_per_wavelength"] = cells;
      const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
      BOOST_REQUIRE(r.converged);
      const auto &p = r.power;
      stator_err.push_back(stator_imbalance(p));
      const double losses = p.friction + p.tangential_damping + p.tangential_relaxation;
      layer_err.push_back(std::abs(p.stator_to_layer_tangential - p.output - losses) / p.excitation);
      BOOST_TEST_MESSAGE(excitation << ", " << cells << " cells: excitation " << p.excitation << " W, to the layer "
                                    << p.stator_to_layer_normal << " + " << p.stator_to_layer_tangential << " W; normal damping "
                                    << p.normal_damping << ", relaxation " << p.normal_relaxation << "; output " << p.output
                                    << ", friction " << p.friction << ", dashpot " << p.tangential_damping
                                    << ", relaxation " << p.tangential_relaxation << "; rel. imbalances " << stator_err.back()
                                    << ", " << layer_err.back());
      BOOST_TEST(p.excitation > 0);
      if (excitation == "square_wave")
        BOOST_TEST(p.output > 0); // motor regime: F_motor > 0 at v_r < 0 (the first harmonic brakes here)
      BOOST_TEST(p.friction > 0);
      // the normal part closes exactly (polynomials integrated exactly on the sub-segments)
      BOOST_TEST(std::abs(p.stator_to_layer_normal - p.normal_damping - p.normal_relaxation) <
                 1e-9 * std::abs(p.stator_to_layer_normal));
    }
    for (std::size_t i = 1; i < stator_err.size(); ++i)
      BOOST_TEST(stator_err[i] < 0.6 * stator_err[i - 1]);
    BOOST_TEST(stator_err.back() < 1e-3);
    for (std::size_t i = 1; i < layer_err.size(); ++i)
      BOOST_TEST(layer_err[i] < 0.7 * layer_err[i - 1]);
    BOOST_TEST(layer_err.back() < 1e-3);
  }
}

// The stator's power balance (excitation = power through the contact, F_N and F_T times the stator
// top's velocity) does not depend on what is above the contact: it closes under refinement, at
// order 2 as for the point layer, with the Kelvin-Voigt continuum layer (F_T fed back) on the rigid
// rotor and with the point layer on the flexible rotor strip.
BOOST_AUTO_TEST_CASE(stator_power_balance_for_continuum_layer_and_flexible_rotor)
{
  for (const std::string variant : {"continuum layer", "flexible rotor"})
  {
    std::vector<double> err;
    for (int cells : {64, 128})
    {
      json j = reference_json();
      j["operating_point"]["rotor_speed_m_s"]    = -0.3;
      j["models"]["fem"]["cells_per_wavelength"] = cells;
      j["models"]["fem"]["max_iterations"]       = 80;
      if (variant == "continuum layer")
        j["models"]["fem"]["layer_model"] = "continuum";
      else
        j["motor"]["rotor"]["rigid"] = false;
      const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
      BOOST_REQUIRE(r.converged);
      const auto &p = r.power;
      err.push_back(stator_imbalance(p));
      BOOST_TEST_MESSAGE(variant << ", " << cells << " cells: excitation " << p.excitation << " W = " << p.stator_to_layer_normal
                                 << " (F_N) + " << p.stator_to_layer_tangential << " (F_T) W, rel. imbalance " << err.back());
      BOOST_TEST(p.excitation > 0);
      BOOST_TEST(std::isnan(p.friction)); // the layer's terms: point layer on a rigid rotor only
    }
    BOOST_TEST(err[1] < 0.35 * err[0]); // ~order 2 (measured 0.29, 0.24)
    BOOST_TEST(err[1] < 2e-3);
  }
}

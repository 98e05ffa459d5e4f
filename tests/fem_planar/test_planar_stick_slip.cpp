// Tests of the planar FE model (fem/planar), stick and slip (stage 3): the FE stick/slip state against the reduced model's, stall, the continuum
// layer with F_T fed back and its tangential penalty.
#define BOOST_TEST_MODULE fem_planar_stick_slip
#include "planar_fixtures.hpp"

using namespace planar_test;

// A slender, effectively rigid stator with the paper's decoupling (F_T not fed back): the FE
// stick/slip state against the reduced model's (Sec. 3.4, an independent implementation:
// closed-form zone profiles, bracketed transition points). The FE converges in h to a value
// within the slenderness error O((h_s / lambda)^2) = 6e-4 of the reduced model's.
BOOST_AUTO_TEST_CASE(stick_slip_vs_reduced_slender)
{
  for (double loss : {0.0, 0.1})
  {
    std::vector<double> force;
    double red_force = 0;
    for (int cells : {64, 128, 256})
    {
      json j = slender_tangential(40, cells, -0.022, false);
      j["motor"]["layer"]["loss_tangent"] = loss;
      const usm::Scene s = scene_from(j);
      const auto fe = usm::fem::solve_normal_contact(s, quiet_tangential());
      BOOST_REQUIRE(fe.converged);
      const auto red = usm::reduced::solve_operating_point(s, 32, s.operating_point.rotor_speed_m_s);
      red_force      = red.tangential.motor_force;
      force.push_back(fe.tangential.motor_force_n);
      const std::string tp = transitions_text(fe.tangential.transition_points_m, red.tangential.transition_points);
      BOOST_TEST_MESSAGE("tan delta " << loss << ", " << cells << " cells: F_motor FE " << fe.tangential.motor_force_n
                                      << " reduced " << red_force << "; transitions" << tp);
      // the same sequence of subzones, each transition within 2 um, once the nodes (spacing
      // 91 um at 128 cells) resolve the 20 um entry slip zone of the damped layer
      if (cells >= 128)
      {
        BOOST_REQUIRE(fe.tangential.transition_points_m.size() == red.tangential.transition_points.size());
        for (std::size_t i = 0; i < red.tangential.transition_points.size(); ++i)
          BOOST_TEST(std::abs(fe.tangential.transition_points_m[i] - red.tangential.transition_points[i]) < 2e-6);
      }
      // the decoupled stick/slip state leaves the normal state as it is
      const auto normal = usm::fem::solve_normal_contact(s, quiet());
      BOOST_TEST(std::abs(normal.c_m - fe.c_m) < 1e-8 * fe.c_m);
      BOOST_TEST(std::abs(normal.b_m - fe.b_m) < 1e-8 * fe.b_m);
    }
    BOOST_TEST(std::abs(force[2] - red_force) < 1e-3 * red_force);
  }
}

// The flexible rotor's surface moves too: v_rel contains its bottom's -v_d du_x/dx, the reduced
// model's v_d (h_r/2 + h_c) w_r'' (eq. 47 with the rotor arm). With a thin point layer (h_c -> 0
// at fixed k_z, k_x, so that the two arms agree) on the slender scene, the FE stick/slip state
// converges to the reduced model's (decoupled, as the paper).
BOOST_AUTO_TEST_CASE(flexible_rotor_stick_slip_vs_reduced_slender)
{
  // F_motor itself changes with h (the surface speeds scale with the heights): compare per height,
  // in units of the force scale mu F_axial
  std::vector<double> diff;
  for (int div : {80, 160, 320})
  {
    json j = slender_flexible(div, 256);
    j["motor"]["layer"]["height_m"]          = 2e-7;
    j["motor"]["layer"]["youngs_modulus_pa"] = j["motor"]["layer"]["youngs_modulus_pa"].get<double>() * 1e-3;
    j["operating_point"]["rotor_speed_m_s"]   = -0.022;
    j["models"]["fem"]["tangential_coupling"] = false;
    // the thin-layer limit at fixed k_z is a mathematical one: the point layer's compression
    // exceeds its vanishing height, which the admissibility check would otherwise refuse
    j["checks"]["layer_strain_max"] = 1e30;
    const usm::Scene s = scene_from(j);
    const auto fe = usm::fem::solve_normal_contact(s, quiet_tangential());
    BOOST_REQUIRE(fe.converged);
    const auto red = usm::reduced::solve_operating_point(s, 32, s.operating_point.rotor_speed_m_s);
    diff.push_back(std::abs(fe.tangential.motor_force_n - red.tangential.motor_force) /
                   (s.motor.friction_coefficient * s.motor.axial_force_n));
    const std::string tp = transitions_text(fe.tangential.transition_points_m, red.tangential.transition_points);
    BOOST_TEST_MESSAGE("h = lambda/" << div << ": F_motor FE " << fe.tangential.motor_force_n << " reduced "
                                     << red.tangential.motor_force << " (difference / mu F " << diff.back()
                                     << "); transitions" << tp);
    BOOST_REQUIRE(fe.tangential.transition_points_m.size() == red.tangential.transition_points.size());
    if (div == 320)
      for (std::size_t i = 0; i < red.tangential.transition_points.size(); ++i)
        BOOST_TEST(std::abs(fe.tangential.transition_points_m[i] - red.tangential.transition_points[i]) < 1e-5);
  }
  for (std::size_t i = 1; i < diff.size(); ++i)
    BOOST_TEST(diff[i] < 0.7 * diff[i - 1]);
  BOOST_TEST(diff.back() < 1e-3);
}

// At stall (v_r = 0) on the reference scene every contact node slips backwards: the motor force
// is mu times the preload exactly (eq. 26 with the sub-segment integration), and the stator's
// mount reaction balances int F_T (x-equilibrium of the stator with F_T fed back); with a
// flexible rotor strip, its own mean-u_x reaction balances -int F_T.
BOOST_AUTO_TEST_CASE(stall_is_full_slip_and_equilibrium)
{
  for (const bool rigid : {true, false})
  {
  json j = reference_json();
  j["operating_point"]["rotor_speed_m_s"] = 0.0;
  j["motor"]["rotor"]["rigid"]            = rigid;
  const usm::Scene s = scene_from(j);
  const auto r = usm::fem::solve_normal_contact(s, quiet_tangential());
  BOOST_REQUIRE(r.converged);
  const double mu_f = s.motor.friction_coefficient * s.motor.axial_force_n;
  BOOST_TEST_MESSAGE("stall: F_motor " << r.tangential.motor_force_n << " N, mu F_axial " << mu_f << ", subzones "
                                       << r.tangential.subzones.size() << ", reaction " << r.tangential.stator_reaction_n
                                       << ", int F_T " << r.tangential.tangential_force_integral_n);
  BOOST_REQUIRE(r.tangential.subzones.size() == 1);
  BOOST_TEST(r.tangential.subzones[0].state == -1);
  BOOST_TEST(std::abs(r.tangential.motor_force_n - mu_f) < 1e-9 * mu_f);
  BOOST_TEST(std::abs(r.tangential.stator_reaction_n - r.tangential.tangential_force_integral_n) <
             1e-7 * std::abs(r.tangential.tangential_force_integral_n));
  // the flexible rotor's mean-u_x reaction is the load it carries: -int F_T (x-equilibrium)
  if (!rigid)
    BOOST_TEST(std::abs(r.tangential.rotor_reaction_n + r.tangential.tangential_force_integral_n) <
               1e-7 * std::abs(r.tangential.tangential_force_integral_n));
  // F_T fed back changes the normal state (the paper's decoupling is an approximation)
  const auto normal = usm::fem::solve_normal_contact(s, quiet());
  BOOST_TEST(std::abs(normal.c_m - r.c_m) > 1e-9);
  }
}

// The continuum layer with F_T fed back to both bodies, at stall and at an operating point well
// below it (v_r = -0.3 m/s, where a whole-segment state decision made the node states cycle): the
// Coulomb bound at every node, the mount's reaction = int F_T, stick inside the zone away from stall,
// the subzones in material order, and (an independent check) F_motor = -n_w int F_T matches the
// nodal quadrature of F_T to the quadrature error of the kinks; the stator's power balance.
BOOST_AUTO_TEST_CASE(continuum_layer_stick_slip_with_feedback)
{
  // the third case, a thin stiff layer (h_c / 4 at the same k_z, k_x) with the default eps_T
  // (1000 G_c / h_c), needs the continuation in eps_T (the coupling continuation stagnates there)
  for (const auto &[v_r, thin] : std::vector<std::pair<double, bool>>{{0.0, false}, {-0.3, false}, {-0.3, true}})
  {
    json j = reference_json();
    if (thin)
    {
      j["motor"]["layer"]["height_m"]          = 0.00005;
      j["motor"]["layer"]["youngs_modulus_pa"] = 2.5e8;
      j["motor"]["layer"]["poisson_ratio"]     = 0.0;
    }
    j["operating_point"]["rotor_speed_m_s"]         = v_r;
    j["motor"]["layer"]["loss_tangent"]             = 0.0;
    j["models"]["fem"]["cells_per_wavelength"]      = 64;
    j["models"]["fem"]["layer_model"]               = "continuum";
    j["models"]["fem"]["normal_penalty_factor"]     = 100.0;
    if (!thin)
      j["models"]["fem"]["tangential_penalty_factor"] = 10.0;
    j["models"]["fem"]["max_iterations"]            = 80;
    const usm::Scene s = scene_from(j);
    const auto r = usm::fem::solve_normal_contact(s, quiet_tangential());
    BOOST_REQUIRE(r.converged);
    const double mu_f = s.motor.friction_coefficient * s.motor.axial_force_n;
    const auto  &t    = r.tangential;
    BOOST_TEST_MESSAGE("continuum" << (thin ? " (thin)" : "") << ", v_r = " << v_r << ": F_motor " << t.motor_force_n << " N, subzones "
                                           << t.subzones.size() << ", Newton " << r.iterations);
    BOOST_TEST(t.motor_force_n > 0.5 * mu_f); // drives at both speeds (no-load is beyond -0.5 m/s)
    BOOST_TEST(t.motor_force_n <= mu_f * (1 + 1e-9));
    for (const auto &n : t.samples)
      BOOST_TEST(std::abs(n[2]) <= s.motor.friction_coefficient * n[1] * (1 + 1e-9) + 1e-9);
    BOOST_TEST(std::abs(t.stator_reaction_n - t.tangential_force_integral_n) < 1e-7 * std::abs(t.tangential_force_integral_n));
    BOOST_TEST(std::abs(t.nodal_force_integral_n - t.tangential_force_integral_n) < 0.1 * std::abs(t.tangential_force_integral_n));
    const auto &p = r.power; // the stator's balance, to the discretisation error of 64 cells
    BOOST_TEST(p.excitation > 0);
    BOOST_TEST(stator_imbalance(p) < 1e-2);
    for (std::size_t k = 1; k < t.transition_points_m.size(); ++k)
      BOOST_TEST(t.transition_points_m[k] <= t.transition_points_m[k - 1] + 1e-12);
    if (v_r != 0)
    {
      BOOST_TEST(t.motor_force_n < 0.99 * mu_f);
      bool sticks = false;
      for (const auto &z : t.subzones)
        sticks = sticks || z.state == 0;
      BOOST_TEST(sticks);
    }
  }
}

// The tangential penalty eps_T of the continuum layer (F_T = eps_T g, in series with the layer's
// shear): with F_T fed back, F_motor at an operating point below stall stops depending on eps_T
// once it is large: the successive differences (eps_T x 10/3 each) shrink as for an O(1/eps_T)
// error (ratio 2.9, then 3.5; measured 3.5, 4.2) and the last one is below 1e-3 of F_motor.
BOOST_AUTO_TEST_CASE(continuum_layer_tangential_penalty_independence)
{
  std::vector<double> force;
  for (double eps_t : {10.0, 30.0, 100.0, 300.0})
  {
    json j = reference_json();
    j["operating_point"]["rotor_speed_m_s"]         = -0.3;
    j["motor"]["layer"]["loss_tangent"]             = 0.0;
    j["models"]["fem"]["cells_per_wavelength"]      = 128;
    j["models"]["fem"]["layer_model"]               = "continuum";
    j["models"]["fem"]["tangential_penalty_factor"] = eps_t;
    j["models"]["fem"]["max_iterations"]            = 80;
    const auto r = usm::fem::solve_normal_contact(scene_from(j), quiet_tangential());
    BOOST_REQUIRE(r.converged);
    force.push_back(r.tangential.motor_force_n);
    BOOST_TEST_MESSAGE("eps_T = " << eps_t << " s G_c/h_c: F_motor " << r.tangential.motor_force_n << " N, Newton "
                                  << r.iterations);
  }
  for (std::size_t i = 2; i < force.size(); ++i)
    BOOST_TEST(std::abs(force[i - 1] - force[i - 2]) / std::abs(force[i] - force[i - 1]) > 2.5);
  BOOST_TEST(std::abs(force[3] - force[2]) < 1e-3 * force[3]);
}

// Tangential contact (Sec. 3.4): the pure-slip limit, the stall force, the pure-stick no-load
// speed of App. B, continuity and admissibility of the stick/slip solution, and the energy
// balance of an operating point.
#define BOOST_TEST_MODULE tangential_contact
#include <boost/test/unit_test.hpp>

#include "fixtures.hpp"

#include <usm/reduced/studies.hpp>

using namespace usm::reduced;
namespace tt = boost::test_tools;

namespace
{
struct Setup
{
  usm::Scene         scene;
  NormalContactModel model;
  NormalSolution     normal;
  explicit Setup(const std::vector<std::string> &sets, int n = 16)
    : scene(fixtures::reference(sets)), model(scene, n), normal(model.solve())
  {}
};
} // namespace

BOOST_AUTO_TEST_CASE(pure_slip_limit)
{
  // k_x -> infinity: u_c -> 0, so F_T = mu F_N sign(v_s - v_r) (rigid rotor); integrate directly
  Setup s({"motor.layer.tangential_stiffness_factor=1e7"});
  for (const double v_r : {-0.1, -0.25, -0.35})
  {
    const TangentialContactModel tm(s.model, s.normal, v_r);
    const TangentialSolution     t = tm.solve();
    const double direct = 11 * fixtures::integrate(
                                 [&](double x) {
                                   const double v = tm.stator_surface_velocity(x) - v_r;
                                   return 0.1 * tm.normal_force(x) * (v > 0 ? 1.0 : -1.0);
                                 },
                                 -s.normal.b, s.normal.c, 2000);
    BOOST_TEST(t.motor_force_eq45 == direct, tt::tolerance(2e-3));
  }
}

BOOST_AUTO_TEST_CASE(stall_force_is_mu_f_axial_when_the_whole_zone_slips)
{
  for (const char *kx : {"1", "10", "100"})
  {
    Setup s({std::string("motor.layer.tangential_stiffness_factor=") + kx});
    const TangentialSolution t = TangentialContactModel(s.model, s.normal, 0.0).solve();
    BOOST_TEST(t.zones.size() == 1u);
    BOOST_TEST(!t.zones.front().stick);
    BOOST_TEST(t.motor_force == 0.1 * 900, tt::tolerance(1e-9));
  }
}

BOOST_AUTO_TEST_CASE(pure_stick_no_load_speed)
{
  // mu large (10): no slip; d = 0, rigid rotor, stiff stator (a sinusoid): the no-load speed follows
  // from int u_c = 0 with u_c(c) = 0 in eq. (48): v_r = -h_s Omega w sin(kc) / (2 c)
  Setup s({"motor.friction_coefficient=10", "motor.layer.loss_tangent=0", "motor.stator.modulus_factor=3e4",
           "operating_point.excitation=first_harmonic"}, 8);
  auto force = [&](double v) { return TangentialContactModel(s.model, s.normal, v).solve().motor_force; };
  const double v_nl = no_load_speed(force, -0.4);
  const usm::Derived d = usm::derive(s.scene);
  const double expected = -0.00654 * d.omega * 2e-6 * std::sin(d.k * s.normal.c) / (2 * s.normal.c);
  BOOST_TEST(v_nl == expected, tt::tolerance(1e-6));
  const TangentialSolution t = TangentialContactModel(s.model, s.normal, v_nl).solve();
  BOOST_TEST(t.zones.size() == 1u);
  BOOST_TEST(t.zones.front().stick);
}

BOOST_AUTO_TEST_CASE(stick_slip_solution_is_admissible_and_continuous)
{
  for (const char *rigid : {"true", "false"})
  {
    Setup s({std::string("motor.rotor.rigid=") + rigid});
    for (const double v_r : {-0.05, -0.2, -0.3, -0.38, -0.41, -0.45})
    {
      const TangentialContactModel tm(s.model, s.normal, v_r);
      const TangentialSolution     t = tm.solve();
      const double fscale = 0.1 * 900 / 11 / (s.normal.b + s.normal.c);
      BOOST_TEST(t.transition_points.front() == s.normal.c);
      BOOST_TEST(t.transition_points.back() == -s.normal.b);
      for (std::size_t i = 0; i < t.zones.size(); ++i)
      {
        const Zone &z = t.zones[i];
        // inside each subzone: |F_T| <= mu F_N, v_rel = 0 in stick, sign(v_rel) = sign in slip
        for (int j = 1; j < 20; ++j)
        {
          const double x = z.upstream + (z.downstream - z.upstream) * j / 20.0;
          BOOST_TEST(std::abs(tm.tangential_force(t, x)) <= 0.1 * tm.normal_force(x) * (1 + 1e-9) + 1e-9 * fscale);
          if (z.stick)
            BOOST_TEST(std::abs(tm.relative_velocity(t, x)) < 1e-9);
          else
            BOOST_TEST(z.sign * tm.relative_velocity(t, x) >= -1e-9);
        }
        // at each transition u_c and F_T are continuous (matching conditions of Sec. 3.4)
        if (i + 1 < t.zones.size())
        {
          const Zone &n = t.zones[i + 1];
          const double p = z.downstream;
          BOOST_TEST(n.upstream == p);
          const double du = std::abs(tm.layer_displacement(t, p + 1e-12) - tm.layer_displacement(t, p - 1e-12));
          BOOST_TEST(du < 1e-12);
          const double df = std::abs(tm.tangential_force(t, p + 1e-12) - tm.tangential_force(t, p - 1e-12));
          BOOST_TEST(df < 1e-6 * fscale);
        }
      }
      BOOST_TEST(std::abs(tm.layer_displacement(t, s.normal.c)) < 1e-18); // eq. (44)
    }
  }
}

BOOST_AUTO_TEST_CASE(energy_balance_of_an_operating_point)
{
  // Rigid rotor: the power the stator surface delivers through F_T goes into friction in the
  // slip subzones, the layer's tangential dashpot, the relaxation of the shear the layer carries
  // out of the zone, and the rotor's motion against the load:
  //   int F_T v_s = int F_T v_rel + d_x int (v_d u_c')^2 + |v_d| k_x u_c(-b)^2 / 2 + v_r int F_T
  for (const char *kx : {"1", "10"})
  {
    Setup s({std::string("motor.layer.tangential_stiffness_factor=") + kx});
    for (const double v_r : {-0.1, -0.3, -0.39})
    {
      const TangentialContactModel tm(s.model, s.normal, v_r);
      const TangentialSolution     t = tm.solve();
      const usm::Derived &d = tm.derived();
      double p_stator = 0, p_friction = 0, p_dashpot = 0;
      for (const Zone &z : t.zones)
      {
        p_stator += fixtures::integrate([&](double x) { return tm.tangential_force(t, x) * tm.stator_surface_velocity(x); },
                                        z.downstream, z.upstream, 200);
        p_friction += fixtures::integrate([&](double x) { return tm.tangential_force(t, x) * tm.relative_velocity(t, x); },
                                          z.downstream, z.upstream, 200);
        p_dashpot += fixtures::integrate([&](double x) { return d.d_x * std::pow(d.v_d * tm.layer_displacement(t, x, 1), 2); },
                                         z.downstream, z.upstream, 200);
      }
      const double u_exit  = tm.layer_displacement(t, -s.normal.b);
      const double p_relax = 0.5 * std::abs(d.v_d) * d.k_x * u_exit * u_exit;
      const double p_out   = v_r * t.force_integral;
      BOOST_TEST(p_friction >= 0.0);
      BOOST_TEST(p_out > 0.0);
      BOOST_TEST(p_stator == p_friction + p_dashpot + p_relax + p_out, tt::tolerance(1e-6));
    }
  }
}

BOOST_AUTO_TEST_CASE(many_subzones_near_no_load_with_a_flexible_rotor)
{
  // Fig. 11: near no-load, driving and braking nearly cancel and several subzones appear
  Setup s({"motor.rotor.rigid=false"});
  const TangentialSolution t = TangentialContactModel(s.model, s.normal, -0.3).solve();
  BOOST_TEST(t.zones.size() >= 3u);
}

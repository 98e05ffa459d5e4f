// Normal contact problem (Sec. 3.3): symmetry of the elastic solution, the stiff-stator limit
// against an imposed sinusoid on a Winkler layer, the exact Jacobian, the full-contact branch, the
// energy balance and the convergence in N.
#define BOOST_TEST_MODULE normal_contact
#include <boost/test/unit_test.hpp>

#include "fixtures.hpp"

#include <usm/reduced/normal_contact.hpp>

using namespace usm::reduced;
namespace tt = boost::test_tools;

BOOST_AUTO_TEST_CASE(elastic_solution_is_symmetric)
{
  for (const char *rigid : {"true", "false"})
  {
    const usm::Scene scene = fixtures::reference({"motor.layer.loss_tangent=0", std::string("motor.rotor.rigid=") + rigid});
    const NormalContactModel m(scene, 12);
    const NormalSolution     s = m.solve();
    BOOST_TEST(s.b == s.c, tt::tolerance(1e-9));
    BOOST_TEST(s.B.lpNorm<Eigen::Infinity>() < 1e-12 * s.stator_amplitude());
    BOOST_TEST(s.D.lpNorm<Eigen::Infinity>() < 1e-12 * s.stator_amplitude());
    BOOST_TEST(s.stator_amplitude() == 2e-6, tt::tolerance(1e-10));
    // preload balance: <F_N, 1> = F_axial / n_w
    const double load = fixtures::integrate([&](double x) { return m.normal_force(s, x); }, -s.b, s.c);
    BOOST_TEST(load == 900.0 / 11, tt::tolerance(1e-9));
  }
}

BOOST_AUTO_TEST_CASE(stiff_stator_against_winkler_contact_of_a_sinusoid)
{
  // A very stiff stator keeps the imposed first harmonic only. Against a rigid rotor with d = 0
  // the contact half-angle solves sin(t) - t cos(t) = k F / (2 n_w k_z w_hat).
  const usm::Scene scene = fixtures::reference({"motor.layer.loss_tangent=0", "motor.stator.modulus_factor=3e4",
                                                "operating_point.excitation=first_harmonic"});
  const NormalContactModel m(scene, 8);
  const NormalSolution     s = m.solve();
  const usm::Derived d = usm::derive(scene);
  const double kappa = d.k * 900.0 / 11 / (2 * d.k_z * 2e-6);
  double lo = 0, hi = M_PI;
  for (int i = 0; i < 100; ++i)
  {
    const double t = 0.5 * (lo + hi);
    (std::sin(t) - t * std::cos(t) < kappa ? lo : hi) = t;
  }
  BOOST_TEST(s.c == lo / d.k, tt::tolerance(1e-5));
  BOOST_TEST(s.w_r0 == 2e-6 * std::cos(lo), tt::tolerance(1e-5));
  BOOST_TEST(std::abs(s.A(2)) < 1e-4 * s.A(0));

  // With d_z > 0 the zone shifts; the three conditions (mean force, (42), (43)) for the imposed
  // sinusoid are solved here independently with quadrature and a finite-difference Newton.
  const usm::Scene sd = fixtures::reference({"motor.stator.modulus_factor=3e4", "operating_point.excitation=first_harmonic"});
  const NormalContactModel md(sd, 8);
  const NormalSolution     t = md.solve();
  const usm::Derived dd = usm::derive(sd);
  const double w = 2e-6, k = dd.k;
  // unknowns: phase shift p of the crest, b, c, w_r0; with w_s = w cos(k(x - p)) the first
  // harmonic amplitude stays w
  auto F = [&](const Eigen::Vector4d &u) {
    const double p = u(0), b = u(1), c = u(2), r0 = u(3);
    auto fn = [&](double x) { return dd.k_z * (w * std::cos(k * (x - p)) - r0) - dd.d_z * dd.v_d * w * k * std::sin(k * (x - p)); };
    Eigen::Vector4d r;
    r(0) = (fixtures::integrate(fn, -b, c) - 900.0 / 11) / (900.0 / 11);
    r(1) = (w * std::cos(k * (c - p)) - r0) / w;
    r(2) = fn(-b) / (dd.k_z * w);
    // stator first-harmonic sine balance of a rigid stator shape is not needed: the phase is
    // fixed by the model's B_1/A_1 ratio
    r(3) = p - std::atan2(t.B(0), t.A(0)) / k;
    return r;
  };
  Eigen::Vector4d u(std::atan2(t.B(0), t.A(0)) / k, s.b, s.c, s.w_r0);
  for (int it = 0; it < 30; ++it)
  {
    const Eigen::Vector4d r = F(u);
    if (r.norm() < 1e-13)
      break;
    Eigen::Matrix4d J;
    const Eigen::Vector4d h(1e-9, 1e-9, 1e-9, 1e-13);
    for (int j = 0; j < 4; ++j)
    {
      Eigen::Vector4d e = u;
      e(j) += h(j);
      J.col(j) = (F(e) - r) / h(j);
    }
    u -= J.partialPivLu().solve(r);
  }
  BOOST_TEST(t.b == u(1), tt::tolerance(1e-4));
  BOOST_TEST(t.c == u(2), tt::tolerance(1e-4));
  BOOST_TEST(t.w_r0 == u(3), tt::tolerance(1e-4));
  // damping: the layer leaves B still compressed, and carries force at C where it arrives
  BOOST_TEST(md.stator(t, -t.b) - md.rotor(t, -t.b) > 0.0);
  BOOST_TEST(md.normal_force(t, t.c - 1e-12) > 0.0);
}

BOOST_AUTO_TEST_CASE(exact_jacobian_against_finite_differences)
{
  for (const char *rigid : {"true", "false"})
  {
    const usm::Scene scene = fixtures::reference({std::string("motor.rotor.rigid=") + rigid, "motor.stator.loss_factor=0.01"});
    const NormalContactModel m(scene, 6);
    const NormalSolution     s = m.solve();
    Eigen::VectorXd y = m.pack(s);
    y(0) *= 1.01; // away from the solution, so that every term matters
    y(y.size() - 1) *= 0.97;
    const double omega = 2 * M_PI * 42200;
    Eigen::VectorXd r, r1, r2, dw;
    Eigen::MatrixXd J;
    m.residual(y, s.moment_amplitude, omega, r, &J, &dw);
    const Eigen::VectorXd cs = m.column_scales();
    for (int j = 0; j < y.size(); ++j)
    {
      Eigen::VectorXd yp = y, ym = y;
      const double h = 1e-6 * cs(j);
      yp(j) += h;
      ym(j) -= h;
      m.residual(yp, s.moment_amplitude, omega, r1, nullptr, nullptr);
      m.residual(ym, s.moment_amplitude, omega, r2, nullptr, nullptr);
      const Eigen::VectorXd fd = (r1 - r2) / (2 * 1e-6); // per scaled unknown
      BOOST_TEST((fd - J.col(j)).norm() < 1e-6 * (1 + J.col(j).norm()), "column " << j << " rigid=" << rigid);
    }
    m.residual(y, s.moment_amplitude, omega * (1 + 1e-7), r1, nullptr, nullptr);
    m.residual(y, s.moment_amplitude, omega * (1 - 1e-7), r2, nullptr, nullptr);
    BOOST_TEST(((r1 - r2) / (2e-7 * omega) - dw).norm() < 1e-6 * (1 + dw.norm()));
  }
}

BOOST_AUTO_TEST_CASE(full_contact_against_closed_form)
{
  // A small amplitude against a large preload: contact over the whole wavelength. Rigid rotor,
  // first-harmonic moment: (lambda/2) [(S + k_z) A + d_z v_d k B] = M_hat <M'', cos>, and
  // (lambda/2) [(S + k_z) B - d_z v_d k A] = 0.
  const usm::Scene scene = fixtures::reference({"operating_point.excitation=first_harmonic", "motor.axial_force_n=20000"});
  const NormalContactModel m(scene, 8);
  const NormalSolution     s = m.solve();
  BOOST_TEST(s.full_contact);
  BOOST_TEST(m.consistency_violation(s) == 0.0);
  const usm::Derived d = usm::derive(scene);
  const double S = 5e7 + d.EI_s * std::pow(d.k, 4) - d.rhoA_s * d.omega * d.omega + d.k_z, c = d.d_z * d.v_d * d.k;
  const double rhs = s.moment_amplitude * (-d.k * d.k * scene.motor.wavelength_m / 2) / (scene.motor.wavelength_m / 2);
  const double A = S * rhs / (S * S + c * c), B = c * rhs / (S * S + c * c);
  BOOST_TEST(s.A(0) == A, tt::tolerance(1e-10));
  BOOST_TEST(s.B(0) == B, tt::tolerance(1e-10));
  BOOST_TEST(s.w_r0 == -d.p / d.k_z, tt::tolerance(1e-12));
  BOOST_TEST(s.A.tail(7).norm() < 1e-20);
}

BOOST_AUTO_TEST_CASE(energy_balance_of_the_normal_problem)
{
  // Power of the moment excitation = stator damping + layer damping in contact + relaxation of
  // the compression the layer carries out of the zone (|v_d| k_z g(-b)^2 / 2).
  for (const char *rigid : {"true", "false"})
  {
    const usm::Scene scene = fixtures::reference({"motor.stator.loss_factor=0.004", std::string("motor.rotor.rigid=") + rigid});
    const NormalContactModel m(scene, 16);
    const NormalSolution     s = m.solve();
    const usm::Derived d = usm::derive(scene);
    const double lambda = scene.motor.wavelength_m;
    // P_M = -v_w <M'', w_s'>, from the load vector and the Fourier coefficients
    double p_in = 0.0;
    for (int n = 1; n <= 16; ++n)
      p_in += -d.v_w * m.load_vector()(TrigBasis::cos_index(n)) * s.moment_amplitude * (n * d.k) * s.B(n - 1);
    const double p_stator = 0.004 / d.omega_ref * d.EI_s * d.v_w * d.v_w *
                            fixtures::integrate([&](double x) { return std::pow(m.stator(s, x, 3), 2); }, -lambda / 2, lambda / 2);
    const double p_layer = d.d_z * d.v_d * d.v_d *
                           fixtures::integrate([&](double x) { return std::pow(m.stator(s, x, 1) - m.rotor(s, x, 1), 2); }, -s.b, s.c);
    const double g_exit = m.stator(s, -s.b) - m.rotor(s, -s.b);
    const double p_relax = 0.5 * std::abs(d.v_d) * d.k_z * g_exit * g_exit;
    BOOST_TEST(p_in > 0.0);
    BOOST_TEST(p_in == p_stator + p_layer + p_relax, tt::tolerance(1e-7));
  }
}

BOOST_AUTO_TEST_CASE(convergence_in_the_number_of_harmonics)
{
  // The square-wave moment (22) forces odd harmonics with <M'', cos nkx> ~ n, so the stator's
  // own coefficients decay like n^-3: w_s converges like N^-2 and w_s' like N^-1. The elastic
  // zone depends on w_s only; with damping the exit condition (43) involves g' as well, and the
  // error oscillates with an observed order between 1 and 2. A first-harmonic moment leaves only
  // the contact force (kink or jump at the boundaries): coefficients ~ n^-5, a much higher order.
  struct Case
  {
    std::vector<std::string> sets;
    double                   min_order;
  };
  for (const Case &c : {Case{{"motor.rotor.rigid=false"}, 1.0},
                        Case{{"motor.rotor.rigid=true", "motor.layer.loss_tangent=0"}, 2.0},
                        Case{{"operating_point.excitation=first_harmonic", "motor.rotor.rigid=false"}, 4.0}})
  {
    const usm::Scene scene = fixtures::reference(c.sets);
    const NormalSolution ref = NormalContactModel(scene, 255).solve();
    std::vector<double> n, e;
    for (int N : {7, 15, 31, 63})
    {
      const NormalSolution s = NormalContactModel(scene, N).solve();
      n.push_back(N);
      e.push_back(std::abs(s.b + s.c - ref.b - ref.c) / (ref.b + ref.c));
    }
    const double order = fixtures::observed_order(n, e);
    BOOST_TEST_MESSAGE("contact length: observed order in N = " << order << " for " << c.sets.front()
                                                                << ", errors " << e[0] << " ... " << e[3]);
    BOOST_TEST(order > c.min_order);
    BOOST_TEST(e.back() < 2e-5);
  }
}

BOOST_AUTO_TEST_CASE(moment_mode)
{
  const usm::Scene scene = fixtures::reference();
  const NormalContactModel m(scene, 10);
  const NormalSolution     a = m.solve();
  // from the amplitude-mode state, the moment mode stays on it
  const NormalSolution b = m.solve_for_moment(a.moment_amplitude, &a);
  BOOST_TEST(b.stator_amplitude() == 2e-6, tt::tolerance(1e-8));
  BOOST_TEST(b.c == a.c, tt::tolerance(1e-8));
  // without a start, at 42.2 kHz the first-harmonic balance has several roots (Fig. 5): the
  // search reports them and returns a converged state with the same M_hat
  const NormalSolution c = m.solve_for_moment(a.moment_amplitude);
  BOOST_TEST(c.candidate_states >= 2);
  BOOST_TEST(c.moment_amplitude == a.moment_amplitude, tt::tolerance(1e-12));
  // -M_hat gives the same state half a wavelength away
  const NormalSolution d = m.solve_for_moment(-c.moment_amplitude);
  BOOST_TEST(d.alpha(scene.motor.wavelength_m) == c.alpha(scene.motor.wavelength_m), tt::tolerance(1e-7));
  BOOST_TEST(d.A(0) == -c.A(0), tt::tolerance(1e-7));
}

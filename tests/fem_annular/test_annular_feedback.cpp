// F_T fed back to the stator in the annular model (issue 14): the compliances to circumferential
// and radial surface loads (reciprocity with the normal ones, rotation invariance of the
// quarter-period-shifted family, the thin disk's torsion), the fixed point of the normal solve and
// the stick/slip march (self-consistent, Coulomb, axial force and power balance; the power balance
// closing at the march's O(dphi) for every M and mesh, fed back or not), and that without the
// feedback nothing changes. Coarse mesh of the reference scene, M = 4 (and 2, and the mesh x 2).
#define BOOST_TEST_MODULE annular_feedback
#include "../support/parallel_fixture.hpp"

#include <usm/fem/annular.hpp>

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
using Coefficients = std::vector<std::vector<double>>; // [station][coefficient]

usm::fem::AnnularProblem coarse_problem(const bool feedback)
{
  usm::fem::AnnularProblem q = usm::fem::annular_problem(usm::load_scene(
    std::string(USM_SCENE_DIR) + "/reference.json",
    {{"models.fem.cells_per_wavelength", "16"}, {"models.fem.stator_cells_through_height", "4"}}));
  q.harmonics           = 4;
  q.tangential_feedback = feedback;
  return q;
}

const usm::fem::AnnularModel &coupled_model()
{
  static const usm::fem::AnnularModel m(coarse_problem(true));
  return m;
}

/// a deterministic load with every station and coefficient present
Coefficients load(const unsigned int S, const unsigned int B, const double seed)
{
  Coefficients t(S, std::vector<double>(B));
  for (unsigned int j = 0; j < S; ++j)
    for (unsigned int k = 0; k < B; ++k)
      t[j][k] = std::sin(seed * (1.3 + j) + 0.7 * k) + 0.2 * std::cos(seed + k);
  return t;
}

/// the work of tractions t on displacements u: sum over components and coefficients of t . face_mass u
double work(const usm::fem::AnnularModel &m, const std::array<Coefficients, 3> &t, const std::array<Coefficients, 3> &u)
{
  const auto F = m.face_mass();
  double w = 0;
  for (unsigned int c = 0; c < 3; ++c)
    for (std::size_t j = 0; j < F.size(); ++j)
      for (std::size_t l = 0; l < F.size(); ++l)
        for (std::size_t k = 0; k < t[c][j].size(); ++k)
          w += t[c][j][k] * F[j][l] * u[c][l][k];
  return w;
}

/// the coefficients of f(phi - delta)
Coefficients rotated(Coefficients t, const double delta)
{
  for (auto &c : t)
    for (std::size_t m = 1; 2 * m < c.size(); ++m)
    {
      const double a = c[2 * m - 1], b = c[2 * m], cs = std::cos(m * delta), sn = std::sin(m * delta);
      c[2 * m - 1] = a * cs - b * sn, c[2 * m] = a * sn + b * cs;
    }
  return t;
}

double max_abs_difference(const Coefficients &a, const Coefficients &b)
{
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j)
    for (std::size_t k = 0; k < a[j].size(); ++k)
      d = std::max(d, std::abs(a[j][k] - b[j][k]));
  return d;
}

double max_abs(const Coefficients &a)
{
  double d = 0;
  for (const auto &c : a)
    for (const double v : c)
      d = std::max(d, std::abs(v));
  return d;
}
} // namespace

BOOST_AUTO_TEST_CASE(tangential_compliances_are_reciprocal_and_rotation_invariant)
{
  const auto &m = coupled_model();
  const unsigned int S = m.station_radii().size(), M = 4, B = 2 * M + 1;
  const std::array<Coefficients, 3> t1{{load(S, B, 0.4), load(S, B, 1.1), load(S, B, 2.3)}},
    t2{{load(S, B, 3.1), load(S, B, 0.9), load(S, B, 1.7)}};
  const auto u1 = m.surface_response(M, t1[0], t1[1], t1[2]), u2 = m.surface_response(M, t2[0], t2[1], t2[2]);
  // Betti: the operator of every harmonic is real and symmetric, so the work of t1 on u(t2) is the
  // work of t2 on u(t1); a wrong sign in the shifted family's circumferential pattern breaks it
  const double w12 = work(m, t1, u2), w21 = work(m, t2, u1);
  BOOST_TEST_MESSAGE("Betti: " << w12 << " vs " << w21);
  BOOST_TEST(std::abs(w12 - w21) < 1e-9 * std::abs(w12));
  // each component against the others separately (the new columns against the normal ones)
  for (unsigned int a = 0; a < 3; ++a)
    for (unsigned int b = 0; b < 3; ++b)
    {
      std::array<Coefficients, 3> ta{{{}, {}, {}}}, tb{{{}, {}, {}}};
      ta[a] = t1[a], tb[b] = t2[b];
      const auto ua = m.surface_response(M, ta[0], ta[1], ta[2]), ub = m.surface_response(M, tb[0], tb[1], tb[2]);
      std::array<Coefficients, 3> za = ta, zb = tb;
      for (auto *z : {&za, &zb})
        for (auto &c : *z)
          if (c.empty())
            c.assign(S, std::vector<double>(B, 0.0));
      const double wab = work(m, za, ub), wba = work(m, zb, ua);
      BOOST_TEST(std::abs(wab - wba) <= 1e-9 * std::max(std::abs(work(m, za, ua)), std::abs(work(m, zb, ub))));
    }
  // positive work of a static load (m = 0 alone: the clamped annulus, K positive definite)
  std::array<Coefficients, 3> t0 = t1;
  for (auto &c : t0)
    for (auto &s : c)
      std::fill(s.begin() + 1, s.end(), 0.0);
  BOOST_TEST(work(m, t0, m.surface_response(M, t0[0], t0[1], t0[2])) > 0);
  // rotation: the response of the load turned by delta is the response turned by delta (the
  // shifted family is the base family a quarter period on)
  for (const double delta : {0.3, M_PI / 2, 1.9})
  {
    const auto ur = m.surface_response(M, rotated(t1[0], delta), rotated(t1[1], delta), rotated(t1[2], delta));
    for (unsigned int c = 0; c < 3; ++c)
      BOOST_TEST(max_abs_difference(ur[c], rotated(u1[c], delta)) < 1e-12 * max_abs(u1[c]));
  }
}

BOOST_AUTO_TEST_CASE(uniform_shear_twists_the_clamped_annulus_as_a_thin_disk)
{
  // m = 0 with a uniform circumferential traction tau on the strip: the torque T = 2 pi tau int r^2 dr
  // passes through every radius below the strip, tau_rtheta = T / (2 pi r^2 h), so the rotation
  // at the strip's inner edge r_s is (u_theta / r)(r_s) = T / (4 pi G h) (1 / r_i^2 - 1 / r_s^2)
  // (thin disk, shear uniform through the height: the load on the top face spreads over a length
  // of order h, so the FE value lies within a few h / (r_s - r_i) of it).
  const auto &m = coupled_model();
  const auto &p = m.problem();
  const unsigned int S = m.station_radii().size(), M = 4, B = 2 * M + 1;
  const double tau = 1e4;
  Coefficients tt(S, std::vector<double>(B, 0.0));
  for (auto &c : tt)
    c[0] = tau;
  const auto u = m.surface_response(M, {}, {}, tt);
  const double ri = p.stator.inner_radius_m, rs = m.station_radii().front(), ra = m.station_radii().back(),
               h = p.stator.height_m, G = p.stator.youngs_modulus_pa / (2 * (1 + p.stator.poisson_ratio));
  double T = 0; // the consistent nodal torque: sum_j (face_mass tau)_j r_j 2 pi
  for (unsigned int j = 0; j < S; ++j)
    T += 2 * M_PI * m.station_weights()[j] * tau * m.station_radii()[j];
  BOOST_TEST(std::abs(T / (2 * M_PI * tau * (std::pow(ra, 3) - std::pow(rs, 3)) / 3) - 1) < 1e-9);
  const double closed = T / (4 * M_PI * G * h) * (1 / (ri * ri) - 1 / (rs * rs)), fe = u[2][0][0] / rs;
  BOOST_TEST_MESSAGE("rotation at r_s: FE " << fe << " thin disk " << closed << " (h / (r_s - r_i) = " << h / (rs - ri) << ")");
  BOOST_TEST(std::abs(fe / closed - 1) < 0.1);
  // no bending or radial motion from a pure torsion (n = 0 decouples)
  BOOST_TEST(max_abs(u[0]) < 1e-12 * std::abs(u[2][0][0]));
  BOOST_TEST(max_abs(u[1]) < 1e-12 * std::abs(u[2][0][0]));
}

BOOST_AUTO_TEST_CASE(without_feedback_nothing_changes)
{
  // the model with the feedback's compliances solves the plain normal problem bit for bit as the
  // one without them, and solve_coupled without the feedback is the march on the given state
  const usm::fem::AnnularModel plain(coarse_problem(false));
  const auto a = plain.solve_normal(4), b = coupled_model().solve_normal(4);
  BOOST_TEST(a.u_z == b.u_z);
  BOOST_TEST(a.u_r == b.u_r);
  BOOST_TEST(a.u_theta == b.u_theta);
  const auto c = plain.solve_coupled(a, -3.0);
  const auto t = plain.solve_tangential(a, -3.0);
  BOOST_TEST(c.iterations == 0);
  BOOST_TEST(c.tangential.torque_n_m == t.torque_n_m);
  BOOST_TEST(c.normal.u_z == a.u_z);
  // and the plain model refuses a tangential load (no compliances for it)
  BOOST_CHECK_THROW(plain.surface_response(4, {}, {}, load(a.u_z.size(), 9, 1.0)), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(fed_back_fixed_point_is_consistent_and_admissible)
{
  const auto &m = coupled_model();
  const auto &p = m.problem();
  const unsigned int M = 4, S = m.station_radii().size();
  const usm::fem::AnnularNormalState n0 = m.solve_normal(M);
  BOOST_REQUIRE(n0.converged);
  const double T0 = m.solve_tangential(n0, 0.0).torque_n_m;
  for (const double w : {0.0, -5.0, -9.0})
  {
    const usm::fem::AnnularCoupledState c = m.solve_coupled(n0, w);
    const usm::fem::AnnularTangentialState &t = c.tangential;
    BOOST_TEST_MESSAGE("omega_r " << w << ": " << c.iterations << " iterations, change " << c.change << ", torque "
                       << t.torque_n_m << " (not fed back " << m.solve_tangential(n0, w).torque_n_m << "), balance "
                       << t.balance_relative);
    BOOST_REQUIRE(c.converged);
    BOOST_TEST(c.iterations >= 1);
    BOOST_TEST(c.normal.converged);
    BOOST_TEST(c.normal.force_balance_relative < 1e-8);
    BOOST_TEST(c.normal.amplitude_error_relative < 1e-8);
    BOOST_TEST(t.coulomb_violation < 1e-12);
    BOOST_TEST(std::abs(t.torque_n_m) <= t.coulomb_torque_n_m * (1 + 1e-12));
    BOOST_TEST(t.balance_relative < 1e-2);
    // a fixed point: the F_T the march gives on the reported state is the one fed back into it
    Coefficients ft = c.normal.fed_back.theta;
    BOOST_TEST(max_abs_difference(t.traction.theta, ft) <= p.feedback.tolerance * max_abs(t.traction.theta) * 1.0001);
    // and the reported surface is the stator's response to minus (F_N, F_T) plus the drive; the
    // drive acts on m = 1 only, so u_z of every harmonic m >= 2 is the response alone
    Coefficients fz(S), fr = c.normal.fed_back.r, fth = ft;
    for (unsigned int j = 0; j < S; ++j)
    {
      fz[j] = c.normal.force[j];
      for (auto *v : {&fz[j], &fr[j], &fth[j]})
        for (double &x : *v)
          x = -x;
    }
    const auto u = m.surface_response(M, fz, fr, fth);
    for (unsigned int j = 0; j < S; ++j)
      for (unsigned int k = 3; k < 2 * M + 1; ++k)
        BOOST_TEST(std::abs(u[0][j][k] - c.normal.u_z[j][k]) < 1e-8 * p.target_amplitude_m);
  }
  // the feedback changes the stall torque, by less than the Coulomb torque's share that the
  // stator's compliance can take (a change, not a new motor)
  const double T1 = m.solve_coupled(n0, 0.0).tangential.torque_n_m;
  BOOST_TEST_MESSAGE("stall torque: fed back " << T1 << ", not fed back " << T0);
  BOOST_TEST(T1 != T0);
  BOOST_TEST(std::abs(T1 / T0 - 1) < 0.2);
}

BOOST_AUTO_TEST_CASE(power_balance_closes_in_harmonics_and_mesh_with_and_without_feedback)
{
  // input = dissipation + convected + output at the layer; what is left is the march's backward
  // Euler loss, O(dphi): it neither grows with the harmonics M nor with the (r, z) mesh, and it
  // falls to about a quarter when the march's steps are quadrupled, for F_T fed back or not.
  for (const bool feedback : {false, true})
    for (const unsigned int refine : {0u, 1u})
    {
      std::vector<double> imbalance; // [steps][M]
      for (const unsigned int steps : {400u, 1600u})
      {
        usm::fem::AnnularProblem q = coarse_problem(feedback);
        q.stator.radial_cells <<= refine, q.stator.strip_cells <<= refine, q.stator.height_cells <<= refine;
        q.theta_steps = steps;
        const usm::fem::AnnularModel m(q);
        for (const unsigned int M : {2u, 4u})
        {
          const usm::fem::AnnularCoupledState c = m.solve_coupled(m.solve_normal(M), -5.0);
          BOOST_REQUIRE(c.converged);
          BOOST_TEST(c.tangential.output_w > 0);
          imbalance.push_back(c.tangential.balance_relative);
        }
      }
      BOOST_TEST_MESSAGE("feedback " << feedback << ", mesh x" << (1 << refine) << ": imbalance M = 2, 4 at 400 steps "
                         << imbalance[0] << ", " << imbalance[1] << "; at 1600 steps " << imbalance[2] << ", " << imbalance[3]);
      for (unsigned int k = 0; k < 2; ++k)
      {
        BOOST_TEST(imbalance[k] < 2e-3);
        BOOST_TEST(imbalance[2 + k] < imbalance[k] / 3); // first order: a quarter
      }
    }
}

// Tests of the FE modal models against references derived here independently: the Rayleigh-Lamb
// antisymmetric branch of a free elastic strip, rigid-body and foundation modes, the torsional
// Bessel modes of a clamped annulus, 2p convergence of eigenvalues, M-orthogonality of the pair,
// monotonicity of f(alpha), and clear errors from the eigensolver.
#define BOOST_TEST_MODULE fem_modal
#include "../support/parallel_fixture.hpp"
#include "../support/rayleigh_lamb.hpp"

#include <boost/test/unit_test.hpp>

#include <usm/fem/mesh_cache.hpp>
#include <usm/fem/modal.hpp>
#include <usm/convergence.hpp>
#include <usm/results.hpp>
#include <usm/scene.hpp>

#include <boost/math/special_functions/bessel.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>

using namespace usm::fem;
using Partner = PeriodicCellProblem::Partner;

namespace
{
using usm::test::first_root;

/// omega^2 of the Rayleigh-Lamb A0 root (tests/support/rayleigh_lamb.hpp), the eigenvalue the cell solves for.
double rayleigh_lamb_a0(const double lambda, const double mu, const double rho, const double h, const double k)
{
  const double w = usm::test::rayleigh_lamb_a0_omega(lambda, mu, rho, h, k);
  return w * w;
}

PeriodicCellProblem free_strip(const double E, const double nu, const bool plane_stress)
{
  PeriodicCellProblem p;
  p.wavelength_m         = 0.0234;
  p.stator_height_m      = 0.00654;
  p.stator               = {E, nu, 8800, 0.02};
  p.plane_stress         = plane_stress;
  p.degree               = 2;
  p.cells_per_wavelength = 32;
  p.stator_cells         = 6;
  p.solver.tolerance     = 1e-12;
  return p;
}

std::pair<double, double> lame_2d(const double E, const double nu, const bool plane_stress)
{
  const double mu = E / (2 * (1 + nu));
  const double lambda = plane_stress ? E * nu / (1 - nu * nu) : E * nu / ((1 + nu) * (1 - 2 * nu));
  return {lambda, mu};
}

double torsion_omega2(const double ri, const double ra, const double E, const double nu, const double rho)
{
  // u_theta = A J1(kr) + B Y1(kr); clamped at ri, tau_rtheta ~ d/dr(u/r) = -k J2 = 0 at ra.
  using boost::math::cyl_bessel_j;
  using boost::math::cyl_neumann;
  auto D = [&](const double kappa) {
    return cyl_bessel_j(1, kappa * ri) * cyl_neumann(2, kappa * ra) -
           cyl_neumann(1, kappa * ri) * cyl_bessel_j(2, kappa * ra);
  };
  const double kappa = first_root(D, 0.05 / (ra - ri), 10.0 / (ra - ri));
  return kappa * kappa * E / (2 * (1 + nu) * rho);
}

AxisymmetricProblem torsion_annulus(const unsigned int degree)
{
  AxisymmetricProblem p;
  p.inner_radius_m    = 0.01;
  p.outer_radius_m    = 0.03;
  p.height_m          = 0.004;
  p.youngs_modulus_pa = 1.1e11;
  p.poisson_ratio     = 0.34;
  p.density_kg_m3     = 8800;
  p.harmonic          = 0;
  p.contact_width_m   = 0.0;
  p.degree            = degree;
  p.radial_cells      = 3;
  p.strip_cells       = 1;
  p.height_cells      = 1;
  p.solver            = {10, std::numeric_limits<double>::quiet_NaN(), 1e-12, 500};
  return p;
}

/// The lowest mode that is (almost) pure U_theta.
double lowest_torsional(const AxisymmetricResult &r)
{
  for (unsigned int i = 0; i < r.modes.size(); ++i)
    if (r.component_shares[i][1] > 0.999)
      return r.modes[i].omega2;
  throw std::runtime_error("no torsional mode among the computed eigenpairs");
}

usm::Scene reference_scene()
{
  return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
}
} // namespace

using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

BOOST_AUTO_TEST_CASE(rayleigh_lamb_root_has_the_bernoulli_euler_thin_limit)
{
  // Test of the test: at k h = 0.02 the A0 root approaches D k^4 / (rho h), D = E' h^3 / 12.
  const double E = 1e11, nu = 0.3, rho = 8000, k = 2 * M_PI / 0.1, h = 0.02 / k;
  const auto [lambda, mu] = lame_2d(E, nu, false);
  const double be = E / (1 - nu * nu) * h * h * std::pow(k, 4) / (12 * rho);
  BOOST_TEST(rayleigh_lamb_a0(lambda, mu, rho, h, k) / be == 1.0, boost::test_tools::tolerance(1e-3));
}

BOOST_AUTO_TEST_CASE(free_strip_matches_rayleigh_lamb_a0)
{
  for (const bool plane_stress : {false, true})
  {
    const double E = 0.3 * 1.1e11, nu = 0.34;
    const PeriodicCellProblem p = free_strip(E, nu, plane_stress);
    const PeriodicCellResult  r = solve_periodic_cell(p);
    const auto [lambda, mu] = lame_2d(E, nu, plane_stress);
    const double exact = rayleigh_lamb_a0(lambda, mu, p.stator.density_kg_m3, p.stator_height_m, 2 * M_PI / p.wavelength_m);
    BOOST_TEST_MESSAGE("plane " << (plane_stress ? "stress" : "strain") << ": FE "
                                << r.frequency_symmetric_hz() << " Hz, Rayleigh-Lamb "
                                << std::sqrt(exact) / (2 * M_PI) << " Hz");
    // 32 x 6 cells of degree 2: about 7e-5 (the convergence test below takes the error to zero)
    BOOST_TEST(r.modes[r.symmetric].omega2 / exact == 1.0, boost::test_tools::tolerance(1.5e-4));
    BOOST_TEST(r.modes[r.antisymmetric].omega2 / exact == 1.0, boost::test_tools::tolerance(1.5e-4));
    // the continuum is far softer than the beam at k h = 1.76 (shear and rotary inertia)
    BOOST_TEST(r.modes[r.symmetric].omega2 < 0.8 * r.beam_estimate_omega2);
  }
}

// A thick strip (k h = 2.64: the reference stator on the annular scene's mean-radius wavelength,
// the radial variation's planar row): the Bernoulli-Euler shift is 3 times the bending branch's
// omega^2 and the eigenpairs nearest it held no bending pair on some meshes. The cell then solves
// again about the Timoshenko beam's omega^2; the pair found is the Rayleigh-Lamb A0 root.
BOOST_AUTO_TEST_CASE(thick_strip_finds_its_bending_pair)
{
  int retried = 0;
  for (const int cells : {16, 32, 64})
  {
    const double E = 1.1e11, nu = 0.34;
    PeriodicCellProblem p  = free_strip(E, nu, true);
    p.wavelength_m         = 2 * M_PI * 0.0272 / 11;
    p.cells_per_wavelength = cells;
    p.stator_cells         = cells / 4;
    const PeriodicCellResult r = solve_periodic_cell(p);
    const auto [lambda, mu]    = lame_2d(E, nu, true);
    const double exact = rayleigh_lamb_a0(lambda, mu, p.stator.density_kg_m3, p.stator_height_m, 2 * M_PI / p.wavelength_m);
    BOOST_TEST_MESSAGE(cells << " cells: FE " << r.frequency_symmetric_hz() << " Hz, Rayleigh-Lamb " << std::sqrt(exact) / (2 * M_PI)
                             << " Hz, beam " << std::sqrt(r.beam_estimate_omega2) / (2 * M_PI) << " Hz, shift "
                             << std::sqrt(r.target_omega2) / (2 * M_PI) << " Hz");
    BOOST_TEST_CONTEXT(cells << " x " << cells / 4)
    {
      BOOST_TEST(r.modes[r.symmetric].omega2 / exact == 1.0, boost::test_tools::tolerance(2e-3));
      BOOST_TEST(r.modes[r.antisymmetric].omega2 / exact == 1.0, boost::test_tools::tolerance(2e-3));
      BOOST_TEST(exact < 0.4 * r.beam_estimate_omega2); // the beam's shift is far off
      // the shift used: the beam's, or, where it found no pair, the Timoshenko beam's (1.6 % below the root)
      if (r.target_omega2 != r.beam_estimate_omega2)
      {
        ++retried;
        BOOST_TEST(r.target_omega2 / exact == 1.0, boost::test_tools::tolerance(0.05));
      }
    }
  }
  BOOST_TEST(retried > 0); // measured: the beam's shift finds no pair on 16 x 4 and 32 x 8
}

BOOST_AUTO_TEST_CASE(eigenvalues_converge_at_rate_2p)
{
  const double E = 0.3 * 1.1e11, nu = 0.34;
  for (const unsigned int degree : {1u, 2u})
  {
    PeriodicCellProblem p = free_strip(E, nu, false);
    p.degree               = degree;
    p.cells_per_wavelength = degree == 1 ? 8 : 4;
    p.stator_cells         = degree == 1 ? 2 : 1;
    const auto [lambda, mu] = lame_2d(E, nu, false);
    const double exact = rayleigh_lamb_a0(lambda, mu, p.stator.density_kg_m3, p.stator_height_m, 2 * M_PI / p.wavelength_m);
    std::vector<double> errors;
    const unsigned int first = degree == 1 ? 2 : 0, last = degree == 1 ? 4 : 2;
    for (unsigned int ref = first; ref <= last; ++ref)
    {
      p.refinements = ref;
      const PeriodicCellResult r = solve_periodic_cell(p);
      errors.push_back(r.modes[r.symmetric].omega2 / exact - 1);
      BOOST_TEST(errors.back() > 0); // conforming Galerkin: upper bounds
    }
    for (std::size_t i = 1; i < errors.size(); ++i)
    {
      const double rate = std::log2(errors[i - 1] / errors[i]);
      BOOST_TEST_MESSAGE("p = " << degree << ": error " << errors[i - 1] << " -> " << errors[i] << ", rate " << rate);
      if (i + 1 == errors.size())
        BOOST_TEST(std::abs(rate - 2.0 * degree) < 0.25);
    }
  }
}

BOOST_AUTO_TEST_CASE(gmsh_progression_gives_the_whole_height_ratio)
{
  BOOST_TEST(progression_for_ratio(0.25, 3) == 0.5, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(progression_for_ratio(std::pow(0.85, 15), 16) == 0.85, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(progression_for_ratio(0.1, 1) == 1.0);
  BOOST_CHECK_THROW(progression_for_ratio(0.0, 4), std::invalid_argument);
  BOOST_CHECK_THROW(progression_for_ratio(0.5, 0), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(graded_stator_refined_in_every_direction_converges_to_rayleigh_lamb)
{
  // The error estimates' families double every cell count of a graded mesh. With the grading a
  // ratio of the whole height (the reference scene's top/bottom 0.85^15) every cell shrinks and
  // the frequency converges like h^2p to the exact A0 root; each family's Richardson limit with its
  // error bar holds the exact value. A per-cell progression (0.85 whatever the count, as the
  // periodic cell had it) leaves the bottom cells almost as large: the contrast below shows the
  // family stalling, which is what made the FE frequency estimates miss.
  const double E = 0.3 * 1.1e11, nu = 0.34;
  const auto [lambda, mu] = lame_2d(E, nu, false);
  const PeriodicCellProblem base = free_strip(E, nu, false);
  const double exact =
    rayleigh_lamb_a0(lambda, mu, base.stator.density_kg_m3, base.stator_height_m, 2 * M_PI / base.wavelength_m);
  const double ratio = std::pow(0.85, 15);
  for (const unsigned int degree : {2u, 3u})
  {
    std::vector<double> fixed_ratio, per_cell;
    for (const unsigned int level : {0u, 1u, 2u})
    {
      PeriodicCellProblem p  = base;
      p.degree               = degree;
      p.cells_per_wavelength = 16u << level;
      p.stator_cells         = 8u << level;
      p.stator_cell_ratio    = ratio;
      const auto omega2 = [](const PeriodicCellResult &r) { return r.modes[r.symmetric].omega2; };
      fixed_ratio.push_back(omega2(solve_periodic_cell(p)));
      p.stator_cell_ratio = std::pow(0.85, p.stator_cells - 1.0);
      per_cell.push_back(omega2(solve_periodic_cell(p)));
    }
    const double rate = std::log2((fixed_ratio[1] - exact) / (fixed_ratio[2] - exact));
    const double rate_per_cell = std::log2((per_cell[1] - exact) / (per_cell[2] - exact));
    const usm::ConvergenceEstimate e = usm::estimate_discretisation_error(
      fixed_ratio, 2.0, usm::fe_estimate_settings(usm::FeQuantity::eigenvalue, degree));
    BOOST_TEST_MESSAGE("p = " << degree << ": errors (ratio held) " << fixed_ratio[0] / exact - 1 << ", "
                              << fixed_ratio[1] / exact - 1 << ", " << fixed_ratio[2] / exact - 1 << " rate " << rate
                              << "; (0.85 per cell) " << per_cell[2] / exact - 1 << " rate " << rate_per_cell
                              << "; Richardson " << e.extrapolated / exact - 1 << " bar " << e.error.back() / exact);
    BOOST_TEST(rate > 2.0 * degree - 0.5);
    BOOST_TEST(rate_per_cell < rate - 1.0);
    BOOST_TEST(std::abs(fixed_ratio.back() - exact) <= e.error.back());
  }
}

BOOST_AUTO_TEST_CASE(graded_annulus_refined_in_every_direction_converges_to_bessel)
{
  // The same for the axisymmetric mesh's inner block (radial_cell_ratio, the reference scene's
  // 0.9^39): the torsional mode of the clamped annulus on a graded family of 8, 16, 32 radial cells.
  const double exact = torsion_omega2(0.01, 0.03, 1.1e11, 0.34, 8800);
  std::vector<double> errors;
  for (const unsigned int level : {0u, 1u, 2u})
  {
    AxisymmetricProblem p = torsion_annulus(2);
    p.radial_cells        = 8u << level;
    p.strip_cells         = 1u << level;
    p.height_cells        = 1u << level;
    p.radial_cell_ratio   = std::pow(0.9, 39);
    errors.push_back(lowest_torsional(solve_axisymmetric(p)) / exact - 1);
    BOOST_TEST(errors.back() > 0);
  }
  const double rate = std::log2(errors[1] / errors[2]);
  BOOST_TEST_MESSAGE("graded torsion p = 2: errors " << errors[0] << ", " << errors[1] << ", " << errors[2] << ", rate " << rate);
  BOOST_TEST(rate > 3.5);
}

BOOST_AUTO_TEST_CASE(operational_pair_is_m_orthogonal_and_degenerate)
{
  const usm::Scene scene = reference_scene();
  for (const Partner partner : {Partner::none, Partner::rigid, Partner::flexible})
  {
    const PeriodicCellResult r = solve_periodic_cell(periodic_cell_problem(scene, partner));
    BOOST_TEST(r.symmetric != r.antisymmetric);
    BOOST_TEST(r.m_orthogonality < 1e-8);
    BOOST_TEST(std::abs(r.frequency_symmetric_hz() / r.frequency_antisymmetric_hz() - 1) < 1e-9);
    BOOST_TEST(r.modes[r.symmetric].residual < 1e-8);
    BOOST_TEST(r.modes[r.antisymmetric].residual < 1e-8);
    BOOST_TEST(r.modes[r.symmetric].bending_score > 0.8);
  }
}

BOOST_AUTO_TEST_CASE(foundation_springs_give_the_exact_thickness_mode)
{
  // A mode uniform in x with u_x = 0 is 1D: C u'' + rho omega^2 u = 0 through the height,
  // C = E / (1 - nu^2) (plane stress), with springs per unit area kappa = k / b at the bottom
  // (k_s, eq. 24) and, for the point layer, at the top (k_z over the whole wavelength). With
  // u = A cos(beta s) + B sin(beta s), s = z - z_bottom: C beta B = kappa_b A and
  // -C u'(h) = kappa_t u(h) give the root of
  // g(beta) = -C beta sin(beta h) + (kappa_b + kappa_t) cos(beta h) + kappa_b kappa_t sin(beta h) / (C beta).
  const usm::Scene scene = reference_scene();
  const auto &s = scene.motor.stator;
  const double C = s.effective_modulus_pa() / (1 - s.poisson_ratio * s.poisson_ratio), h = s.height_m;
  PeriodicCellProblem p = periodic_cell_problem(scene, Partner::none);
  BOOST_REQUIRE(p.plane_stress);
  for (const bool with_point_layer : {false, true})
  {
    const double kappa_b = s.foundation_n_m2 / s.width_m;
    double kappa_t = 0;
    if (with_point_layer)
    {
      p.partner     = Partner::rigid;
      p.layer_model = PeriodicCellProblem::LayerModel::foundation;
      kappa_t       = p.layer_normal_stiffness_n_m2 / s.width_m;
    }
    auto g = [&](const double beta) {
      return -C * beta * std::sin(beta * h) + (kappa_b + kappa_t) * std::cos(beta * h) +
             kappa_b * kappa_t * std::sin(beta * h) / (C * beta);
    };
    const double beta  = first_root(g, 1e-6 / h, 3.0 / h);
    const double exact = beta * beta * C / s.density_kg_m3;
    p.solver.n_eigenpairs  = 8; // enough to hold the bending pair as well
    p.solver.target_omega2 = 0.9 * exact;
    const PeriodicCellResult r = solve_periodic_cell(p);
    double nearest = r.modes[0].omega2;
    for (const auto &m : r.modes)
      if (std::abs(m.omega2 - exact) < std::abs(nearest - exact))
        nearest = m.omega2;
    BOOST_TEST_MESSAGE("thickness mode " << std::sqrt(nearest) / (2 * M_PI) << " Hz, exact "
                                         << std::sqrt(exact) / (2 * M_PI) << " Hz, rigid-body estimate "
                                         << std::sqrt((kappa_b + kappa_t) / (s.density_kg_m3 * h)) / (2 * M_PI));
    BOOST_TEST(nearest / exact == 1.0, boost::test_tools::tolerance(1e-7));
  }
}

BOOST_AUTO_TEST_CASE(point_layer_between_stator_and_flexible_rotor_gives_the_exact_thickness_mode)
{
  // Uniform in x, u_x = 0: two 1D bars (stator, rotor) through their heights, u = A cos(beta s) +
  // B sin(beta s), beta = omega / c, c^2 = C / rho, C = E / (1 - nu^2), joined by the point layer
  // k_z per unit length, on k_s (stator bottom) and k_r (rotor top). Stationarity of
  // sum b C u'^2 / 2 + k_z [u_s(h_s) - u_r(0)]^2 / 2 + k_s u_s(0)^2 / 2 + k_r u_r(h_r)^2 / 2 gives
  //   -b_s C_s u_s'(0) + k_s u_s(0) = 0,      b_s C_s u_s'(h_s) + k_z [u_s(h_s) - u_r(0)] = 0,
  //   -b_r C_r u_r'(0) - k_z [u_s(h_s) - u_r(0)] = 0,   b_r C_r u_r'(h_r) + k_r u_r(h_r) = 0.
  const usm::Scene scene = reference_scene();
  PeriodicCellProblem p = periodic_cell_problem(scene, Partner::flexible);
  p.layer_model = PeriodicCellProblem::LayerModel::foundation;
  BOOST_REQUIRE(p.plane_stress);
  const BodyMaterial &ms = p.stator, &mr = p.rotor;
  const double Cs = ms.youngs_modulus_pa / (1 - ms.poisson_ratio * ms.poisson_ratio);
  const double Cr = mr.youngs_modulus_pa / (1 - mr.poisson_ratio * mr.poisson_ratio);
  const double hs = p.stator_height_m, hr = p.rotor_height_m, kz = p.layer_normal_stiffness_n_m2;
  const double ks = p.stator_foundation_n_m2, kr = p.rotor_foundation_n_m2;
  auto det = [&](const double omega) {
    const double bs = omega / std::sqrt(Cs / ms.density_kg_m3), br = omega / std::sqrt(Cr / mr.density_kg_m3);
    const double Ss = ms.width_m * Cs * bs, Sr = mr.width_m * Cr * br; // b C beta
    // unknowns A_s, B_s, A_r, B_r
    double a[4][4] = {
      {ks, -Ss, 0, 0},
      {-Ss * std::sin(bs * hs) + kz * std::cos(bs * hs), Ss * std::cos(bs * hs) + kz * std::sin(bs * hs), -kz, 0},
      {-kz * std::cos(bs * hs), -kz * std::sin(bs * hs), kz, -Sr},
      {0, 0, -Sr * std::sin(br * hr) + kr * std::cos(br * hr), Sr * std::cos(br * hr) + kr * std::sin(br * hr)}};
    double d = 1; // Gaussian elimination with partial pivoting
    for (int c = 0; c < 4; ++c)
    {
      int piv = c;
      for (int r = c + 1; r < 4; ++r)
        if (std::abs(a[r][c]) > std::abs(a[piv][c]))
          piv = r;
      if (piv != c)
      {
        std::swap(a[piv], a[c]);
        d = -d;
      }
      d *= a[c][c];
      for (int r = c + 1; r < 4; ++r)
        for (int k = 3; k >= c; --k)
          a[r][k] -= a[r][c] / a[c][c] * a[c][k];
    }
    return d;
  };
  // the rigid-body (lowest) root lies well below the first thickness resonance of either bar
  const double omega = first_root(det, 1.0, 0.5 * M_PI * std::sqrt(Cr / mr.density_kg_m3) / hr, 20000);
  const double exact = omega * omega;
  p.solver.target_omega2 = 0.9 * exact;
  const PeriodicCellResult r = solve_periodic_cell(p);
  double nearest = r.modes[0].omega2;
  for (const auto &m : r.modes)
    if (std::abs(m.omega2 - exact) < std::abs(nearest - exact))
      nearest = m.omega2;
  BOOST_TEST_MESSAGE("stator-layer-rotor thickness mode " << std::sqrt(nearest) / (2 * M_PI) << " Hz, exact "
                                                          << omega / (2 * M_PI) << " Hz");
  BOOST_TEST(nearest / exact == 1.0, boost::test_tools::tolerance(1e-7));
}

BOOST_AUTO_TEST_CASE(contact_raises_the_frequency_monotonically_in_alpha)
{
  // Bonding more nodes restricts the trial space, more springs add stiffness: by the min-max
  // principle (within the symmetric class) f(alpha) cannot decrease.
  const usm::Scene scene = reference_scene();
  for (const auto model : {PeriodicCellProblem::LayerModel::continuum, PeriodicCellProblem::LayerModel::foundation})
  {
    PeriodicCellProblem p = periodic_cell_problem(scene, Partner::rigid);
    p.layer_model = model;
    p.cells_per_wavelength = 16;
    double previous = 0;
    for (const double alpha : {0.0, 0.125, 0.25, 0.5, 0.75, 1.0})
    {
      p.alpha = alpha;
      const double f = solve_periodic_cell(p).frequency_symmetric_hz();
      BOOST_TEST(f >= previous * (1 - 1e-10));
      previous = f;
    }
  }
  const double f_free = solve_periodic_cell(periodic_cell_problem(scene, Partner::none)).frequency_symmetric_hz();
  PeriodicCellProblem zero = periodic_cell_problem(scene, Partner::rigid);
  zero.alpha = 0;
  BOOST_TEST(solve_periodic_cell(zero).frequency_symmetric_hz() / f_free == 1.0, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(axisymmetric_torsion_matches_bessel_and_converges)
{
  const double exact = torsion_omega2(0.01, 0.03, 1.1e11, 0.34, 8800);
  for (const unsigned int degree : {1u, 2u})
  {
    std::vector<double> errors;
    for (unsigned int ref = 1; ref <= 3; ++ref)
    {
      AxisymmetricProblem p = torsion_annulus(degree);
      p.refinements = ref;
      errors.push_back(lowest_torsional(solve_axisymmetric(p)) / exact - 1);
      BOOST_TEST(errors.back() > 0);
    }
    const double rate = std::log2(errors[1] / errors[2]);
    BOOST_TEST_MESSAGE("torsion p = " << degree << ": errors " << errors[0] << ", " << errors[1] << ", "
                                      << errors[2] << ", rate " << rate);
    BOOST_TEST(std::abs(rate - 2.0 * degree) < 0.3);
    BOOST_TEST(errors.back() < (degree == 1 ? 1e-3 : 1e-6));
  }
}

BOOST_AUTO_TEST_CASE(axisymmetric_rigid_body_modes_of_harmonic_one)
{
  // Free annulus, n = 1: translation (U_r, U_t, U_z) = (1, -1, 0) and rotation about a diameter
  // (z, -z, -r) are strain free, so exactly two zero eigenvalues; n = 2 has none.
  AxisymmetricProblem p = torsion_annulus(2);
  p.clamp_inner = false;
  p.radial_cells = 8;
  p.height_cells = 2;
  for (const unsigned int n : {1u, 2u})
  {
    p.harmonic = n;
    const AxisymmetricResult r = solve_axisymmetric(p);
    const double scale = r.modes.back().omega2;
    BOOST_TEST_MESSAGE("n = " << n << ": omega^2 = " << r.modes[0].omega2 << ", " << r.modes[1].omega2 << ", "
                              << r.modes[2].omega2);
    if (n == 1)
    {
      BOOST_TEST(std::abs(r.modes[0].omega2) < 1e-9 * scale);
      BOOST_TEST(std::abs(r.modes[1].omega2) < 1e-9 * scale);
      BOOST_TEST(r.modes[2].omega2 > 1e-4 * scale);
    }
    else
      BOOST_TEST(r.modes[0].omega2 > 1e-4 * scale);
  }
}

BOOST_AUTO_TEST_CASE(tooth_ring_without_hoop_stiffness_softens_the_stator)
{
  // Same total height: a taller ring of hoop-free teeth leaves a thinner base plate, and removing
  // the hoop stiffness of the teeth (the only difference from a solid ring of the same
  // material) cannot stiffen the section: the frequency falls with the tooth height.
  AxisymmetricProblem p = axisymmetric_problem(reference_scene());
  p.radial_cells = 16; // fixed mesh: independent of the scene's resolution
  p.strip_cells  = 4;
  p.height_cells = 4;
  double previous = solve_axisymmetric(p).frequency_hz();
  for (const double fraction : {0.2, 0.4, 0.6})
  {
    p.tooth_height_m = fraction * p.height_m;
    const AxisymmetricResult r = solve_axisymmetric(p);
    BOOST_TEST(r.frequency_hz() < previous);
    BOOST_TEST(r.modes[r.operational].residual < 1e-6);
    previous = r.frequency_hz();
  }
  p.tooth_fill = 0;
  BOOST_CHECK_THROW(solve_axisymmetric(p), std::exception);
}

BOOST_AUTO_TEST_CASE(eigensolver_failures_are_clear_errors)
{
  PeriodicCellProblem p = free_strip(3.3e10, 0.34, true);
  p.cells_per_wavelength = 8;
  p.stator_cells = 2;
  p.solver.max_iterations = 1;
  p.solver.tolerance = 1e-300;
  p.solver.n_eigenpairs = 6;
  auto mentions_slepc = [](const EigenSolverError &e) {
    return std::string(e.what()).find("SLEPc Krylov-Schur") != std::string::npos;
  };
  BOOST_CHECK_EXCEPTION(solve_periodic_cell(p), EigenSolverError, mentions_slepc);
  p.solver = EigenSolverSettings{};
  p.solver.n_eigenpairs = 100000;
  BOOST_CHECK_THROW(solve_periodic_cell(p), EigenSolverError);
}

BOOST_AUTO_TEST_CASE(mesh_cache_reuses_meshes_by_parameters)
{
  const std::string a = generate_mesh("periodic_cell.geo", {{"nx", 6}, {"ns", 2}});
  const std::string b = generate_mesh("periodic_cell.geo", {{"nx", 6}, {"ns", 2}});
  const std::string c = generate_mesh("periodic_cell.geo", {{"nx", 7}, {"ns", 2}});
  BOOST_TEST(a == b);
  BOOST_TEST(a != c);
  BOOST_TEST(std::filesystem::exists(a));
  BOOST_CHECK_THROW(generate_mesh("no_such_mesh.geo", {}), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(modal_study_of_the_reference_scene)
{
  // as the scene is, and with the point layer on a coarser mesh
  for (const bool point_layer : {false, true})
  {
    const usm::Scene scene =
      point_layer ? usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                                    {{"models.fem.degree", "2"}, {"models.fem.cells_per_wavelength", "32"},
                                     {"models.fem.plane_condition", "stress"}, {"models.fem.layer_model", "foundation"}})
                  : reference_scene();
    const std::string out = (std::filesystem::temp_directory_path() / "usm_test_fem_modal").string();
    std::filesystem::remove_all(out);
    const nlohmann::json m = run_modal_study(scene, out);
    BOOST_TEST_MESSAGE(m.dump(1));

    const double f_free = m.at("f_free_hz"), f_full = m.at("f_full_contact_hz");
    BOOST_TEST(f_full > f_free);
    BOOST_TEST(double(m.at("f_full_contact_rigid_hz")) > double(m.at("f_full_contact_flexible_hz")));
    BOOST_TEST(double(m.at("f_full_contact_flexible_hz")) > f_free);
    BOOST_TEST(m.at("f_alpha").size() >= 9u);
    BOOST_TEST(double(m.at("f_alpha").front().at("frequency_hz")) / f_free == 1.0, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(double(m.at("f_alpha").back().at("frequency_hz")) / f_full == 1.0, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(double(m.at("radial_profile_ratio")) >= 1.0);
    BOOST_TEST(!m.contains("calibrated_modulus_factor")); // modulus_calibration "none"
    // issue 11: one dispersion row per harmonic of the reduced model, the flagged list consistent
    const nlohmann::json &dispersion = m.at("dispersion");
    BOOST_TEST(dispersion.at("harmonics").size() == std::size_t(scene.reduced->harmonics));
    BOOST_TEST(int(dispersion.at("harmonics_requested")) == scene.reduced->harmonics);
    std::size_t n_flagged = 0;
    for (const auto &h : dispersion.at("harmonics"))
      n_flagged += h.at("flagged").get<bool>() ? 1 : 0;
    BOOST_TEST(dispersion.at("flagged").size() == n_flagged);
    BOOST_TEST(double(dispersion.at("wall_time_s")) < double(m.at("wall_time_s")));

    // The equivalent modulus factor puts the Bernoulli-Euler beam on the axisymmetric frequency.
    const auto &s = scene.motor.stator;
    const double k = 2 * M_PI / scene.motor.wavelength_m, factor = m.at("modulus_factor_equivalent");
    const double omega2 = (factor * s.youngs_modulus_pa * s.width_m * std::pow(s.height_m, 3) / 12 * std::pow(k, 4) +
                           s.foundation_n_m2) / (s.density_kg_m3 * s.width_m * s.height_m);
    BOOST_TEST(std::sqrt(omega2) / (2 * M_PI) / double(m.at("f_axisymmetric_hz")) == 1.0,
               boost::test_tools::tolerance(1e-12));

    for (const char *file : {"f_alpha.csv", "radial_profile.csv", "mode_free.vtu", "mode_full_contact_rigid.vtu",
                             "mode_full_contact_flexible.vtu", "mode_axisymmetric.vtu"})
      BOOST_TEST(std::filesystem::exists(std::filesystem::path(out) / file), file);
    std::ifstream csv(std::filesystem::path(out) / "f_alpha.csv");
    std::string header;
    std::getline(csv, header);
    BOOST_TEST(header.rfind("alpha,frequency_hz,", 0) == 0u);
    std::filesystem::remove_all(out);
  }
}

BOOST_AUTO_TEST_CASE(modulus_calibration_reproduces_the_target_free_frequency)
{
  const usm::Scene scene = reference_scene();
  BOOST_TEST(scene.fem->modulus_calibration == "none"); // the default
  BOOST_TEST(usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                             {{"models.fem.modulus_calibration", "free_frequency"}})
               .fem->modulus_calibration == "free_frequency");
  BOOST_CHECK_THROW(usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                                    {{"models.fem.modulus_calibration", "beam"}}),
                    usm::SceneError);

  // The target of "free_frequency": the Bernoulli-Euler beam on its foundation, written out here.
  const auto &s = scene.motor.stator;
  const double k = 2 * M_PI / scene.motor.wavelength_m;
  const double beam_omega2 = (s.modulus_factor * s.youngs_modulus_pa * s.width_m * std::pow(s.height_m, 3) / 12 *
                                std::pow(k, 4) + s.foundation_n_m2) / (s.density_kg_m3 * s.width_m * s.height_m);
  const double beam_hz = beam_free_frequency_hz(scene);
  BOOST_TEST(beam_hz / (std::sqrt(beam_omega2) / (2 * M_PI)) == 1.0, boost::test_tools::tolerance(1e-12));
  // ... which is also beam_modulus_factor's inverse
  BOOST_TEST(beam_modulus_factor(scene, 2 * M_PI * beam_hz) / s.modulus_factor == 1.0,
             boost::test_tools::tolerance(1e-12));
  BOOST_CHECK_THROW(calibrate_modulus_factor(scene, 10.0), std::runtime_error); // below the foundation's

  // The comparison scene that asks for it: the reference motor with a short list of studies (the
  // resonance study puts the calibrated FE trace into the paper's window, 38-52 kHz; the error
  // estimates give its like-for-like jump a bar; the slender limit at a fixed beam finds the
  // cause of the FE-reduced differences there).
  const usm::Scene shipped = usm::load_scene(std::string(USM_SCENE_DIR) + "/calibrated.json");
  BOOST_TEST(shipped.fem->modulus_calibration == "free_frequency");
  BOOST_TEST(shipped.motor.stator.modulus_factor == s.modulus_factor);
  BOOST_TEST(shipped.studies.names() ==
               std::vector<std::string>({"normal_contact", "reference_state", "speed_force", "resonance", "modal", "error_estimates", "slenderness"}),
             boost::test_tools::per_element());

  // The scene's own mesh (the modal study's); a calibration takes ~5 cell solves.
  for (const double target : {beam_hz, 35e3})
  {
    ModulusCalibration c{};
    const usm::Scene calibrated = with_calibrated_modulus(scene, target, &c);
    BOOST_TEST(calibrated.motor.stator.modulus_factor == c.factor);
    BOOST_TEST(calibrated.fem->modulus_calibration == "none");
    BOOST_TEST(c.iterations == int(c.history.size()));
    BOOST_TEST(c.iterations <= 8);
    BOOST_TEST(c.history.front()[0] == s.modulus_factor);
    // An independent solve of the returned scene, shifted off the beam estimate the iteration used.
    PeriodicCellProblem q = periodic_cell_problem(calibrated, Partner::none);
    q.solver.target_omega2 = 0.9 * std::pow(2 * M_PI * target, 2);
    const double f = solve_periodic_cell(q).frequency_symmetric_hz();
    std::cout << "modulus calibration to " << target << " Hz: factor " << c.factor << " (scene "
              << s.modulus_factor << ", cell at it " << c.history.front()[1] << " Hz), independent solve "
              << f << " Hz, " << c.iterations << " cell solves\n";
    BOOST_TEST(f / target == 1.0, boost::test_tools::tolerance(1e-4));
    BOOST_TEST(c.achieved_hz / target == 1.0, boost::test_tools::tolerance(1e-6));
  }
}

BOOST_AUTO_TEST_CASE(modal_study_runs_with_the_calibrated_modulus)
{
  // A coarse mesh (32 cells per wavelength) keeps the whole study short; the calibration uses
  // whatever mesh the study uses, so the check does not depend on it.
  const std::vector<usm::Override> coarse = {{"models.fem.cells_per_wavelength", "32"}};
  const usm::Scene scene = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json", coarse);
  std::vector<usm::Override> calibrated = coarse;
  calibrated.push_back({"models.fem.modulus_calibration", "free_frequency"});
  const usm::Scene scene_calibrated = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json", calibrated);
  const std::string out = (std::filesystem::temp_directory_path() / "usm_test_fem_modal_calibrated").string();
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const nlohmann::json m = run_modal_study(scene_calibrated, out, false);
  std::filesystem::remove_all(out);

  const double target = m.at("calibration_target_hz"), factor = m.at("calibrated_modulus_factor");
  std::cout << "modal study, 32 cells: calibrated modulus factor " << factor << ", target " << target
            << " Hz, f_free " << double(m.at("f_free_hz")) << " Hz, " << int(m.at("calibration_iterations"))
            << " cell solves\n";
  BOOST_TEST(target / beam_free_frequency_hz(scene) == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(double(m.at("calibration_achieved_hz")) / target == 1.0, boost::test_tools::tolerance(1e-6));
  // the study's own free solve (with its VTU output) is a further independent check
  BOOST_TEST(double(m.at("f_free_hz")) / target == 1.0, boost::test_tools::tolerance(1e-4));
  BOOST_TEST(int(m.at("calibration_iterations")) == int(m.at("calibration_history").size()));
  BOOST_TEST(double(m.at("calibration_history").front().at("modulus_factor")) == scene.motor.stator.modulus_factor);
  BOOST_TEST(factor > scene.motor.stator.modulus_factor); // the strip is softer than the beam
  // the axisymmetric stator has the material modulus: calibration leaves it alone
  BOOST_TEST(m.at("f_axisymmetric_hz").is_number());
  // dispersion: the strip at the calibrated factor, the beam (the reduced model's) at the scene's;
  // at n = 1 both branches then coincide up to the dispersion cell's mesh error
  const nlohmann::json &dispersion = m.at("dispersion");
  BOOST_TEST(double(dispersion.at("parameters").at("strip_modulus_factor")) == factor);
  BOOST_TEST(double(dispersion.at("parameters").at("beam_modulus_factor")) == scene.motor.stator.modulus_factor);
  const nlohmann::json &h1 = dispersion.at("harmonics").at(0);
  BOOST_TEST(double(h1.at("strip_branch_hz")) / double(h1.at("beam_branch_hz")) == 1.0, boost::test_tools::tolerance(1e-3));
}

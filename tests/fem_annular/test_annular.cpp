// Annular contact model (issue 14): the harmonic operators against the axisymmetric modal model,
// the axial force balance, the Coulomb bound, the all-slip torque and the power balance, on a
// coarse mesh of the reference scene (16 cells per wavelength, 4 through the height).
#define BOOST_TEST_MODULE annular
#include "../support/parallel_fixture.hpp"

#include <usm/fem/annular.hpp>

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
usm::Scene coarse_scene()
{
  return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                         {{"models.fem.cells_per_wavelength", "16"}, {"models.fem.stator_cells_through_height", "4"}});
}

const usm::fem::AnnularModel &model()
{
  static usm::fem::AnnularProblem p = [] {
    usm::fem::AnnularProblem q = usm::fem::annular_problem(coarse_scene());
    q.harmonics = 4;
    return q;
  }();
  static const usm::fem::AnnularModel m(p);
  return m;
}
} // namespace

BOOST_AUTO_TEST_CASE(harmonic_free_frequencies_equal_the_modal_model)
{
  // Each harmonic m of the contact model is the modal model's operator at order m n_w: the free
  // frequency nearest m Omega found by inverse iteration on the contact model's own factorisation
  // must be one of SLEPc's eigenvalues of solve_axisymmetric at that order on the same mesh.
  const auto &mdl = model();
  for (const auto &h : mdl.harmonics())
  {
    usm::fem::AxisymmetricProblem q = mdl.problem().stator;
    q.harmonic = h.order;
    q.solver.n_eigenpairs  = 4;
    q.solver.target_omega2 = std::pow(2 * M_PI * h.frequency_hz, 2);
    const usm::fem::AxisymmetricResult r = usm::fem::solve_axisymmetric(q);
    double nearest = std::numeric_limits<double>::max();
    for (const auto &mode : r.modes)
      if (std::abs(mode.frequency_hz - h.frequency_hz) < std::abs(nearest - h.frequency_hz))
        nearest = mode.frequency_hz;
    BOOST_TEST_MESSAGE("m = " << h.m << " order " << h.order << ": " << h.nearest_free_hz << " Hz vs modal " << nearest);
    BOOST_TEST(std::abs(h.nearest_free_hz / nearest - 1) < 1e-8);
    // the vector converges as the square root of the eigenvalue
    BOOST_TEST(h.eigen_residual < 1e-5);
  }
  // the lowest mode of order n_w: the modal model's operational (bending) frequency
  usm::fem::AxisymmetricProblem q = mdl.problem().stator;
  q.harmonic = mdl.problem().n_waves;
  const usm::fem::AxisymmetricResult r = usm::fem::solve_axisymmetric(q);
  BOOST_TEST(std::abs(mdl.harmonics()[1].lowest_free_hz / r.frequency_hz() - 1) < 1e-8);
  BOOST_TEST(std::abs(mdl.harmonics()[1].lowest_free_hz / r.modes[0].frequency_hz - 1) < 1e-8);
}

BOOST_AUTO_TEST_CASE(axial_force_balance_and_amplitude_to_solver_tolerance)
{
  const auto &mdl = model();
  for (const unsigned int M : {2u, 4u})
  {
    const usm::fem::AnnularNormalState s = mdl.solve_normal(M);
    BOOST_TEST(s.converged);
    BOOST_TEST(s.force_balance_relative < 1e-9);
    BOOST_TEST(s.amplitude_error_relative < 1e-9);
    // the axial force recomputed here from F_N(phi) by a fine trapezoidal rule (independent of the
    // projections): n_w int int F_N r dr dtheta~ = sum_j W_j int F_N dphi. F_N jumps to d dg/dt at
    // the zone entry (eqs. 40, 41), so the rule's error is first order in 1/N (6.6e-6 at N = 2e4):
    // N = 4e5 puts it below the 1e-6 asked of the solver
    double Fz = 0;
    const int N = 400000;
    for (unsigned int j = 0; j < mdl.station_radii().size(); ++j)
      for (int i = 0; i < N; ++i)
        Fz += mdl.station_weights()[j] * std::max(0.0, mdl.normal_force(s, j, -M_PI + 2 * M_PI * i / N)) * 2 * M_PI / N;
    BOOST_TEST(std::abs(Fz / mdl.problem().axial_force_n - 1) < 1e-6);
    // partial contact at every station: one zone each, not the whole period
    for (const auto &seg : s.segments)
    {
      BOOST_TEST(seg.size() == 1u);
      BOOST_TEST(seg[0][1] - seg[0][0] < 2 * M_PI);
    }
  }
}

BOOST_AUTO_TEST_CASE(coulomb_bound_everywhere_and_all_slip_torque)
{
  const auto &mdl = model();
  const usm::fem::AnnularNormalState s = mdl.solve_normal(4);
  const double wave = mdl.problem().omega / mdl.problem().n_waves;
  for (const double w : {-0.2 * wave, -40.0, -10.0, -2.0, 0.0, 2.0, 0.2 * wave})
  {
    const usm::fem::AnnularTangentialState t = mdl.solve_tangential(s, w);
    BOOST_TEST(t.coulomb_violation < 1e-12);
    BOOST_TEST(std::abs(t.torque_n_m) <= t.coulomb_torque_n_m * (1 + 1e-12));
  }
  // rotor driven at +-20 % of the wave's angular speed (v_r ~ 130 m/s against a surface speed
  // below 1 m/s): everything slips, against the rotor's motion, so
  // T = -+mu n_w int int F_N r^2 dr dtheta~ up to the surface speed's share of the slip direction
  for (const double sign : {-1.0, 1.0})
  {
    const usm::fem::AnnularTangentialState t = mdl.solve_tangential(s, sign * 0.2 * wave);
    BOOST_TEST(t.slip_fraction == 1.0);
    BOOST_TEST(std::abs(-sign * t.torque_n_m / t.coulomb_torque_n_m - 1) < 1e-3);
  }
  const usm::fem::AnnularTangentialState t = mdl.solve_tangential(s, 0.0);
  // the Coulomb torque is mu times the F_N moment from the normal solution's mean force
  double moment = 0;
  for (unsigned int j = 0; j < mdl.station_radii().size(); ++j)
    moment += mdl.station_weights()[j] * mdl.station_radii()[j] * 2 * M_PI * s.force[j][0];
  BOOST_TEST(std::abs(t.coulomb_torque_n_m / (mdl.problem().friction_coefficient * moment) - 1) < 1e-9);
}

BOOST_AUTO_TEST_CASE(power_balance_closes_and_improves_with_the_march)
{
  // input = dissipation + convected + output; what is left is backward Euler's own loss, O(dphi)
  usm::fem::AnnularProblem p = model().problem();
  const usm::fem::AnnularNormalState s = model().solve_normal(4);
  const usm::fem::AnnularTangentialState stall = model().solve_tangential(s, 0.0);
  // the surface drives the rotor against the wave: negative torque and speed (v_d < 0, eq. 8)
  BOOST_TEST(stall.torque_n_m < 0);
  BOOST_TEST(stall.slip_fraction > 0);
  const double w = -5.0;
  const usm::fem::AnnularTangentialState t = model().solve_tangential(s, w);
  BOOST_TEST_MESSAGE("power: input " << t.input_w << " W, output " << t.output_w << ", slip " << t.slip_dissipation_w
                     << ", normal " << t.normal_dissipation_w << ", tangential " << t.tangential_dissipation_w
                     << ", convected " << t.convected_w << ", imbalance " << t.balance_relative);
  BOOST_TEST(t.output_w > 0);
  BOOST_TEST(t.balance_relative < 1e-2);
  p.theta_steps *= 4;
  const usm::fem::AnnularModel fine(p);
  const usm::fem::AnnularTangentialState tf = fine.solve_tangential(fine.solve_normal(4), w);
  BOOST_TEST(tf.balance_relative < t.balance_relative / 2);
}

BOOST_AUTO_TEST_CASE(stall_torque_converges_in_the_harmonics)
{
  // Fourier truncation: successive changes of the stall torque shrink as M doubles (the contact
  // force has kinks at the zone ends, so the order is finite; the zone end itself is not monotone
  // from M = 1, only its change from M = 2 to 4 is bounded here)
  const auto &mdl = model();
  std::vector<double> torque, end;
  for (const unsigned int M : {1u, 2u, 4u})
  {
    const usm::fem::AnnularNormalState s = mdl.solve_normal(M);
    BOOST_TEST(s.converged);
    torque.push_back(mdl.solve_tangential(s, 0.0).torque_n_m);
    end.push_back(s.segments.back()[0][1]);
  }
  BOOST_TEST_MESSAGE("stall torque M = 1, 2, 4: " << torque[0] << ", " << torque[1] << ", " << torque[2]);
  BOOST_TEST(std::abs(torque[2] - torque[1]) < 0.5 * std::abs(torque[1] - torque[0]));
  BOOST_TEST(std::abs(end[2] - end[1]) < 0.02 * end[2]);
}

BOOST_AUTO_TEST_CASE(uniform_drive_copies_one_stations_wave_and_keeps_the_compliances)
{
  // Assumption 7's kinematic part: with_drive_of_station(j) puts station j's drive response at
  // every station. Under a small axial force (100 N instead of 900 N, so that the contact force's
  // share of the surface motion is small) every station's first harmonic then nearly equals the
  // target amplitude, while the model as computed varies across the strip.
  usm::fem::AnnularProblem p = usm::fem::annular_problem(coarse_scene());
  p.harmonics     = 2;
  p.axial_force_n = 100.0;
  const usm::fem::AnnularModel m(p);
  const auto uniform = m.with_drive_of_station(m.target_station());
  const auto as_is = m.solve_normal(2), flat = uniform->solve_normal(2);
  BOOST_TEST(as_is.converged);
  BOOST_TEST(flat.converged);
  const double target = p.target_amplitude_m;
  double lo = 1e9, hi = 0, spread = 0;
  for (unsigned int j = 0; j < m.station_radii().size(); ++j)
  {
    const double a = std::hypot(as_is.u_z[j][1], as_is.u_z[j][2]);
    lo = std::min(lo, a), hi = std::max(hi, a);
    spread = std::max(spread, std::abs(std::hypot(flat.u_z[j][1], flat.u_z[j][2]) / target - 1));
  }
  // measured on this mesh: hi / lo 1.082 as computed; the uniform drive's spread 1.8e-3 at 100 N
  // (8.1e-3 at 900 N, 4.3e-4 at 20 N: the contact force's share, linear in F_axial)
  BOOST_TEST(hi / lo > 1.05);              // the drive as computed varies across the strip
  BOOST_TEST(spread < 0.03 * (hi / lo - 1)); // the uniform drive does not
  // the same eigenstrain drives both (the target station's response is unchanged)
  BOOST_TEST(std::abs(std::hypot(flat.excitation_cos, flat.excitation_sin) /
                        std::hypot(as_is.excitation_cos, as_is.excitation_sin) - 1) < 1e-2);
  BOOST_CHECK_THROW(m.with_drive_of_station(m.station_radii().size()), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(zero_foundation_keeps_the_clamped_model_bit_for_bit)
{
  // The bottom foundation (AxisymmetricProblem::foundation_n_m3) and the strip-only mesh are
  // optional: with the default 0 the clamped model of the coarse reference scene gives what it gave
  // before they existed. Values printed with %.17g by the same case at commit 7a0c806 (Release,
  // this machine); equal to round-off of another build (1e-12).
  // (with the normal law of that commit: compression_cut = false)
  // (and with that commit's grading: 0.9 per cell of the inner block, now a ratio of the block)
  usm::fem::AnnularProblem q = model().problem();
  q.compression_cut = false;
  q.stator.radial_cell_ratio = std::pow(0.9, q.stator.radial_cells - 1.0);
  const usm::fem::AnnularModel mdl(q);
  BOOST_TEST(mdl.problem().stator.foundation_n_m3 == 0.0);
  BOOST_TEST(mdl.problem().stator.clamp_inner);
  const usm::fem::AnnularNormalState s = mdl.solve_normal(4);
  const usm::fem::AnnularTangentialState t = mdl.solve_tangential(s, 0.0);
  const auto &seg = s.segments[mdl.target_station()][0];
  const double now[] = {t.torque_n_m, seg[0], seg[1], s.rotor_position_m, s.excitation_cos,
                        mdl.harmonics()[0].nearest_free_hz};
  const double before[] = {-2.2791072839119719, -0.91479423538803462, 1.1093868416097541, -2.784448435501142e-06,
                           -0.0017705634489116825, 8445.970352848004};
  for (int i = 0; i < 6; ++i)
  {
    BOOST_TEST_MESSAGE("value " << i << ": " << now[i] << " (before: " << before[i] << ", equal: " << (now[i] == before[i]) << ")");
    BOOST_TEST(std::abs(now[i] / before[i] - 1) < 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(free_strip_on_a_foundation_has_the_closed_form_mean_sink)
{
  // The annulus that is the contact strip itself (r_i = r_a - s), not clamped, on the bottom
  // foundation k_f per unit area: without the foundation harmonic m = 0 is singular (axial
  // translation; the rigid rotation u_theta = c r is pinned at one node). On the foundation the
  // bottom's r-weighted mean u_z is -F_axial / (k_f A), A = pi (r_a^2 - r_i^2), by equilibrium;
  // the top's differs by the strip's compression, below F_axial h / (E A) (bounded here by
  // 3 k_f h / E relative, 1.8e-3).
  usm::fem::AnnularProblem p = usm::fem::annular_problem(coarse_scene());
  const double s = 0.003, ra = p.stator.outer_radius_m;
  p.stator.inner_radius_m  = ra - s;
  p.stator.contact_width_m = s;
  p.stator.strip_cells     = 4;
  p.stator.clamp_inner     = false;
  p.stator.foundation_n_m3 = 5e7 / s;
  p.harmonics              = 2;
  p.axial_force_n          = 100.0;
  p.target_radius_m        = ra - 0.5 * s;
  const usm::fem::AnnularModel m(p);
  BOOST_TEST(std::isfinite(m.harmonics()[0].nearest_free_hz));
  BOOST_TEST(m.harmonics()[0].nearest_free_hz > 0);
  BOOST_TEST(m.station_radii().front() == ra - s, boost::test_tools::tolerance(1e-12));
  const usm::fem::AnnularNormalState st = m.solve_normal(2);
  BOOST_TEST(st.converged);
  BOOST_TEST(st.force_balance_relative < 1e-9);
  double mean = 0, W = 0;
  for (unsigned int j = 0; j < m.station_radii().size(); ++j)
    mean += m.station_weights()[j] * st.u_z[j][0], W += m.station_weights()[j];
  mean /= W;
  const double A = M_PI * (ra * ra - (ra - s) * (ra - s)), expected = -p.axial_force_n / (p.stator.foundation_n_m3 * A);
  const double bound = 3 * p.stator.foundation_n_m3 * p.stator.height_m / p.stator.youngs_modulus_pa;
  BOOST_TEST_MESSAGE("mean top u_z " << mean << " m against -F / (k_f A) = " << expected << ": " << mean / expected - 1
                                      << " (bound " << bound << ")");
  BOOST_TEST(std::abs(W / (A / (2 * M_PI)) - 1) < 1e-12); // sum_j W_j = int r dr over the strip
  BOOST_TEST(mean / expected - 1 > 0);     // the top sinks more than the bottom: compression
  BOOST_TEST(mean / expected - 1 < bound);
  // m = 0's lowest free frequency is the rigid bounce on the foundation, sqrt(k_f / (rho h)) / 2 pi
  // (measured 2707.96 Hz against 2708.41: the strip's compression lowers it); without the foundation
  // it is the axial translation's zero (measured 2.8e-12 Hz: m = 0 singular, the compliances
  // meaningless; UMFPACK does not refuse it, round-off makes the pivot nonzero)
  const double bounce = std::sqrt(p.stator.foundation_n_m3 / (p.stator.density_kg_m3 * p.stator.height_m)) / (2 * M_PI);
  BOOST_TEST_MESSAGE("m = 0: nearest free " << m.harmonics()[0].nearest_free_hz << " Hz, rigid bounce " << bounce);
  BOOST_TEST(m.harmonics()[0].nearest_free_hz / bounce - 1 < 0);
  BOOST_TEST(m.harmonics()[0].nearest_free_hz / bounce - 1 > -bound);
  p.stator.foundation_n_m3 = 0;
  const usm::fem::AnnularModel free(p);
  BOOST_TEST_MESSAGE("no foundation: m = 0 nearest free " << free.harmonics()[0].nearest_free_hz << " Hz");
  BOOST_TEST(free.harmonics()[0].nearest_free_hz < 1e-6 * bounce);
}

BOOST_AUTO_TEST_CASE(compression_cut_opens_the_zone_where_the_layer_is_compressed)
{
  // AnnularProblem::compression_cut (default): F_N = H(g) <k g + d dg/dt>_+ (eqs. 40, 41, the planar model's law). On the
  // coarse reference model every station's zone then begins (upper end, where the layer material
  // enters) at g = 0 with F_N = d dg/dt > 0 there, and ends where F_N = 0; the axial balance holds;
  // Newton with the jump's Leibniz term converges in as few iterations as the default law.
  usm::fem::AnnularProblem p = model().problem();
  BOOST_TEST(p.compression_cut); // the default: the paper's law
  p.compression_cut = false;
  const usm::fem::AnnularModel  without(p);
  const usm::fem::AnnularModel &m = model();
  const usm::fem::AnnularNormalState s = m.solve_normal(4), plain = without.solve_normal(4);
  BOOST_TEST(s.converged);
  BOOST_TEST(s.force_balance_relative < 1e-9);
  BOOST_TEST_MESSAGE("Newton iterations: " << s.iterations << " (default law " << plain.iterations << ")");
  BOOST_TEST(s.iterations <= plain.iterations + 3);
  const unsigned int B = 2 * 4 + 1;
  for (unsigned int j = 0; j < m.station_radii().size(); ++j)
  {
    BOOST_REQUIRE(s.segments[j].size() == 1u);
    const double a = s.segments[j][0][0], b = s.segments[j][0][1];
    auto gap = [&](double phi) {
      double g = s.u_z[j][0] - s.rotor_position_m;
      for (unsigned int k = 1; 2 * k < B; ++k)
        g += s.u_z[j][2 * k - 1] * std::cos(k * phi) + s.u_z[j][2 * k] * std::sin(k * phi);
      return g;
    };
    BOOST_TEST(std::abs(gap(b)) < 1e-12 * p.target_amplitude_m / 1e-6); // entry at g = 0 (to 1e-12 m)
    BOOST_TEST(m.normal_force(s, j, b - 1e-9) > 0);                    // F_N jumps to d dg/dt > 0
    BOOST_TEST(m.normal_force(s, j, b + 1e-9) == 0.0);
    BOOST_TEST(gap(a) > 0);                                              // exit at F_N = 0, still compressed
    // the default law's zone begins upstream of it
    BOOST_TEST(plain.segments[j][0][1] > b);
  }
}

BOOST_AUTO_TEST_CASE(scene_foundation_is_optional_and_per_unit_area)
{
  // models.fem.annular.stator_foundation: "none" (default, the clamp alone) or "scene" (also k_s of
  // the planar models, per unit length of a stator of width b_s, as k_s / b_s per unit area on
  // the annulus's bottom). A Winkler foundation only stiffens: the lowest free frequency of order
  // n_w rises, by little (k_s / b_s = 8.9e9 N/m^3 against the plate's D k^4 ~ 7e13 N/m^3).
  const usm::Scene plain = coarse_scene();
  BOOST_TEST(usm::fem::annular_problem(plain).stator.foundation_n_m3 == 0.0);
  const usm::Scene with = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                                          {{"models.fem.cells_per_wavelength", "16"},
                                           {"models.fem.stator_cells_through_height", "4"},
                                           {"models.fem.annular.stator_foundation", "scene"}});
  usm::fem::AnnularProblem q = usm::fem::annular_problem(with);
  BOOST_TEST(q.stator.foundation_n_m3 == with.motor.stator.foundation_n_m2 / with.motor.stator.width_m);
  BOOST_TEST(q.stator.clamp_inner);
  q.harmonics = 4;
  const usm::fem::AnnularModel supported(q);
  const double f0 = model().harmonics()[1].lowest_free_hz, f1 = supported.harmonics()[1].lowest_free_hz;
  BOOST_TEST_MESSAGE("lowest free frequency of order n_w: " << f0 << " Hz clamped, " << f1 << " Hz with the foundation");
  BOOST_TEST(f1 > f0);
  BOOST_TEST(f1 / f0 - 1 < 1e-3);
  BOOST_CHECK_THROW(usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json",
                                    {{"models.fem.annular.stator_foundation", "both"}}),
                    usm::SceneError);
}

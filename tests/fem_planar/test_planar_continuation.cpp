// Tests of the planar FE model (fem/planar), continuation (stage 4): the speed-force curve by continuation in v_r, the resonance trace at fixed M^
// by pseudo-arclength continuation through the turning points.
#define BOOST_TEST_MODULE fem_planar_continuation
#include "planar_fixtures.hpp"
#include "../support/parallel_fixture.hpp"
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/modal.hpp>

#include "turning_points.h"

using namespace planar_test;

// MPI, PETSc and SLEPc for the modulus calibration (fem/modal)
using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

// Speed-force curve by continuation in v_r: stall at mu F_axial, F_motor decreasing in |v_r|,
// and at the no-load speed int F_T = 0 with stick between slip zones of both signs.
BOOST_AUTO_TEST_CASE(speed_force_curve_continuation)
{
  json j = reference_json();
  const usm::Scene s = scene_from(j);
  const auto sf = usm::fem::solve_speed_force(s, 6, 1.2, quiet());
  BOOST_REQUIRE(sf.converged);
  BOOST_TEST(sf.drives_at_stall);
  BOOST_TEST(std::abs(sf.stall_force_n - 90.0) < 1e-7);
  BOOST_TEST(sf.no_load_speed_m_s < 0);
  BOOST_TEST(std::abs(sf.no_load.tangential.motor_force_n) < 1e-6);
  for (std::size_t i = 1; i < sf.points.size(); ++i)
    BOOST_TEST(sf.points[i].tangential.motor_force_n < sf.points[i - 1].tangential.motor_force_n);
  BOOST_TEST(sf.points.back().tangential.motor_force_n < 0); // beyond the no-load speed: brakes
  int states = 0;
  for (const auto &z : sf.no_load.tangential.subzones)
    states |= z.state == 0 ? 1 : z.state > 0 ? 2 : 4;
  BOOST_TEST(states == 7);
  BOOST_TEST_MESSAGE("no-load speed " << sf.no_load_speed_m_s << " m/s, " << sf.solves << " solves, "
                                      << sf.wall_time_s << " s");
}

// A slender strip with the beam's EI and rho A (a 2D stand-in for the paper's beam): the trace
// at fixed M^ turns back at folds. Each fold is checked independently of the continuation: at
// the fold frequency, the amplitude-controlled solve (M^ unknown) needs M^(A) = the held M^ at
// the fold amplitude, and M^(A) is extremal there (both neighbours on the same side).
BOOST_AUTO_TEST_CASE(resonance_folds_are_level_set_extrema)
{
  json j = reference_json();
  const double h = 0.0234 / 20, hs = 0.00654;
  j["motor"]["stator"]["height_m"]          = h;
  j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * std::pow(hs / h, 3);
  j["motor"]["stator"]["density_kg_m3"]     = 8800 * hs / h;
  j["operating_point"]["frequency_hz"]      = 41500.0;
  const usm::Scene s  = scene_from(j);
  const auto       rr = usm::fem::solve_resonance(s, 40000, 46000, 400, 0.02, quiet());
  BOOST_REQUIRE(rr.converged);
  BOOST_TEST_MESSAGE("resonance: M^ " << rr.moment_amplitude_n << " N m, " << rr.folds.size() << " folds, sweep-up jump "
                                      << rr.sweep_up_jump_hz << " Hz, " << rr.steps << " steps, " << rr.wall_time_s << " s");
  BOOST_REQUIRE(!rr.folds.empty());
  BOOST_TEST(!std::isnan(rr.sweep_up_jump_hz));
  for (const auto &fold : rr.folds)
  {
    auto moment_for = [&](double amplitude) {
      json q = j;
      q["operating_point"]["frequency_hz"]       = fold[0];
      q["operating_point"]["stator_amplitude_m"] = amplitude;
      const auto r = usm::fem::solve_normal_contact(scene_from(q), quiet());
      BOOST_REQUIRE(r.converged);
      return r.moment_amplitude_n;
    };
    const double m0 = moment_for(fold[1]), m_lo = moment_for(0.97 * fold[1]), m_hi = moment_for(1.03 * fold[1]);
    const double M  = rr.moment_amplitude_n;
    BOOST_TEST_MESSAGE("fold " << fold[0] << " Hz, amplitude " << fold[1] << ": M^(A) " << m0 << ", at 0.97 A " << m_lo
                               << ", at 1.03 A " << m_hi << " (held " << M << ")");
    BOOST_TEST(std::abs(std::abs(m0) - std::abs(M)) < 1e-3 * std::abs(M));
    BOOST_TEST((std::abs(m_lo) - std::abs(M)) * (std::abs(m_hi) - std::abs(M)) > 0);
  }
  // the trace up from the operating point does not depend on where the trace down stopped (its
  // arclength norm once took the downward trace's last harmonic, here 10 times the start's: issue 13).
  // f_min just below the start: the trace down stops after one step; the trace up, until it comes
  // back below f_min after its folds, must repeat the full range's trace point for point.
  const auto narrow = usm::fem::solve_resonance(s, 41490, 46000, 400, 0.02, quiet());
  BOOST_REQUIRE(narrow.converged);
  BOOST_REQUIRE(narrow.traces.size() > 1);
  BOOST_TEST(narrow.traces[0].points.size() <= 2u);
  BOOST_TEST(rr.traces[0].points.back()[1] > 5 * narrow.traces[0].points.back()[1]);
  const auto &up = rr.traces[1].points, &up_narrow = narrow.traces[1].points;
  BOOST_REQUIRE(up_narrow.size() >= 10u);
  BOOST_REQUIRE(up.size() >= up_narrow.size());
  for (std::size_t i = 0; i + 1 < up_narrow.size(); ++i) // the last one left the narrow range
    for (int k = 0; k < 4; ++k)
      BOOST_TEST(up_narrow[i][k] == up[i][k], boost::test_tools::tolerance(1e-10));

  // the jump frequencies alone (the error bars' members): the sweeps ended at their first turning
  // point give the whole sweeps' jumps bit for bit, in fewer steps; a sweep not asked for is not run
  const auto jumps = usm::fem::solve_jump_frequencies(s, 40000, 46000, 400, 0.02, true, true, quiet());
  BOOST_REQUIRE_MESSAGE(jumps.converged, jumps.failure);
  BOOST_TEST_MESSAGE("jumps alone: up " << jumps.sweep_up_jump_hz << " Hz (" << jumps.sweep_up_end << "), down "
                                        << jumps.sweep_down_jump_hz << " Hz (" << jumps.sweep_down_end << "), "
                                        << jumps.steps << " steps against the sweeps' "
                                        << rr.traces[2].points.size() + rr.traces[3].points.size() - 2);
  BOOST_TEST(jumps.moment_amplitude_n == rr.moment_amplitude_n);
  BOOST_TEST(jumps.sweep_up_jump_hz == rr.sweep_up_jump_hz);
  BOOST_TEST(jumps.sweep_up_end == "first turning point");
  BOOST_TEST(std::isnan(jumps.sweep_down_jump_hz) == std::isnan(rr.sweep_down_jump_hz));
  if (!std::isnan(rr.sweep_down_jump_hz))
    BOOST_TEST(jumps.sweep_down_jump_hz == rr.sweep_down_jump_hz);
  else
    BOOST_TEST(jumps.sweep_down_end == rr.traces[3].end); // no turning point: the whole sweep, ended as it was
  BOOST_TEST(jumps.steps < int(rr.traces[2].points.size() + rr.traces[3].points.size() - 2));
  const auto up_only = usm::fem::solve_jump_frequencies(s, 40000, 46000, 400, 0.02, true, false, quiet());
  BOOST_TEST(up_only.sweep_up_jump_hz == rr.sweep_up_jump_hz);
  BOOST_TEST(std::isnan(up_only.sweep_down_jump_hz));
  BOOST_TEST(up_only.sweep_down_end.empty());
}

// In full contact (alpha = 1) the problem at fixed M^ is linear and f has no turning point. On a
// stator 8 times thinner with E x 512 and rho x 8 (the calibrated scene's beam held,
// docs/jump_cause.md §3) the sweep up from 38 kHz starts in full contact, where the continuation's
// f jitters by about 2 Hz between steps; the first such reversal was once taken as the sweep's
// jump (38079 Hz on 64 x 16, 8 steps). Traces made up here: a reversal at alpha = 1 is no fold, the
// same reversal in partial contact is one, and the sweep's jump is the first fold in partial contact.
BOOST_AUTO_TEST_CASE(no_turning_point_is_taken_in_full_contact)
{
  auto sweep = [](const double alpha_at_jitter) {
    usm::fem::ResonanceResult r;
    r.traces.resize(4);
    // f, first-harmonic amplitude, alpha, peak: full contact with a 2 Hz reversal, then the fold
    using P = std::array<double, 4>;
    r.traces[2].points = {P{{38000.0, 1.1080e-7, 1.0, 1.09e-7}},           P{{38077.0, 1.1153e-7, 1.0, 1.10e-7}},
                          P{{38079.5, 1.1156e-7, alpha_at_jitter, 1.10e-7}}, P{{38077.4, 1.1154e-7, 1.0, 1.10e-7}},
                          P{{40000.0, 1.30e-7, 0.90, 1.30e-7}},              P{{42400.0, 4.0e-7, 0.50, 4.0e-7}},
                          P{{42490.0, 4.6e-7, 0.45, 4.6e-7}},                P{{42450.0, 5.2e-7, 0.43, 5.2e-7}}};
    usm::fem::planar::find_turning_points(r);
    return r;
  };
  const auto full = sweep(1.0);
  BOOST_TEST_MESSAGE("in full contact: jump " << full.sweep_up_jump_hz << " Hz, " << full.folds.size() << " fold(s)");
  BOOST_TEST(full.folds.size() == 1u);
  BOOST_TEST(full.sweep_up_jump_hz > 42489.0);
  BOOST_TEST(full.sweep_up_jump_hz < 42600.0);
  // the same reversal in partial contact is a fold, and the sweep's first one
  const auto partial = sweep(0.999);
  BOOST_TEST(partial.folds.size() == 2u); // the maximum at 38079.5 and the real one (the minimum at 38077.4 is in full contact)
  BOOST_TEST(partial.sweep_up_jump_hz < 38100.0);
}

// The calibrated scene's beam on a strip 8 times thinner (s = 1/8: E x 512, rho x 8, h / 8; E h^3
// and rho h held) starts the sweep up in full contact, where the problem at fixed f is linear and f
// rises along the branch. R's terms are large there against their change with f, so dR/df by
// central differences needs a step far above their round-off: with h = 1e-6 f this sweep (16 x 8)
// walked in f by hertz at R's round-off floor and ended after 175 steps without a turning point
// (docs/jump_cause.md §3; 64 x 16: 190 steps). Independent check: the reduced beam's jump, which the
// slender strip approaches as s^2 (s = 1/8: 4.4 Hz on this mesh, 1.4 Hz on 64 x 16).
BOOST_AUTO_TEST_CASE(a_stiff_strip_sweeps_through_full_contact_to_its_jump)
{
  const std::vector<usm::Override> slender = {{"motor.stator.height_m", "0.0008175"},
                                              {"motor.stator.youngs_modulus_pa", "56320000000000.0"},
                                              {"motor.stator.density_kg_m3", "70400.0"},
                                              {"models.fem.cells_per_wavelength", "16"},
                                              {"models.fem.resonance_cells_per_wavelength", "16"},
                                              {"models.fem.stator_cells_through_height", "8"}};
  const usm::Scene given = usm::load_scene(std::string(USM_SCENE_DIR) + "/calibrated.json", slender);
  const usm::Scene scene = usm::fem::with_calibrated_modulus(given, usm::fem::beam_free_frequency_hz(given));
  const auto       fe    = usm::fem::jump_frequencies_study(scene, true, false, quiet());
  BOOST_REQUIRE(fe.converged);
  BOOST_TEST(fe.sweep_up_end == "first turning point");
  const auto &q       = *given.studies.resonance;
  const auto  reduced = usm::reduced::resonance_curve(given, given.reduced->harmonics, q.frequency_min_hz,
                                                      q.frequency_max_hz, q.max_steps, q.step, false);
  BOOST_REQUIRE(reduced.sweep_up_jump_hz.has_value());
  BOOST_TEST_MESSAGE("s = 1/8, 16 x 8: FE jump " << fe.sweep_up_jump_hz << " Hz in " << fe.steps << " steps, reduced "
                                                 << *reduced.sweep_up_jump_hz << " Hz");
  BOOST_TEST(std::abs(fe.sweep_up_jump_hz - *reduced.sweep_up_jump_hz) < 10.0);
  BOOST_TEST(fe.steps < 60); // 27; the noisy derivative's walk took 175 without reaching the fold
}

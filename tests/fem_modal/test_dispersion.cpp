// Tests of the dispersion diagnostics (issue 11): the beam's branches against their closed form,
// the strip's branch at n = 1 against the free periodic cell, the fundamental-harmonic measure, the
// strip's branch against the Rayleigh-Lamb A0 root, a resonance placed on purpose, and the limits
// of the dynamic-stiffness ratio (-> 1 as Omega -> 0, sign change across the branch), the Rayleigh
// speed and the moving load's compliance factor, and the high harmonics' Rayleigh limit.
#define BOOST_TEST_MODULE fem_dispersion
#include <boost/test/unit_test.hpp>

#include <usm/compare/report_dispersion.hpp>
#include <usm/fem/modal.hpp>
#include <usm/scene.hpp>

#include "../support/parallel_fixture.hpp"
#include "../support/rayleigh_lamb.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <string>

using namespace usm::fem;
using Partner = PeriodicCellProblem::Partner;

namespace
{

usm::Scene scene_with(const std::vector<usm::Override> &overrides = {})
{
  return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json", overrides);
}

usm::Scene at_frequency(usm::Scene scene, const double frequency_hz)
{
  scene.operating_point.frequency_hz = frequency_hz; // below the scene's 100 Hz floor on purpose
  return scene;
}

void print(const DispersionDiagnostics &d, const std::string &what)
{
  std::cout << what << " (strip modulus factor " << d.settings.strip_modulus_factor << ", " << d.wall_time_s
            << " s):\n  n  n f [Hz]   beam [Hz]  distance  K_dyn/K   strip [Hz] distance  ratio   flag\n";
  for (const DispersionHarmonic &h : d.harmonics)
    std::cout << "  " << h.n << "  " << h.frequency_hz << "  " << h.beam_branch_hz << "  " << h.beam_distance << "  "
              << h.beam_dynamic_stiffness_ratio << "  " << h.strip_branch_hz << "  " << h.strip_distance << "  "
              << h.strip_dynamic_stiffness_ratio << "  " << (h.flagged ? "*" : "") << "\n";
}

} // namespace

using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

BOOST_AUTO_TEST_CASE(beam_branches_match_the_closed_form)
{
  const usm::Scene scene = scene_with();
  const unsigned int N = 4;
  const DispersionDiagnostics d = dispersion_diagnostics(scene, N);
  print(d, "reference scene");
  BOOST_REQUIRE(d.harmonics.size() == N);

  // Bernoulli-Euler on the foundation, written out: omega^2 rho b h = f E b h^3 / 12 (n k)^4 + k_s
  const auto &s = scene.motor.stator;
  const double k = 2 * M_PI / scene.motor.wavelength_m, Omega = 2 * M_PI * scene.operating_point.frequency_hz;
  for (const DispersionHarmonic &h : d.harmonics)
  {
    const double kn = h.n * k, wn = h.n * Omega;
    const double omega2 = (s.modulus_factor * s.youngs_modulus_pa * s.width_m * std::pow(s.height_m, 3) / 12 *
                             std::pow(kn, 4) + s.foundation_n_m2) / (s.density_kg_m3 * s.width_m * s.height_m);
    BOOST_TEST(h.wavenumber_1_m / kn == 1.0, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(h.frequency_hz / (h.n * scene.operating_point.frequency_hz) == 1.0, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(h.beam_branch_hz / (std::sqrt(omega2) / (2 * M_PI)) == 1.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(h.beam_distance == wn / std::sqrt(omega2) - 1, boost::test_tools::tolerance(1e-10));
    BOOST_TEST(h.beam_dynamic_stiffness_ratio == 1 - wn * wn / omega2, boost::test_tools::tolerance(1e-10));
    // square wave: odd harmonics, 4 / (n pi)
    BOOST_TEST(h.excitation_weight == (h.n % 2 == 1 ? 4 / (h.n * M_PI) : 0.0), boost::test_tools::tolerance(1e-14));
    BOOST_TEST(h.beam_flagged == (std::abs(h.beam_distance) <= 0.1));
    BOOST_TEST(h.strip_flagged == (std::abs(h.strip_distance) <= 0.1));
    BOOST_TEST(h.flagged == (h.beam_flagged || h.strip_flagged));
    BOOST_TEST(h.strip_branch_share > 0.999);
    BOOST_TEST(h.strip_receptance_asymmetry < 1e-8); // a travelling load gets a travelling response
  }
  // n = 1 is the beam's operating resonance: 42.2 kHz against its free 41.96 kHz
  BOOST_TEST(d.harmonics[0].beam_flagged);
  BOOST_TEST(beam_free_frequency_hz(scene) / d.harmonics[0].beam_branch_hz == 1.0, boost::test_tools::tolerance(1e-12));

  const nlohmann::json j = dispersion_json(d);
  for (const char *key : {"n", "wavenumber_1_m", "frequency_hz", "excitation_weight", "beam_branch_hz", "beam_distance",
                          "beam_dynamic_stiffness_ratio", "strip_branch_hz", "strip_distance",
                          "strip_dynamic_stiffness_ratio", "flagged"})
    BOOST_TEST(j.at("harmonics").at(0).contains(key), key);
  BOOST_TEST(j.at("flagged").size() == d.flagged.size());
  BOOST_TEST(j.at("wall_time_s").is_number());

  const DispersionDiagnostics first = dispersion_diagnostics(scene_with({{"operating_point.excitation", "first_harmonic"}}), 2);
  BOOST_TEST(first.harmonics[0].excitation_weight == 1.0);
  BOOST_TEST(first.harmonics[1].excitation_weight == 0.0);
}

BOOST_AUTO_TEST_CASE(strip_branch_at_n1_is_the_free_periodic_cell_frequency)
{
  const usm::Scene scene = scene_with();
  const DispersionDiagnostics d = dispersion_diagnostics(scene, 1);
  // the same mesh, solved as the modal study solves its free stator: operational pair by bending
  // score, shift at the beam estimate
  PeriodicCellProblem q = dispersion_cell_problem(scene, 1);
  q.operational_pair = true;
  q.receptance_omegas.clear();
  q.solver.target_omega2 = std::numeric_limits<double>::quiet_NaN();
  const PeriodicCellResult r = solve_periodic_cell(q);
  BOOST_TEST(d.harmonics[0].strip_branch_hz / r.frequency_symmetric_hz() == 1.0, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(r.modes[r.symmetric].fundamental_share > 0.999);
  // against the scene's own (finer, graded) mesh: the dispersion mesh's error
  const double f_scene = solve_periodic_cell(periodic_cell_problem(scene, Partner::none)).frequency_symmetric_hz();
  std::cout << "n = 1 branch " << d.harmonics[0].strip_branch_hz << " Hz (16 x " << d.harmonics[0].strip_cells_z
            << " cells), scene mesh " << f_scene << " Hz\n";
  BOOST_TEST(d.harmonics[0].strip_branch_hz / f_scene == 1.0, boost::test_tools::tolerance(1e-3));
}

BOOST_AUTO_TEST_CASE(fundamental_share_separates_wave_numbers)
{
  // The branch at 2k computed on a cell of lambda / 2 is, on a cell of lambda, a mode at twice the
  // cell's wave number: share 1 on the short cell, 0 on the long one.
  const usm::Scene scene = scene_with();
  PeriodicCellProblem half = dispersion_cell_problem(scene, 2);
  half.receptance_omegas.clear();
  const PeriodicCellResult rh = solve_periodic_cell(half);
  const DispersionDiagnostics d = dispersion_diagnostics(scene, 2);
  const double omega2_2k = std::pow(2 * M_PI * d.harmonics[1].strip_branch_hz, 2);

  PeriodicCellProblem whole = dispersion_cell_problem(scene, 1);
  whole.stator_cells = half.stator_cells; // the same mesh, twice as long
  whole.cells_per_wavelength = 2 * half.cells_per_wavelength;
  whole.receptance_omegas.clear();
  whole.solver.target_omega2 = omega2_2k;
  const PeriodicCellResult rw = solve_periodic_cell(whole);
  auto nearest = [&](const PeriodicCellResult &r) {
    const ModeInfo *best = &r.modes[0];
    for (const ModeInfo &m : r.modes)
      if (std::abs(m.omega2 - omega2_2k) < std::abs(best->omega2 - omega2_2k))
        best = &m;
    return *best;
  };
  const ModeInfo short_cell = nearest(rh), long_cell = nearest(rw);
  BOOST_TEST(long_cell.omega2 / short_cell.omega2 == 1.0, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(short_cell.fundamental_share > 1 - 1e-6);
  BOOST_TEST(long_cell.fundamental_share < 1e-6);
  // every mode of a pure wave number has share 0 or 1
  for (const ModeInfo &m : rw.modes)
    if (m.residual < 1e-8)
      BOOST_TEST((m.fundamental_share < 1e-6 || m.fundamental_share > 1 - 1e-6), "share " << m.fundamental_share);
}

BOOST_AUTO_TEST_CASE(strip_branch_is_the_rayleigh_lamb_a0_root_without_foundation)
{
  // With k_s = 0 the strip is a free plate: at 3k its lowest branch is the A0 root. The
  // operating frequency is put below it so that A0 is the nearest branch.
  for (const bool plane_stress : {true, false})
  {
    const usm::Scene scene = scene_with({{"motor.stator.foundation_n_m2", "0"},
                                         {"models.fem.plane_condition", plane_stress ? "stress" : "strain"},
                                         {"operating_point.frequency_hz", "30000"}});
    const auto &s = scene.motor.stator;
    const double E = s.effective_modulus_pa(), nu = s.poisson_ratio, mu = E / (2 * (1 + nu));
    const double lambda = plane_stress ? E * nu / (1 - nu * nu) : E * nu / ((1 + nu) * (1 - 2 * nu));
    const double k3 = 3 * 2 * M_PI / scene.motor.wavelength_m;
    const double exact = usm::test::rayleigh_lamb_a0_omega(lambda, mu, s.density_kg_m3, s.height_m, k3) / (2 * M_PI);
    const DispersionHarmonic h = dispersion_diagnostics(scene, 3).harmonics[2];
    std::cout << "A0 at 3k, plane " << (plane_stress ? "stress" : "strain") << ": strip " << h.strip_branch_hz
              << " Hz, Rayleigh-Lamb " << exact << " Hz\n";
    BOOST_TEST(h.strip_branch_hz / exact == 1.0, boost::test_tools::tolerance(2e-4));
  }
}

BOOST_AUTO_TEST_CASE(a_resonance_placed_on_purpose_is_flagged)
{
  // 3 Omega on the strip's branch at 3k: Omega = 2 pi f_branch(3k) / 3. The branch at 3k does
  // not depend on Omega (only the eigensolver's shift does), so one evaluation finds it. The strip
  // is stiffened (factor 0.6 against the beam's 0.3, as a calibration does) so that n = 1 then lies
  // far from both n = 1 branches (with the factor 0.3 every harmonic of the reference scene is
  // within 10 % of a branch: n = 1 of the beam's, n >= 2 of the strip's).
  const usm::Scene scene = scene_with();
  DispersionSettings stiff_strip;
  stiff_strip.strip_modulus_factor = 2 * scene.motor.stator.modulus_factor;
  const double f_branch = dispersion_diagnostics(scene, 3, stiff_strip).harmonics[2].strip_branch_hz;
  const usm::Scene tuned = at_frequency(scene, f_branch / 3);
  const DispersionDiagnostics d = dispersion_diagnostics(tuned, 3, stiff_strip);
  print(d, "3 Omega on the strip's branch");
  const DispersionHarmonic &h3 = d.harmonics[2], &h1 = d.harmonics[0];
  BOOST_TEST(h3.strip_branch_hz / f_branch == 1.0, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(h3.strip_flagged);
  BOOST_TEST(h3.flagged);
  BOOST_TEST(std::abs(h3.strip_distance) < 1e-3);
  BOOST_TEST(std::abs(h3.strip_dynamic_stiffness_ratio) < 1e-3);
  BOOST_TEST(std::count(d.flagged.begin(), d.flagged.end(), 3u) == 1);
  // n = 1 at f_branch(3k) / 3 lies far above both n = 1 branches
  BOOST_TEST(!h1.flagged);
  BOOST_TEST(std::count(d.flagged.begin(), d.flagged.end(), 1u) == 0);
  BOOST_TEST(h1.strip_distance > 0.2);
  BOOST_TEST(h1.beam_distance > 0.2);
  BOOST_TEST(h1.strip_dynamic_stiffness_ratio < -0.4); // well above the branch: antiphase
}

BOOST_AUTO_TEST_CASE(dynamic_stiffness_ratio_tends_to_one_and_changes_sign_across_the_branch)
{
  // Quasi-static limit: 1 - ratio ~ Omega^2 (for the strip as for the beam); the scene's floor is
  // 100 Hz, the diagnostic itself takes lower frequencies.
  const usm::Scene scene = scene_with({{"operating_point.frequency_hz", "100"}});
  const DispersionHarmonic a = dispersion_diagnostics(scene, 1).harmonics[0];
  const DispersionHarmonic b = dispersion_diagnostics(at_frequency(scene, 50), 1).harmonics[0];
  std::cout << "ratio at 100 Hz: strip " << a.strip_dynamic_stiffness_ratio << ", beam " << a.beam_dynamic_stiffness_ratio
            << "; at 50 Hz: strip " << b.strip_dynamic_stiffness_ratio << "\n";
  BOOST_TEST(std::abs(a.strip_dynamic_stiffness_ratio - 1) < 1e-4);
  BOOST_TEST(std::abs(a.beam_dynamic_stiffness_ratio - 1) < 1e-4);
  BOOST_TEST((1 - a.strip_dynamic_stiffness_ratio) / (1 - b.strip_dynamic_stiffness_ratio) == 4.0,
             boost::test_tools::tolerance(1e-3));
  BOOST_TEST(a.strip_dynamic_receptance_m_per_pa / a.strip_static_receptance_m_per_pa > 1.0);
  BOOST_TEST(a.strip_static_receptance_m_per_pa > 0); // the top gives way to the pressure

  // Across the strip's n = 1 branch: in phase 2 % below, in antiphase 2 % above; the beam's
  // ratio has the same sign pattern around its own branch.
  const double f_branch = a.strip_branch_hz, f_beam = a.beam_branch_hz;
  for (const double offset : {-0.02, 0.02})
  {
    const DispersionHarmonic s = dispersion_diagnostics(at_frequency(scene, f_branch * (1 + offset)), 1).harmonics[0];
    const DispersionHarmonic t = dispersion_diagnostics(at_frequency(scene, f_beam * (1 + offset)), 1).harmonics[0];
    std::cout << "offset " << offset << ": strip ratio " << s.strip_dynamic_stiffness_ratio << " (distance "
              << s.strip_distance << "), beam ratio " << t.beam_dynamic_stiffness_ratio << "\n";
    BOOST_TEST(s.strip_branch_hz / f_branch == 1.0, boost::test_tools::tolerance(1e-8));
    BOOST_TEST(s.strip_distance == offset, boost::test_tools::tolerance(1e-6));
    BOOST_TEST((offset < 0 ? s.strip_dynamic_stiffness_ratio > 0 : s.strip_dynamic_stiffness_ratio < 0));
    BOOST_TEST(std::abs(s.strip_dynamic_stiffness_ratio) < 0.1);
    BOOST_TEST((offset < 0 ? t.beam_dynamic_stiffness_ratio > 0 : t.beam_dynamic_stiffness_ratio < 0));
  }
}


BOOST_AUTO_TEST_CASE(receptance_has_the_slender_beam_limit)
{
  // h_s = lambda / 40 (k h_s = 0.16): the strip under the top pressure p cos(kx) bends like the
  // beam on its foundation, w = b p / (E I k^4 + k_s) (plane stress: the beam's E), and its
  // dynamic ratio approaches the beam's 1 - Omega^2 / omega_b^2; shear and rotary inertia differ
  // at O((k h)^2 / 12) ~ 2e-3 of the bending part.
  const double h = 0.0234 / 40;
  usm::Scene scene = scene_with({{"motor.stator.height_m", std::to_string(h)}});
  const auto &s = scene.motor.stator;
  const double k = 2 * M_PI / scene.motor.wavelength_m;
  const double EI = s.effective_modulus_pa() * s.width_m * std::pow(h, 3) / 12;
  const double beam_omega2 = (EI * std::pow(k, 4) + s.foundation_n_m2) / (s.density_kg_m3 * s.width_m * h);
  scene = at_frequency(scene, 0.5 * std::sqrt(beam_omega2) / (2 * M_PI));
  DispersionSettings fine;
  fine.cells_per_wavelength = 64;
  const DispersionHarmonic d = dispersion_diagnostics(scene, 1, fine).harmonics[0];
  const double beam_receptance = s.width_m / (EI * std::pow(k, 4) + s.foundation_n_m2);
  std::cout << "slender strip: static receptance " << d.strip_static_receptance_m_per_pa << " m/Pa (beam "
            << beam_receptance << "), ratio " << d.strip_dynamic_stiffness_ratio << " (beam "
            << d.beam_dynamic_stiffness_ratio << "), branch " << d.strip_branch_hz << " Hz (beam " << d.beam_branch_hz
            << ")\n";
  BOOST_TEST(d.strip_static_receptance_m_per_pa / beam_receptance == 1.0, boost::test_tools::tolerance(5e-3));
  BOOST_TEST(d.strip_dynamic_stiffness_ratio / d.beam_dynamic_stiffness_ratio == 1.0, boost::test_tools::tolerance(5e-3));
  BOOST_TEST(d.strip_branch_hz / d.beam_branch_hz == 1.0, boost::test_tools::tolerance(5e-3));
}

// The Rayleigh speed against its closed form (Rayleigh 1885): nu = 1/4 in plane strain gives
// c_R / c_2 = sqrt(2 - 2 / sqrt(3)), and so does plane stress with nu = 1/3 (the same c_2 / c_1). The
// moving load's compliance factor tends to 1 as v -> 0, grows without bound towards c_R, is negative
// between c_R and c_2 and undefined from c_2 on.
BOOST_AUTO_TEST_CASE(rayleigh_speed_and_moving_load_factor_have_their_classical_limits)
{
  const double exact = std::sqrt(2 - 2 / std::sqrt(3.0));
  for (const auto &[material, plane_stress] : {std::pair{BodyMaterial{70e9, 0.25, 2700, 1}, false},
                                               std::pair{BodyMaterial{70e9, 1.0 / 3.0, 2700, 1}, true}})
  {
    const ElasticWaveSpeeds w = elastic_wave_speeds(material, plane_stress);
    BOOST_TEST(w.shear_m_s == std::sqrt(material.youngs_modulus_pa / (2 * (1 + material.poisson_ratio)) / 2700),
               boost::test_tools::tolerance(1e-14));
    BOOST_TEST(w.shear_m_s * w.shear_m_s / (w.p_m_s * w.p_m_s) == 1.0 / 3.0, boost::test_tools::tolerance(1e-13));
    BOOST_TEST(w.rayleigh_m_s / w.shear_m_s == exact, boost::test_tools::tolerance(1e-12));
    const double c_R = w.rayleigh_m_s, c_2 = w.shear_m_s;
    BOOST_TEST(moving_load_compliance_factor(material, plane_stress, 1e-5 * c_2) == 1.0, boost::test_tools::tolerance(1e-8));
    BOOST_TEST(moving_load_compliance_factor(material, plane_stress, 1e-2 * c_2) == 1.0, boost::test_tools::tolerance(1e-3));
    double previous = 1.0;
    for (const double f : {0.2, 0.4, 0.6, 0.8, 0.95, 0.999})
    {
      const double D = moving_load_compliance_factor(material, plane_stress, f * c_R);
      BOOST_TEST(D > previous);
      previous = D;
    }
    BOOST_TEST(previous > 100);
    BOOST_TEST(moving_load_compliance_factor(material, plane_stress, 0.5 * (c_R + c_2)) < 0);
    BOOST_TEST(std::isnan(moving_load_compliance_factor(material, plane_stress, c_2)));
  }
}

// Every harmonic travels at v_w: for n k h_s >> 1 the strip's branch is the Rayleigh wave, and its
// distance tends to v_w / c_R - 1 (the FE periodic cells against the closed-form root).
BOOST_AUTO_TEST_CASE(high_harmonics_approach_the_rayleigh_limit)
{
  const usm::Scene            scene = scene_with();
  const DispersionDiagnostics d     = dispersion_diagnostics(scene, 16);
  const auto                 &s     = scene.motor.stator;
  const ElasticWaveSpeeds     w =
    elastic_wave_speeds(BodyMaterial{s.effective_modulus_pa(), s.poisson_ratio, s.density_kg_m3, s.width_m}, d.plane_stress);
  BOOST_TEST(d.strip_waves.rayleigh_m_s == w.rayleigh_m_s, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.wave_speed_m_s == scene.motor.wavelength_m * scene.operating_point.frequency_hz);
  BOOST_TEST(d.rayleigh_limit_distance == d.wave_speed_m_s / w.rayleigh_m_s - 1, boost::test_tools::tolerance(1e-14));
  print(d, "reference scene up to n = 16");
  std::cout << "Rayleigh limit " << d.rayleigh_limit_distance << ", moving-load factor " << d.moving_load_compliance_factor
            << "\n";
  BOOST_TEST(std::abs(d.harmonics[15].strip_distance - d.rayleigh_limit_distance) < 2e-4);
  BOOST_TEST(std::abs(d.harmonics[7].strip_distance - d.rayleigh_limit_distance) >
             std::abs(d.harmonics[15].strip_distance - d.rayleigh_limit_distance)); // approached from n = 8 to 16
  const nlohmann::json j = dispersion_json(d);
  BOOST_TEST(j["surface_waves"]["rayleigh_limit_distance"].get<double>() == d.rayleigh_limit_distance);
}

// The beams of the strip's own material (strip_material_beam_hz): Bernoulli-Euler is the reduced
// model's beam where the strip has the beam's modulus factor (the reference scene: both 0.3, plane
// stress), and the Timoshenko beam follows the FE strip's branch, which the Bernoulli-Euler beam
// misses by 39 % at n = 1 (k h_s = 1.76); shear carries most of that. In plane strain the beam
// bends with E / (1 - nu^2).
BOOST_AUTO_TEST_CASE(a_timoshenko_beam_of_the_strips_material_follows_the_strip)
{
  const DispersionDiagnostics d = dispersion_diagnostics(scene_with(), 3);
  BOOST_TEST(d.settings.strip_modulus_factor == d.beam_modulus_factor);
  for (const DispersionHarmonic &h : d.harmonics)
  {
    const auto  &b  = h.strip_material_beam_hz;
    auto         vs = [&](const std::size_t t) { return b[t] / h.strip_branch_hz - 1; };
    BOOST_TEST(b[0] == h.beam_branch_hz, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(std::abs(vs(3)) < 0.015, "n = " << h.n << ": Timoshenko " << vs(3));
    BOOST_TEST(std::abs(vs(2)) < std::abs(vs(1))); // shear alone nearer than rotary inertia alone
    BOOST_TEST(b[3] < std::min(b[1], b[2]));
    BOOST_TEST(h.wavenumber_times_height == h.n * 2 * M_PI / scene_with().motor.wavelength_m * scene_with().motor.stator.height_m,
               boost::test_tools::tolerance(1e-14));
  }
  BOOST_TEST(d.harmonics[0].strip_material_beam_hz[0] / d.harmonics[0].strip_branch_hz - 1 > 0.35);
  BOOST_TEST(d.shear_coefficient == 10 * 1.34 / (12 + 11 * 0.34), boost::test_tools::tolerance(1e-14));
  const nlohmann::json j = dispersion_json(d);
  BOOST_TEST(j["harmonics"][0]["strip_material_beams"]["timoshenko_vs_strip"].get<double>() ==
             d.harmonics[0].strip_material_beam_hz[3] / d.harmonics[0].strip_branch_hz - 1);
  // plane strain: the strip and its beams both stiffen by 1 / (1 - nu^2) in bending
  const DispersionDiagnostics e = dispersion_diagnostics(scene_with({{"models.fem.plane_condition", "strain"}}), 1);
  BOOST_TEST(e.harmonics[0].strip_material_beam_hz[0] / d.harmonics[0].strip_material_beam_hz[0] ==
               std::sqrt(1 / (1 - 0.34 * 0.34)), boost::test_tools::tolerance(1e-4)); // k_s: 4e-5
  BOOST_TEST(std::abs(e.harmonics[0].strip_material_beam_hz[3] / e.harmonics[0].strip_branch_hz - 1) < 0.015);
}

BOOST_AUTO_TEST_CASE(markdown_table_has_a_row_per_harmonic)
{
  const DispersionDiagnostics d = dispersion_diagnostics(scene_with(), 3);
  nlohmann::json modal = {{"f_free_hz", 1.0}, {"dispersion", dispersion_json(d)}};
  modal["dispersion"]["harmonics_requested"] = 16;
  const std::string md = usm::compare::dispersion_markdown(modal);
  std::cout << md;
  BOOST_TEST(md.find("| n | nk [1/m] | n f [kHz] | excitation weight | beam branch [kHz] | distance | "
                     "beam K_dyn/K_static | strip branch [kHz] | distance | strip ratio | flag |") != std::string::npos);
  for (const DispersionHarmonic &h : d.harmonics)
    BOOST_TEST(md.find(fmt::format("| {} | {:.1f} |", h.n, h.wavenumber_1_m)) != std::string::npos);
  std::string flagged;
  for (const unsigned int n : d.flagged)
    flagged += (flagged.empty() ? "" : ", ") + std::to_string(n);
  BOOST_TEST(md.find("Flagged harmonics: " + (flagged.empty() ? std::string("none") : flagged) + ".") != std::string::npos);
  BOOST_TEST(md.find("Computed up to n = 3 of the N = 16 harmonics.") != std::string::npos);
  BOOST_TEST(md.find(fmt::format("the strip's shear and Rayleigh speeds are {:.1f} and {:.1f} m/s", d.strip_waves.shear_m_s,
                                 d.strip_waves.rayleigh_m_s)) != std::string::npos);
  BOOST_TEST(md.find("| n | n k h_s | strip branch [kHz] | Bernoulli-Euler [kHz] | rotary inertia | shear | Timoshenko |") !=
             std::string::npos);
  BOOST_TEST(md.find("At n = 1 the Bernoulli-Euler beam lies ") != std::string::npos);
  BOOST_TEST(usm::compare::dispersion_markdown(nlohmann::json{{"f_free_hz", 1.0}}).empty());
  const std::string failed = usm::compare::dispersion_markdown({{"converged", false}, {"error", "SLEPc gave up"}});
  BOOST_TEST(failed.find("not computed (—): SLEPc gave up") != std::string::npos);
}

// The summary table's verdicts (comparisons/src/comparison_table.cpp): a FE-reduced difference
// within the two error bars agrees within discretisation error, beyond them it is graded and marked
// so, without bars it says so; a FE turning point is not compared with a reduced branch end that is
// none. The model summaries here are written by hand: the rule, not a run, is under test.
#define BOOST_TEST_MODULE comparison_table
#include "harness_rooms.h"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>
#include <string>

using nlohmann::json;

namespace
{
/// The summary table of hand-written model summaries on the reference scene.
json rows(const json &reduced, const json &fem)
{
  const usm::Scene                     scene = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
  usm::compare::rooms::SceneRunState st(scene, usm::compare::Options{});
  st.reduced = reduced;
  st.fem     = fem;
  return usm::compare::rooms::comparison_rows(st);
}

const json &row(const json &table, const std::string &quantity)
{
  for (const auto &r : table)
    if (r["quantity"] == quantity)
      return r;
  BOOST_FAIL("no row '" + quantity + "'");
  return table; // not reached
}

std::string verdict(const json &r) { return r["verdict_fem_vs_reduced"].is_string() ? r["verdict_fem_vs_reduced"].get<std::string>() : ""; }
} // namespace

BOOST_AUTO_TEST_CASE(a_difference_within_the_bars_agrees_and_beyond_them_is_graded)
{
  const json reduced{{"normal_contact",
                      {{"converged", true}, {"alpha", 0.25}, {"alpha_error_estimate", 0.01}, {"b_m", 3.3e-3},
                       {"b_m_error_estimate", 1e-6}, {"c_m", 2.7e-3}, {"stator_peak_m", 2e-6}, {"stator_amplitude_m", 2e-6},
                       {"moment_amplitude_n", -0.05}}}};
  const json fem{{"normal_contact",
                  {{"converged", true}, {"alpha", 0.255}, {"alpha_error_estimate", 0.001}, {"b_m", 3.4e-3},
                   {"b_m_error_estimate", 1e-6}, {"c_m", 2.0e-3}, {"stator_peak_m", 3e-6}, {"stator_amplitude_m", 2e-6},
                   {"moment_amplitude_n", 1.4}}}};
  const json t = rows(reduced, fem);
  // |0.255 - 0.25| = 0.005 <= 0.01 + 0.001
  BOOST_TEST(verdict(row(t, "contact fraction alpha (operating point)")) == "agrees within discretisation error");
  BOOST_TEST(row(t, "contact fraction alpha (operating point)")["combined_error_estimate"].get<double>() == 0.011,
             boost::test_tools::tolerance(1e-12));
  // 3 % apart, bars of 1e-6 m: graded, beyond the bars
  BOOST_TEST(verdict(row(t, "contact end b")) == "close (beyond the error bars)");
  // no bar on either side: graded, and it says there is none
  BOOST_TEST(verdict(row(t, "contact begin c")) == "differs (no error bar)");
}

BOOST_AUTO_TEST_CASE(a_turning_point_is_not_compared_with_a_branch_end_that_is_none)
{
  const json reduced{{"resonance",
                      {{"converged", true}, {"sweep_down_jump_hz", 41995.0}, {"sweep_down_end", "amplitude diverges"},
                       {"sweep_up_jump_hz", 42489.6}, {"sweep_up_jump_hz_error_estimate", 0.03}, {"sweep_up_end", "turning point"}}}};
  json fem{{"resonance",
            {{"converged", true}, {"sweep_down_jump_hz", 51998.6}, {"sweep_down_jump_hz_error_estimate", 1.0},
             {"sweep_up_jump_hz", 42494.7}, {"sweep_up_jump_hz_error_estimate", 1.9}}}};
  json t = rows(reduced, fem);
  BOOST_TEST(verdict(row(t, "sweep-down jump frequency")).rfind("not comparable", 0) == 0u);
  // both turning points: compared with the bars (5.1 Hz apart, bars 1.93 Hz)
  BOOST_TEST(verdict(row(t, "sweep-up jump frequency")) == "agrees (beyond the error bars)");
  fem["resonance"]["sweep_up_jump_hz_error_estimate"] = 6.0;
  t = rows(reduced, fem);
  BOOST_TEST(verdict(row(t, "sweep-up jump frequency")) == "agrees within discretisation error");
  // the reduced sweep down ends at a turning point too (a stator with loss): compared
  json turning                                 = reduced;
  turning["resonance"]["sweep_down_end"]       = "turning point";
  t                                            = rows(turning, fem);
  BOOST_TEST(verdict(row(t, "sweep-down jump frequency")) == "differs (beyond the error bars)");
  // no FE jump: nothing to compare, the row keeps the reduced-vs-paper verdict only
  fem["resonance"]["sweep_down_jump_hz"] = nullptr;
  t                                      = rows(reduced, fem);
  BOOST_TEST(row(t, "sweep-down jump frequency")["verdict_fem_vs_reduced"].is_null());
  BOOST_TEST(row(t, "sweep-down jump frequency")["verdict_reduced_vs_paper"] == "agrees");
}

// The error-bar section of a calibrated scene says that the planar members held the scene's factor
// and shows each planar bar's two parts (the held-factor family's and the calibration's).
BOOST_AUTO_TEST_CASE(a_calibrated_scene_shows_both_parts_of_its_bars)
{
  const json q{{"values", {42493.24, 42494.71, 42494.76}}, {"family", "p2 32x8, p2 64x16 (reported), p2 128x32"},
               {"reported_member", 1}, {"behaviour", "monotone_above_formal"}, {"observed_order", 4.8},
               {"error_estimate", 3.53}, {"held_factor_error_estimate", 1.90}, {"calibration_part", 1.63}};
  const json f{{"values", {47439.16, 47439.86, 47439.90}}, {"family", "p2 32x8, p2 64x16 (reported), p2 128x32"},
               {"reported_member", 1}, {"behaviour", "monotone"}, {"observed_order", 4.0}, {"error_estimate", 0.057}};
  const json cal{{"held_modulus_factor", 0.5819651},
                 {"factor_estimate", {{"values", {0.5817968, 0.5819651, 0.5819754}}, {"observed_order", 4.03}, {"error_estimate", 1.37e-5}}},
                 {"factor_step", 5.8e-5},
                 {"sensitivity", {{"resonance/sweep_up_jump_hz", -118592.0}}},
                 {"wall_time_s", 26.0}};
  json r{{"error_estimates",
          {{"fem", {{"quantities", {{"resonance/sweep_up_jump_hz", q}, {"modal/f_full_contact_hz", f}}}, {"modulus_calibration_error", cal}}}}}};
  const std::string md = usm::compare::rooms::error_bars_section(r);
  BOOST_TEST_MESSAGE(md);
  BOOST_TEST(md.find("hold the factor calibrated on the scene's mesh, 0.5819651") != std::string::npos);
  BOOST_TEST(md.find("0.5817968, 0.5819651, 0.5819754") != std::string::npos);
  BOOST_TEST(md.find("| resonance/sweep_up_jump_hz | 1.9 | -1.19e+05 | 1.6 | 3.5 |") != std::string::npos);
  // a frequency of the periodic cell has no calibration part: no row in the parts' table
  BOOST_TEST(md.find("\n| modal/f_full_contact_hz | ") == std::string::npos);
  BOOST_TEST(md.find("Not available") == std::string::npos);
  // no calibration: no such paragraph
  r["error_estimates"]["fem"].erase("modulus_calibration_error");
  BOOST_TEST(usm::compare::rooms::error_bars_section(r).find("held-factor") == std::string::npos);
}

BOOST_AUTO_TEST_CASE(relative_changes_keep_the_sign_of_the_decomposition_for_negative_speeds)
{
  // The summary rows and the decomposition use one relative change, (x - y) / y: a reduced no-load
  // speed of -0.405 m/s against the paper's -0.47 m/s is 13.8 % slower and reads -13.8 % (the
  // table once read +13.8 % there, with (x - y)/|y|, while the decomposition's + meant faster).
  const json reduced{{"speed_force", {{"converged", true}, {"no_load_speed_m_s", -0.405}, {"stall_force_n", 90.0}}}};
  const json fem{{"speed_force",
                  {{"converged", true}, {"no_load_speed_m_s", -0.6075}, {"stall_force_n", 90.0},
                   {"stator_surface_speed_peak_m_s", 0.82}, {"beam_surface_speed_peak_m_s", 0.41},
                   {"decoupled", {{"no_load_speed_m_s", -0.59}}}}}};
  const json t = rows(reduced, fem);
  const json &r = row(t, "no-load speed (operating point)");
  BOOST_TEST(r["reduced_vs_paper"].get<double>() == (-0.405 + 0.47) / -0.47, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(r["reduced_vs_paper"].get<double>() < 0);
  BOOST_TEST(r["fem_vs_reduced"].get<double>() == 0.5, boost::test_tools::tolerance(1e-12)); // 50 % faster
  BOOST_TEST(r["fem_vs_reduced"].get<double>() == usm::compare::support::relative_change(-0.6075, -0.405));
}

BOOST_AUTO_TEST_CASE(the_audit_names_the_thickness_effects_of_the_frequency)
{
  // assumption 1's note reads the dispersion diagnostics' beams of the strip's material at n = 1
  const usm::Scene scene = usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json");
  json fem{{"modal", {{"dispersion", {{"harmonics", json::array()}}}}}};
  BOOST_TEST(usm::compare::rooms::thickness_effects_note(fem, scene).empty());
  fem["modal"]["dispersion"]["harmonics"].push_back(
    {{"n", 1},
     {"strip_material_beams",
      {{"bernoulli_euler_vs_strip", 0.3922}, {"rotary_inertia_vs_strip", 0.2418}, {"shear_vs_strip", 0.0354}, {"timoshenko_vs_strip", -0.0053}}}});
  const std::string frequency = "; frequency, one thickness effect at a time (beams of the strip's material at k): "
                                "Bernoulli-Euler +39.2 %, rotary inertia alone +24.2 %, shear alone +3.5 %, Timoshenko "
                                "-0.5 % from the strip's branch";
  BOOST_TEST(usm::compare::rooms::thickness_effects_note(fem, scene) == frequency);
  // and the contact surface: the FE top's first harmonic over the mid-plane's beside the first-order
  // Poisson thinning of the reference stator (nu 0.34, k h_s = 1.756: 1 - 0.34 * 1.756^2 / 8 = 0.86894)
  fem["normal_contact"] = {{"stator_top_amplitude_m", 1.85751e-6}, {"stator_amplitude_m", 2e-6}};
  BOOST_TEST(usm::compare::rooms::thickness_effects_note(fem, scene) ==
             frequency + "; contact surface: the FE stator top's first harmonic is 0.92876 of the mid-plane's (the beam: 1; "
                         "first-order Poisson thinning 1 - nu (k h_s)^2/8 = 0.86894)");
}

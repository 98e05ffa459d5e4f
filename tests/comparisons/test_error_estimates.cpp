// The FE error bars (issue 11): isotropic refinement shows the order the method should have, and
// the estimate of a coarse mesh covers its error against a much finer mesh (an answer the
// estimate did not use).
#define BOOST_TEST_MODULE error_estimates
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/fem_convergence.hpp>
#include <usm/convergence.hpp>
#include <usm/fem/modal.hpp>
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/planar.hpp>
#include <usm/reduced/normal_contact.hpp>
#include <usm/reduced/studies.hpp>

#include "../support/parallel_fixture.hpp"

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <tuple>

using nlohmann::json;


namespace
{

/// The reference scene's JSON (comparisons/scenes/reference.json), to be changed by a test.
json reference_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  return j;
}

/// The reference scene, first-harmonic excitation, point layer, rigid rotor, plane stress.
usm::Scene cheap_scene(int cells, int stator_cells, int degree = 2)
{
  json j = reference_json();
  j["models"].erase("reduced");
  j["models"]["fem"] = {{"degree", degree},
                        {"cells_per_wavelength", cells},
                        {"stator_cells_through_height", stator_cells},
                        {"plane_condition", "stress"},
                        {"layer_model", "foundation"}};
  j["operating_point"]["excitation"] = "first_harmonic";
  j["studies"]                       = {{"normal_contact", json::object()}};
  return usm::parse_scene(j.dump(), "test-scene.json");
}

double contact_begin(const usm::Scene &s)
{
  usm::fem::SolveOptions o;
  o.verbose    = false;
  const auto r = usm::fem::solve_normal_contact(s, o);
  BOOST_REQUIRE_MESSAGE(r.converged, r.failure);
  return r.c_m;
}
} // namespace

using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

BOOST_AUTO_TEST_CASE(coarsening_and_refining_keep_the_aspect_ratio)
{
  const usm::Scene s = cheap_scene(64, 16);
  const usm::Scene c = usm::compare::coarsened_fem_mesh(s, 2);
  BOOST_TEST(c.fem->cells_per_wavelength == 16);
  BOOST_TEST(c.fem->stator_cells_through_height == 4);
  const usm::Scene f = usm::compare::refined_fem_mesh(c, 2);
  BOOST_TEST(f.fem->cells_per_wavelength == 64);
  BOOST_TEST(f.fem->stator_cells_through_height == 16);
  // a count that 2^level does not divide cannot be coarsened by 2 in every direction
  BOOST_CHECK_THROW(usm::compare::coarsened_fem_mesh(cheap_scene(64, 6), 2), usm::SceneError);
}

BOOST_AUTO_TEST_CASE(isotropic_refinement_gives_order_two_for_c_with_q2)
{
  // 16x4, 32x8, 64x16 cells: the contact force has a kink at the zone ends, so c converges
  // like h^2 whatever the degree (formulation §5)
  std::vector<double> c;
  for (int level = 0; level < 3; ++level)
    c.push_back(contact_begin(cheap_scene(16 << level, 4 << level)));
  const auto e = usm::estimate_discretisation_error(c, 2.0);
  BOOST_TEST_MESSAGE("c: " << c[0] << " " << c[1] << " " << c[2] << ", observed order " << e.observed_order);
  BOOST_TEST(e.behaviour == "monotone");
  BOOST_TEST(e.observed_order > 1.5);
  BOOST_TEST(e.observed_order < 3.5);
}

BOOST_AUTO_TEST_CASE(coarse_error_estimate_covers_the_error_against_a_much_finer_mesh)
{
  // estimate for 32x8 from 8x2, 16x4, 32x8; truth from 128x32 (16 times the cells of 32x8)
  std::vector<double> c;
  for (int level = 0; level < 3; ++level)
    c.push_back(contact_begin(cheap_scene(8 << level, 2 << level)));
  const double fine     = contact_begin(cheap_scene(128, 32));
  const auto   e        = usm::estimate_discretisation_error(c, 2.0);
  const double true_err = std::abs(c.back() - fine);
  BOOST_TEST_MESSAGE("estimate " << e.error.back() << " true error " << true_err << " (" << e.behaviour << ", order "
                                 << e.observed_order << ")");
  BOOST_TEST(true_err <= e.error.back());
  // and it is an estimate, not a blanket: within a factor 10 of the truth
  BOOST_TEST(e.error.back() <= 10 * true_err);
}

BOOST_AUTO_TEST_CASE(motor_force_estimate_covers_the_error_against_a_mesh_refined_at_the_entry)
{
  // F_motor converges at order ~1 on uniform meshes: the normal dashpot makes F_N singular where the
  // layer enters (docs/x_damping.md). The study's estimate for p3 128 x 32 (from 32 x 8 ... 128 x 32,
  // the reference scene at a mid-curve speed) against a mesh refined at the entry instead: 64 x 16
  // with its x-vertices graded towards x = c (x_focus_m, power 2) and the stator's top cell 1/50
  // of its bottom one (docs/x_damping.md section 6: within 1e-4 of the same grading on 128 x 32).
  json j = reference_json();
  j["models"].erase("reduced");
  j["models"]["fem"]["degree"]              = 3;
  j["operating_point"]["rotor_speed_m_s"]   = -0.3011066301769623;
  usm::fem::SolveOptions o;
  o.verbose = false;
  auto motor_force = [&](const json &scene, double *c_m = nullptr) {
    const auto r = usm::fem::operating_point_study(usm::parse_scene(scene.dump(), "test-scene.json"), o);
    BOOST_REQUIRE_MESSAGE(r.converged, r.failure);
    if (c_m)
      *c_m = r.c_m;
    return r.tangential.motor_force_n;
  };
  std::vector<double> f;
  double              c = NAN;
  for (int level = 0; level < 3; ++level)
  {
    j["models"]["fem"]["cells_per_wavelength"]        = 32 << level;
    j["models"]["fem"]["stator_cells_through_height"] = 8 << level;
    f.push_back(motor_force(j, &c));
  }
  const auto e = usm::estimate_discretisation_error(f, 2.0, usm::fe_estimate_settings(usm::FeQuantity::contact, 3));
  j["models"]["fem"]["cells_per_wavelength"]        = 64;
  j["models"]["fem"]["stator_cells_through_height"] = 16;
  j["models"]["fem"]["x_focus_m"]                   = {c};
  j["models"]["fem"]["stator_top_cell_ratio"]       = 0.02;
  const double refined  = motor_force(j);
  const double true_err = std::abs(f.back() - refined);
  BOOST_TEST_MESSAGE("F_motor " << f[0] << " " << f[1] << " " << f[2] << " (" << e.behaviour << ", order " << e.observed_order
                                << "), estimate " << e.error.back() << "; refined at the entry " << refined << ", difference "
                                << true_err);
  BOOST_TEST(e.behaviour == "monotone");
  BOOST_TEST(true_err <= e.error.back());
  BOOST_TEST(e.error.back() <= 10 * true_err); // an estimate, not a blanket
}

BOOST_AUTO_TEST_CASE(fem_estimates_are_written_beside_the_values)
{
  json summary{{"normal_contact", {{"c_m", 1.0}}}};
  json est{{"quantities", {{"normal_contact/c_m", usm::compare::estimate_json({1.1, 1.025, 1.00625}, "test", 2)}}}};
  usm::compare::attach_error_estimates(summary, est);
  BOOST_TEST(summary["normal_contact"].contains("c_m_error_estimate"));
  BOOST_TEST(summary["normal_contact"]["c_m_error_estimate"].get<double>() == 1.25 * 0.01875 / 3.0, // GCI: F_s |f_3 - f_2| / (r^p - 1)
             boost::test_tools::tolerance(1e-9));
}

// The paper's decoupled FE no-load speed (F_T not fed back) carries the bar of its own mesh family:
// its members are the decoupled curves on the coarsened and the refined mesh, and the bar of 32 x 8
// covers its error against 128 x 32 (a mesh outside the family). The bar is wide here (measured:
// 0.024 m/s against an error of 1.0e-3 m/s): the 16 x 4 member is not yet asymptotic, the family
// reads as "monotone_above_formal" and its bar is bounded by the family's range.
BOOST_AUTO_TEST_CASE(decoupled_no_load_speed_estimate_covers_the_error_against_a_much_finer_mesh)
{
  auto scene = [](int cells, int stator_cells) {
    json j = reference_json();
    j["models"].erase("reduced");
    j["models"]["fem"] = {{"degree", 2}, {"cells_per_wavelength", cells}, {"stator_cells_through_height", stator_cells},
                          {"plane_condition", "stress"}, {"layer_model", "foundation"}};
    j["studies"]       = {{"speed_force", {{"points", 2}}}, {"coupling", json::object()}};
    return usm::parse_scene(j.dump(), "test-scene.json");
  };
  usm::fem::SolveOptions o;
  o.verbose = false;
  auto decoupled = [&](const usm::Scene &s) {
    usm::Scene d                = s;
    d.fem->tangential_coupling = false;
    const auto r                = usm::fem::speed_force_study(d, o, 2, 1.0);
    BOOST_REQUIRE_MESSAGE(r.converged && r.drives_at_stall, r.failure);
    return r.no_load_speed_m_s;
  };
  const usm::Scene s  = scene(32, 8);
  const auto       sf = usm::fem::speed_force_study(s, o, 2, 1.0);
  BOOST_REQUIRE_MESSAGE(sf.converged && sf.drives_at_stall, sf.failure);
  const double v = decoupled(s);
  json         fem{{"speed_force",
                    {{"converged", true}, {"stall_force_n", sf.stall_force_n}, {"no_load_speed_m_s", sf.no_load_speed_m_s},
                     {"stator_surface_speed_peak_m_s", sf.points.front().tangential.stator_surface_speed_peak_m_s},
                     {"decoupled", {{"converged", true}, {"no_load_speed_m_s", v}}}}}};
  const json est = usm::compare::fem_error_estimates(s, fem, nullptr, o)["quantities"];
  BOOST_TEST_REQUIRE(est.contains("speed_force/decoupled/no_load_speed_m_s"));
  const json &e = est["speed_force/decoupled/no_load_speed_m_s"];
  BOOST_TEST(e["values"][0].get<double>() == decoupled(scene(16, 4)));
  BOOST_TEST(e["values"][1].get<double>() == v);
  const double bar = e["error_estimate"].get<double>(), truth = decoupled(scene(128, 32));
  BOOST_TEST_MESSAGE("decoupled no-load speed " << e["values"].dump() << " (" << e["behaviour"] << "), bar " << bar
                                                << "; 128 x 32: " << truth << ", difference " << std::abs(v - truth));
  BOOST_TEST(std::abs(v - truth) <= bar);
  // the refined member lies between the reported value and the much finer mesh's (monotone)
  const double refined = e["values"][2].get<double>();
  BOOST_TEST((refined - v) * (truth - refined) > 0);
  // written beside the value, in the decoupled section
  json summary = fem;
  usm::compare::attach_error_estimates(summary, json{{"quantities", est}});
  BOOST_TEST(summary["speed_force"]["decoupled"]["no_load_speed_m_s_error_estimate"].get<double>() == bar);
}

// The FE jump frequencies carry the bar of the mesh family (the resonance's mesh coarsened and
// refined by 2 in every direction), each member's sweep traced only to its first turning point, and
// only where the scene's sweep has a jump. On the calibrated scene (modulus calibrated to the beam's
// free frequency: the sweep up jumps at a fold near 42.5 kHz, the sweep down has no turning point)
// the members hold the factor calibrated on the scene's mesh, and the bar adds the calibration's
// mesh error times the jump's sensitivity to the factor. The bar of a coarse mesh covers its error
// against a much finer one calibrated on its own mesh (a sweep the estimate did not use).
BOOST_AUTO_TEST_CASE(fem_jump_frequency_estimate_covers_the_error_against_a_much_finer_mesh)
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/calibrated.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"].erase("reduced");
  j["studies"] = {{"resonance", j["studies"]["resonance"]}};
  // the scene as given (models.fem.modulus_calibration = free_frequency) on an n x n/4 mesh
  auto given = [&](int cells) {
    json q                                              = j;
    q["models"]["fem"]["cells_per_wavelength"]           = cells;
    q["models"]["fem"]["resonance_cells_per_wavelength"] = cells;
    q["models"]["fem"]["stator_cells_through_height"]    = cells / 4;
    return usm::parse_scene(q.dump(), "calibrated-test-scene.json");
  };
  // as the programs run it: the factor calibrated on the scene's own mesh
  auto calibrated = [](const usm::Scene &s) { return usm::fem::with_calibrated_modulus(s, usm::fem::beam_free_frequency_hz(s)); };
  auto holding    = [](usm::Scene s, const double factor) {
    s.motor.stator.modulus_factor    = factor;
    s.fem->modulus_calibration       = "none";
    return s;
  };
  usm::fem::SolveOptions o;
  o.verbose = false;
  // the scene n x n/4, its members n/2 x n/8 and 2n x n/2, the finer mesh 4n x n. Stop 29
  // (members calibrated on their own meshes, estimated as one family) measured 45880, 42823,
  // 42514 Hz on 8 x 2, 16 x 4, 32 x 8, a bar of 4208 Hz against an error of 329 Hz.
  const int        n = 16;
  const usm::Scene s = given(n), scene_run = calibrated(s);
  const double     factor = scene_run.motor.stator.modulus_factor;
  // the scene's resonance as runs.cpp computes it (the four traces)
  const auto rr = usm::fem::resonance_study(scene_run, o);
  BOOST_REQUIRE_MESSAGE(rr.converged, rr.failure);
  BOOST_REQUIRE(std::isfinite(rr.sweep_up_jump_hz)); // the check has teeth: there is a jump
  BOOST_TEST(std::isnan(rr.sweep_down_jump_hz));
  json fem{{"resonance", {{"converged", true}, {"sweep_up_jump_hz", rr.sweep_up_jump_hz}, {"sweep_down_jump_hz", nullptr}}}};
  const json  out = usm::compare::fem_error_estimates(s, fem, nullptr, o);
  const json &est = out["quantities"];
  BOOST_TEST(!est.contains("resonance/sweep_down_jump_hz")); // no jump in the scene: no member swept down
  BOOST_TEST_REQUIRE(est.contains("resonance/sweep_up_jump_hz"));
  const json &e = est["resonance/sweep_up_jump_hz"];
  // the factor's family: calibrated on the coarse, the scene's and the fine mesh
  const usm::Scene fine_scene = calibrated(given(4 * n));
  const double     f_coarse = calibrated(given(n / 2)).motor.stator.modulus_factor,
               f_fine   = calibrated(given(2 * n)).motor.stator.modulus_factor;
  BOOST_TEST_REQUIRE(out["member_modulus_factors"].size() == 2u);
  BOOST_TEST(out["member_modulus_factors"][0].get<double>() == f_coarse);
  BOOST_TEST(out["member_modulus_factors"][1].get<double>() == f_fine);
  const json &cal = out["modulus_calibration_error"];
  BOOST_TEST(cal["held_modulus_factor"].get<double>() == factor);
  BOOST_TEST(cal["factor_estimate"]["values"] == json({f_coarse, factor, f_fine}));
  // the members hold the scene's factor; the coarse member is the whole resonance study's jump
  // on that mesh (four traces, not the sweep alone)
  const auto coarse = usm::fem::resonance_study(holding(given(n / 2), factor), o);
  BOOST_REQUIRE(coarse.converged);
  BOOST_TEST(e["values"][0].get<double>() == coarse.sweep_up_jump_hz);
  BOOST_TEST(e["values"][1].get<double>() == rr.sweep_up_jump_hz);
  // the sensitivity: the scene's sweep again at the factor moved by 1e-4
  const double step  = cal["factor_step"].get<double>();
  const auto   moved = usm::fem::jump_frequencies_study(holding(s, factor * (1 + 1e-4)), true, false, o);
  BOOST_REQUIRE(moved.converged);
  const double sensitivity = (moved.sweep_up_jump_hz - rr.sweep_up_jump_hz) / step;
  BOOST_TEST(step == 1e-4 * factor);
  BOOST_TEST(cal["sensitivity"]["resonance/sweep_up_jump_hz"].get<double>() == sensitivity);
  const double e_f  = cal["factor_estimate"]["error_estimate"].get<double>();
  const double part = std::abs(sensitivity) * e_f;
  BOOST_TEST(e["calibration_part"].get<double>() == part);
  BOOST_TEST(e["error_estimate"].get<double>() == e["held_factor_error_estimate"].get<double>() + part);
  // the factor's own bar covers its error against the much finer mesh
  BOOST_TEST(std::abs(factor - fine_scene.motor.stator.modulus_factor) <= e_f);
  const auto fine = usm::fem::jump_frequencies_study(fine_scene, true, false, o);
  BOOST_REQUIRE(fine.converged);
  const double bar = e["error_estimate"].get<double>(), truth = fine.sweep_up_jump_hz;
  BOOST_TEST_MESSAGE("FE sweep-up jump " << e["values"].dump() << " Hz (" << e["behaviour"] << ", order " << e["observed_order"]
                                         << "), held-factor bar " << e["held_factor_error_estimate"] << " Hz, calibration part "
                                         << part << " Hz (dq/df " << sensitivity << " Hz, e_f " << e_f << "), bar " << bar << " Hz; "
                                         << 4 * n << " x " << n << ": " << truth << " Hz, difference "
                                         << std::abs(rr.sweep_up_jump_hz - truth) << " Hz; factors "
                                         << cal["factor_estimate"]["values"].dump() << ", " << fine_scene.motor.stator.modulus_factor
                                         << " on the finer mesh; members' sweeps " << out["jump_frequencies_wall_time_s"] << " s");
  BOOST_TEST(std::isfinite(bar));
  BOOST_TEST(std::abs(rr.sweep_up_jump_hz - truth) <= bar);
  // written beside the value
  json summary = fem;
  usm::compare::attach_error_estimates(summary, out);
  BOOST_TEST(summary["resonance"]["sweep_up_jump_hz_error_estimate"].get<double>() == bar);
}

// The reduced model's App. B reference state and the stator's peak carry the bar of the N family
// (N, 2N, 4N), and that bar covers the error of N against 16 N (an answer the estimate did not use).
BOOST_AUTO_TEST_CASE(reduced_reference_state_estimate_covers_the_error_against_16_n)
{
  json j = reference_json();
  const usm::Scene scene = usm::parse_scene(j.dump(), "reference.json");
  const int        N     = scene.reduced->harmonics;
  const auto       at    = [&](int n) { return usm::reduced::reference_state(scene, n); };
  const auto       peak  = [&](int n) {
    const usm::reduced::NormalContactModel m(scene, n);
    return m.stator_peak(m.solve());
  };
  const auto r = at(N);
  const usm::reduced::NormalContactModel m(scene, N);
  const usm::reduced::NormalSolution     s = m.solve();
  json reduced{{"normal_contact", {{"c_m", s.c}, {"b_m", s.b}, {"alpha", s.alpha(scene.motor.wavelength_m)},
                                   {"moment_amplitude_n", s.moment_amplitude}, {"stator_peak_m", m.stator_peak(s)}}},
               {"reference_state", {{"c_star_m", r.c_star_m}, {"w_s_at_c_star_m", r.w_s_at_c_star_m},
                                    {"v_r_ref_m_s", r.v_r_ref_eq_b1}, {"v_r_pure_stick_m_s", r.v_r_pure_stick},
                                    {"stall_force_n", r.stall_force_n}}}};
  const json est = usm::compare::reduced_error_estimates(scene, reduced, nullptr)["quantities"];
  const auto fine = at(16 * N);
  for (const auto &[key, truth] : {std::pair{"reference_state/c_star_m", fine.c_star_m},
                                   std::pair{"reference_state/w_s_at_c_star_m", fine.w_s_at_c_star_m},
                                   std::pair{"reference_state/v_r_pure_stick_m_s", fine.v_r_pure_stick},
                                   std::pair{"normal_contact/stator_peak_m", peak(16 * N)}})
  {
    BOOST_TEST_REQUIRE(est.contains(key), key);
    const json  &q      = est[key];
    const double value  = q["values"][0].get<double>(), bar = q["error_estimate"].get<double>();
    BOOST_TEST_MESSAGE(key << ": " << q["values"].dump() << " bar " << bar << ", error against 16 N " << std::abs(value - truth));
    BOOST_TEST(q["values"].size() == 3u);
    BOOST_TEST(std::isfinite(bar));
    BOOST_TEST(std::abs(value - truth) <= bar, key << ": error " << std::abs(value - truth) << " > bar " << bar);
  }
  BOOST_TEST(est["reference_state/c_star_m"]["values"][1].get<double>() == at(2 * N).c_star_m);
  BOOST_TEST(est["normal_contact/stator_peak_m"]["values"][2].get<double>() == peak(4 * N));
}

// The reduced jump frequencies carry the bar of the N family (N, 2N, 4N) where the sweep ends at a
// turning point, and that bar covers the error of N against 8 N (a curve the estimate did not
// use); a sweep that ends otherwise (its last step's place is the step's, not N's) has no bar.
BOOST_AUTO_TEST_CASE(reduced_jump_frequency_estimate_covers_the_error_against_8_n)
{
  json j = reference_json();
  const usm::Scene scene = usm::parse_scene(j.dump(), "reference.json");
  BOOST_REQUIRE(scene.studies.resonance);
  const auto &q     = *scene.studies.resonance;
  const int   N     = scene.reduced->harmonics;
  const auto  curve = [&](int n) {
    return usm::reduced::resonance_curve(scene, n, q.frequency_min_hz, q.frequency_max_hz, q.max_steps, q.step, false);
  };
  const auto c    = curve(N);
  auto       hz   = [](const std::optional<double> &f) { return f ? json(*f) : json(nullptr); };
  json reduced{{"resonance", {{"sweep_down_jump_hz", hz(c.sweep_down_jump_hz)}, {"sweep_down_end", c.sweep_down_end},
                              {"sweep_up_jump_hz", hz(c.sweep_up_jump_hz)}, {"sweep_up_end", c.sweep_up_end}}}};
  const json est = usm::compare::reduced_error_estimates(scene, reduced, nullptr)["quantities"];
  BOOST_TEST(est.size() == 2u); // only what the summary holds is estimated
  const auto fine = curve(8 * N), twice = curve(2 * N);
  int        turning_points = 0;
  for (const auto &[key, end, end_2n, at_n, at_2n, at_8n] :
       {std::tuple{"resonance/sweep_down_jump_hz", c.sweep_down_end, twice.sweep_down_end, c.sweep_down_jump_hz,
                   twice.sweep_down_jump_hz, fine.sweep_down_jump_hz},
        std::tuple{"resonance/sweep_up_jump_hz", c.sweep_up_end, twice.sweep_up_end, c.sweep_up_jump_hz, twice.sweep_up_jump_hz,
                   fine.sweep_up_jump_hz}})
  {
    BOOST_TEST_REQUIRE(est.contains(key), key);
    const json &e = est[key];
    BOOST_TEST_MESSAGE(key << " (" << end << "): " << e["values"].dump() << " bar " << e["error_estimate"].dump() << ", 8 N "
                           << (at_8n ? *at_8n : NAN));
    BOOST_TEST(e["values"].size() == 3u);
    if (end != "turning point")
    {
      BOOST_TEST(e["values"][0].is_null(), key << ": a sweep that does not end at a turning point has no member value");
      BOOST_TEST(e["error_estimate"].is_null());
      continue;
    }
    ++turning_points;
    BOOST_REQUIRE(at_n && at_8n);
    BOOST_TEST(e["values"][0].get<double>() == *at_n);
    if (end_2n == "turning point") // the member is the reduced model's own curve at 2 N
      BOOST_TEST(e["values"][1].get<double>() == *at_2n);
    else
      BOOST_TEST(e["values"][1].is_null());
    const double bar = e["error_estimate"].get<double>();
    BOOST_TEST(std::isfinite(bar));
    BOOST_TEST(std::abs(*at_n - *at_8n) <= bar, key << ": error " << std::abs(*at_n - *at_8n) << " > bar " << bar);
  }
  BOOST_TEST(turning_points >= 1); // the reference scene's sweeps jump at a turning point: the check has teeth
  // a resonance study that did not converge holds only its failure: its jumps read as NaN, no bar
  const json failed{{"resonance", {{"converged", false}, {"error", "test: not converged"}}}};
  const json none = usm::compare::reduced_error_estimates(scene, failed, nullptr)["quantities"];
  for (const char *key : {"resonance/sweep_down_jump_hz", "resonance/sweep_up_jump_hz"})
  {
    BOOST_TEST_REQUIRE(none.contains(key), key);
    BOOST_TEST(none[key]["values"][0].is_null());
    BOOST_TEST(none[key]["error_estimate"].is_null());
  }
}

BOOST_AUTO_TEST_CASE(order_cause_changes_only_the_normal_damping)
{
  // the convergence study's one-change family: the same meshes as the study's finest three of its
  // highest degree, the layer's normal dashpot removed (d_z = 0, d_x kept); every row is a solve the
  // test repeats on its own
  const usm::Scene s = cheap_scene(16, 4);
  BOOST_REQUIRE(s.motor.layer.loss_tangent > 0);
  BOOST_REQUIRE(s.motor.layer.normal_damping_factor > 0);
  usm::StudySettings::FemConvergence q{8, 2, 3, {2}, 1000000, {}};
  usm::fem::SolveOptions o;
  o.verbose      = false;
  const json out = usm::compare::fem_convergence_study(s, q, NAN, "", nullptr, o);
  BOOST_REQUIRE(out["order_cause"].is_object());
  const json &oc = out["order_cause"];
  BOOST_TEST(oc["degree"].get<int>() == 2);
  const json &b = oc["quantities"]["b_m"], &c = oc["quantities"]["c_m"], &jump = oc["quantities"]["entry_normal_force_n_m"];
  for (int level = 0; level < 3; ++level)
  {
    usm::Scene u = usm::compare::convergence_level_scene(s, q, 2, level);
    BOOST_TEST(oc["meshes"][level]["cells_per_wavelength"].get<int>() == u.fem->cells_per_wavelength);
    // the damped rows are the study's own points; the entry's jump is that of an independent solve
    BOOST_TEST(b["with_normal_damping"]["values"][level].get<double>() == out["points"][level]["values"]["b_m"].get<double>());
    const auto d = usm::fem::solve_normal_contact(u, o);
    BOOST_REQUIRE_MESSAGE(d.converged, d.failure);
    BOOST_TEST(jump["with_normal_damping"]["values"][level].get<double>() == d.entry_normal_force_n_m);
    BOOST_TEST(d.entry_normal_force_n_m > 0); // d_z dc/dt > 0 where the layer enters (eq. 41)
    u.motor.layer.normal_damping_factor = 0;
    const auto r = usm::fem::solve_normal_contact(u, o);
    BOOST_REQUIRE_MESSAGE(r.converged, r.failure);
    BOOST_TEST(b["without_normal_damping"]["values"][level].get<double>() == r.b_m);
    BOOST_TEST(r.entry_normal_force_n_m <= 1e-9 * d.entry_normal_force_n_m); // F_N = k_z c: zero where c is
    // without d_z the first-harmonic wave loads a zone symmetric about the crest; with it, not
    BOOST_TEST(std::abs(r.b_m - r.c_m) <= 1e-9 * r.c_m);
    BOOST_TEST(std::abs(b["with_normal_damping"]["values"][level].get<double>() -
                        c["with_normal_damping"]["values"][level].get<double>()) > 1e-3 * r.c_m);
  }
  BOOST_TEST_MESSAGE("b's order with d_z " << b["with_normal_damping"]["observed_order"] << ", without "
                                           << b["without_normal_damping"]["observed_order"]);
  // a scene without a normal dashpot (no d_z, or no loss at all) has nothing to change
  usm::Scene no_dz = s;
  no_dz.motor.layer.normal_damping_factor = 0;
  BOOST_TEST(usm::compare::fem_convergence_study(no_dz, q, NAN, "", nullptr, o)["order_cause"].is_null());
  usm::Scene undamped = s;
  undamped.motor.layer.loss_tangent = 0;
  BOOST_TEST(usm::compare::fem_convergence_study(undamped, q, NAN, "", nullptr, o)["order_cause"].is_null());
}

BOOST_AUTO_TEST_CASE(grading_family_changes_only_the_cell_distribution)
{
  // the convergence study's one change "grading": the scene's degree, the study's finest three
  // meshes, 3/4 of the cells in |x| < L/4; its uniform rows are the study's own points, its graded
  // rows equal independent solves, and the member with the scene's cell counts is named
  const usm::Scene s = cheap_scene(32, 8);
  usm::StudySettings::FemConvergence q{16, 4, 3, {2}, 1000000, {}};
  BOOST_TEST(q.graded_contact_half_cell_fraction == 0.75); // the default
  usm::fem::SolveOptions o;
  o.verbose      = false;
  const json out = usm::compare::fem_convergence_study(s, q, NAN, "", nullptr, o);
  BOOST_REQUIRE(out["grading"].is_object());
  const json &g = out["grading"];
  BOOST_TEST(g["degree"].get<int>() == 2);
  BOOST_TEST(g["scene_mesh_member"].get<int>() == 1);
  for (int level = 0; level < 3; ++level)
  {
    usm::Scene u = usm::compare::convergence_level_scene(s, q, 2, level);
    BOOST_TEST(g["meshes"][level]["cells_per_wavelength"].get<int>() == u.fem->cells_per_wavelength);
    for (const char *key : {"alpha", "b_m", "c_m", "moment_amplitude_n"})
      BOOST_TEST(g["quantities"][key]["uniform"]["values"][level].get<double>() == out["points"][level]["values"][key].get<double>());
    u.fem->contact_half_cell_fraction = 0.75;
    const auto r = usm::fem::solve_normal_contact(u, o);
    BOOST_REQUIRE_MESSAGE(r.converged, r.failure);
    BOOST_TEST(g["quantities"]["b_m"]["graded"]["values"][level].get<double>() == r.b_m);
    BOOST_TEST(g["quantities"]["alpha"]["graded"]["values"][level].get<double>() == r.alpha);
    // the change moves the solution (it is not the uniform mesh again), within the coarse mesh's error
    BOOST_TEST(r.b_m != g["quantities"]["b_m"]["uniform"]["values"][level].get<double>());
    BOOST_TEST(std::abs(r.b_m - g["quantities"]["b_m"]["uniform"]["values"][level].get<double>()) < 0.05 * r.b_m);
  }
  // every member's estimate is reported, the finest last
  BOOST_TEST(g["quantities"]["c_m"]["graded"]["relative_error_estimates"].size() == 3u);
  // a scene graded as the family would be has nothing to change
  usm::Scene graded = s;
  graded.fem->contact_half_cell_fraction = 0.75;
  BOOST_TEST(usm::compare::fem_convergence_study(graded, q, NAN, "", nullptr, o)["grading"].is_null());
}

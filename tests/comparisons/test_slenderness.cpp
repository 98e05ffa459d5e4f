// The harness study "slenderness" (comparisons/src/slenderness.cpp): the slender limit at a fixed
// beam. The scaled scene holds the beam (rho A, E I, foundation); the reduced model's rows do not
// move; the FE rows are the FE model's own solves of scenes written here from the JSON, not by the
// study; the FE-reduced differences of the operating point fall as s^2 on a cheap mesh; a row's bar
// covers its error against a finer mesh; the report reads an order only from resolved differences.
#define BOOST_TEST_MODULE slenderness
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/slenderness.hpp>
#include <usm/derived.hpp>
#include <usm/fem/modal.hpp>
#include <usm/fem/planar.hpp>
#include <usm/reduced/studies.hpp>

#include "../support/parallel_fixture.hpp"

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

using nlohmann::json;

// MPI, PETSc and SLEPc for the planar solves and the calibration's periodic-cell solves
using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

namespace
{
/// The calibrated scene (its modulus calibrated to the beam's free frequency) on p2 32 x 8, N = 8,
/// no studies but the one asked for.
json coarse_scene_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/calibrated.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"]["reduced"]["harmonics"]                  = 8;
  j["models"]["fem"]["cells_per_wavelength"]           = 32;
  j["models"]["fem"]["resonance_cells_per_wavelength"] = 32;
  j["models"]["fem"]["stator_cells_through_height"]    = 8;
  j["studies"]                                         = {{"normal_contact", json::object()}};
  return j;
}

usm::Scene parse(const json &j) { return usm::parse_scene(j.dump(), "slenderness-test-scene.json"); }

const std::vector<std::string> quantities{"alpha", "b_m", "c_m", "moment_amplitude_n"};

/// The study on the scene `j` with studies.slenderness = {factors, error_bars}, quiet.
json run_study(json j, const std::vector<double> &factors, const bool error_bars)
{
  j["studies"]["slenderness"] = {{"factors", factors}, {"error_bars", error_bars}};
  const usm::Scene scene      = parse(j);
  return usm::compare::run_slenderness(scene, *scene.studies.slenderness, [](const std::string &) {});
}
} // namespace

BOOST_AUTO_TEST_CASE(the_slender_scene_holds_the_beam_and_thins_the_strip)
{
  const usm::Scene scene = parse(coarse_scene_json());
  const usm::Derived d0  = usm::derive(scene);
  for (const double s : {0.5, 0.25, 0.125})
  {
    const usm::Scene   sc = usm::compare::slender_scene(scene, s);
    const usm::Derived d  = usm::derive(sc);
    BOOST_TEST(d.EI_s == d0.EI_s, boost::test_tools::tolerance(1e-13));
    BOOST_TEST(d.rhoA_s == d0.rhoA_s, boost::test_tools::tolerance(1e-13));
    BOOST_TEST(sc.motor.stator.height_m == s * scene.motor.stator.height_m, boost::test_tools::tolerance(1e-15));
    // nothing else changes: the layer, the rotor, the operating point
    BOOST_TEST(sc.motor.stator.foundation_n_m2 == scene.motor.stator.foundation_n_m2);
    BOOST_TEST(d.k_z == d0.k_z);
    BOOST_TEST(sc.motor.rotor.height_m == scene.motor.rotor.height_m);
    BOOST_TEST(sc.operating_point.frequency_hz == scene.operating_point.frequency_hz);
  }
  BOOST_CHECK_EXCEPTION(usm::compare::slender_scene(scene, 0.0), usm::SceneError, [](const usm::SceneError &e) {
    return std::string(e.what()).find("studies.slenderness.factors") != std::string::npos;
  });
  // the scene key: factors and error_bars read, the resonance settings kept for --study slenderness
  json j                      = coarse_scene_json();
  j["studies"]["resonance"]   = json::object();
  j["studies"]["slenderness"] = {{"factors", {1, 0.5}}, {"error_bars", false}};
  usm::Scene with             = parse(j);
  BOOST_REQUIRE(with.studies.slenderness.has_value());
  BOOST_TEST(with.studies.slenderness->factors == std::vector<double>({1.0, 0.5}), boost::test_tools::per_element());
  BOOST_TEST(!with.studies.slenderness->error_bars);
  usm::restrict_to_study(with, "slenderness");
  BOOST_TEST(!with.studies.resonance.has_value());
  BOOST_TEST(with.studies.slenderness->resonance.has_value());
}

BOOST_AUTO_TEST_CASE(reduced_rows_stay_and_fe_rows_meet_them_as_s_squared)
{
  const usm::Scene scene = parse(coarse_scene_json());
  const json       sl    = run_study(coarse_scene_json(), {1, 0.5, 0.25}, false);
  BOOST_REQUIRE_EQUAL(sl["rows"].size(), 3u);
  for (const auto &row : sl["rows"])
    BOOST_REQUIRE_MESSAGE(row["converged"].get<bool>(), row.dump());

  // the reduced rows: the same beam, so the same values (to round-off of E I = E b h^3 / 12)
  const json &r0 = sl["rows"][0]["reduced"];
  for (const auto &row : sl["rows"])
    for (const auto &q : quantities)
      BOOST_TEST(row["reduced"][q].get<double>() == r0[q].get<double>(), boost::test_tools::tolerance(1e-9));

  // each FE row equals the FE model's own solve of the scene written from the JSON here
  // (height, modulus and density set as keys), calibrated on its mesh as the harness does
  for (const auto &row : sl["rows"])
  {
    const double s = row["slenderness"].get<double>();
    json         k = coarse_scene_json();
    k["motor"]["stator"]["height_m"]          = 0.00654 * s;
    k["motor"]["stator"]["youngs_modulus_pa"] = 110e9 / (s * s * s);
    k["motor"]["stator"]["density_kg_m3"]     = 8800.0 / s;
    const usm::Scene given = parse(k);
    usm::Scene       fe    = usm::fem::with_calibrated_modulus(given, usm::fem::beam_free_frequency_hz(given));
    fe.fem->modulus_calibration = "none";
    usm::fem::SolveOptions o;
    o.verbose = false;
    const usm::fem::NormalContactResult n = usm::fem::normal_contact_study(fe, o);
    BOOST_REQUIRE(n.converged);
    BOOST_TEST(row["fem"]["modulus_factor"].get<double>() == fe.motor.stator.modulus_factor, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(row["fem"]["alpha"].get<double>() == n.alpha, boost::test_tools::tolerance(1e-8));
    BOOST_TEST(row["fem"]["c_m"].get<double>() == n.c_m, boost::test_tools::tolerance(1e-8));
    BOOST_TEST(row["fem"]["moment_amplitude_n"].get<double>() == n.moment_amplitude_n, boost::test_tools::tolerance(1e-8));
  }
  // the calibrated factor tends to the beam's (the paper's modulus factor) as the strip thins
  const double f_beam = scene.motor.stator.modulus_factor;
  double       gap    = INFINITY;
  for (const auto &row : sl["rows"])
  {
    const double g = row["fem"]["modulus_factor"].get<double>() / f_beam - 1;
    BOOST_TEST(g > 0);
    BOOST_TEST(g < gap);
    gap = g;
  }

  // the differences fall at order 2 in s (observed on 64 x 16: 1.88-1.96 for alpha and M^; the
  // check has teeth: a cause other than the thickness would leave a floor and the order -> 0)
  for (const std::string q : {"alpha", "moment_amplitude_n", "c_m"})
  {
    double last = INFINITY;
    for (const auto &row : sl["rows"])
    {
      const double d = std::abs(row["delta"][q]["value"].get<double>());
      BOOST_TEST(d < last, q << " at s = " << row["slenderness"]);
      last = d;
    }
    const double p = sl["rows"][2]["order"][q].get<double>();
    BOOST_TEST_MESSAGE(q << ": order " << p);
    BOOST_TEST(p > 1.6, q);
    BOOST_TEST(p < 2.4, q);
  }
  BOOST_TEST(sl["rows"][0]["delta"]["alpha"]["error_estimate"].is_null()); // no bars asked for
}

BOOST_AUTO_TEST_CASE(a_row_bar_covers_its_error_against_a_finer_mesh)
{
  // one row at s = 1/2 on 32 x 8 with its bars (members 8 x 2, 16 x 4 at the held factor plus the
  // calibration's part); the error against the row solved on 64 x 16 (calibrated there) lies inside
  const json  sl  = run_study(coarse_scene_json(), {0.5}, true);
  const json &row = sl["rows"][0];
  BOOST_REQUIRE_MESSAGE(row["converged"].get<bool>(), row.dump());
  const json &fe = row["fem"];
  BOOST_REQUIRE(fe.contains("calibration_error"));

  json fine = coarse_scene_json();
  fine["models"]["fem"]["cells_per_wavelength"]        = 64;
  fine["models"]["fem"]["stator_cells_through_height"] = 16;
  const usm::Scene given = usm::compare::slender_scene(parse(fine), 0.5);
  usm::Scene       f     = usm::fem::with_calibrated_modulus(given, usm::fem::beam_free_frequency_hz(given));
  usm::fem::SolveOptions o;
  o.verbose = false;
  const usm::fem::NormalContactResult n = usm::fem::normal_contact_study(f, o);
  BOOST_REQUIRE(n.converged);
  const std::map<std::string, double> finer{{"alpha", n.alpha}, {"b_m", n.b_m}, {"c_m", n.c_m}, {"moment_amplitude_n", n.moment_amplitude_n}};
  for (const auto &q : quantities)
  {
    const double bar = fe[q + "_error_estimate"].get<double>(), err = std::abs(fe[q].get<double>() - finer.at(q));
    const json  &e   = fe["error_estimates"][q];
    BOOST_TEST_MESSAGE(q << ": bar " << bar << " (held " << e["held_factor_error_estimate"] << ", calibration "
                         << e["calibration_part"] << "), error against 64 x 16 " << err);
    BOOST_TEST(bar > err, q);
    // the bar's two parts add up
    BOOST_TEST(bar == e["held_factor_error_estimate"].get<double>() + e["calibration_part"].get<double>(),
               boost::test_tools::tolerance(1e-12));
  }
  // the difference's bar is the sum of the two models' bars
  const double sum = fe["alpha_error_estimate"].get<double>() + row["reduced"]["alpha_error_estimate"].get<double>();
  BOOST_TEST(row["delta"]["alpha"]["error_estimate"].get<double>() == sum, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(the_bracketing_family_puts_the_row_between_its_coarsened_and_refined_mesh)
{
  // studies.slenderness.error_bar_family = bracketing: one row at s = 1/2 on 32 x 8, its members
  // 16 x 4 and 64 x 16 at the row's (held) factor, the row in the middle of its family
  json j                      = coarse_scene_json();
  j["studies"]["slenderness"] = {{"factors", {0.5}}, {"error_bars", true}, {"error_bar_family", "bracketing"}};
  const usm::Scene scene      = parse(j);
  BOOST_REQUIRE(scene.studies.slenderness->error_bar_family == "bracketing");
  const json  sl  = usm::compare::run_slenderness(scene, *scene.studies.slenderness, [](const std::string &) {});
  const json &row = sl["rows"][0];
  BOOST_REQUIRE_MESSAGE(row["converged"].get<bool>(), row.dump());
  const json &fe = row["fem"];
  BOOST_REQUIRE(fe.contains("calibration_error"));
  // the refined member solved here, independently of the study: the row's scene on 64 x 16 at the
  // row's factor, not calibrated again
  usm::Scene fine                        = usm::compare::slender_scene(scene, 0.5);
  fine.fem->cells_per_wavelength          = 64;
  fine.fem->stator_cells_through_height   = 16;
  fine.fem->modulus_calibration           = "none";
  fine.motor.stator.modulus_factor        = fe["modulus_factor"].get<double>();
  usm::fem::SolveOptions o;
  o.verbose = false;
  const usm::fem::NormalContactResult n = usm::fem::normal_contact_study(fine, o);
  BOOST_REQUIRE(n.converged);
  const std::map<std::string, double> refined{{"alpha", n.alpha}, {"b_m", n.b_m}, {"c_m", n.c_m}, {"moment_amplitude_n", n.moment_amplitude_n}};
  for (const auto &q : quantities)
  {
    const json &e = fe["error_estimates"][q];
    BOOST_REQUIRE_EQUAL(e["values"].size(), 3u);
    BOOST_TEST(e["values"][1].get<double>() == fe[q].get<double>(), q); // the row, reported
    BOOST_TEST(e["values"][2].get<double>() == refined.at(q), boost::test_tools::tolerance(1e-9));
    BOOST_TEST(e["family"].get<std::string>().find("(the row)") != std::string::npos, e["family"]);
    BOOST_TEST(fe[q + "_error_estimate"].is_number(), q);
  }
  BOOST_TEST(sl["error_bar_family"] == "bracketing");
  BOOST_TEST(usm::compare::slenderness_markdown(sl).find("coarsened and refined by 2") != std::string::npos);
  // an unknown family is bad input naming the key
  j["studies"]["slenderness"]["error_bar_family"] = "finest";
  BOOST_CHECK_EXCEPTION(parse(j), usm::SceneError, [](const usm::SceneError &x) {
    return std::string(x.what()).find("studies.slenderness.error_bar_family") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(a_member_that_cannot_be_solved_leaves_the_row_and_takes_its_bars)
{
  // 24 x 6 cells: coarsened by 2 it is 12 x 3, by 4 it would need 1.5 stator cells (coarsened_fem_mesh
  // refuses). The row keeps its values, the FE bars are absent (never made up) and say why.
  json j = coarse_scene_json();
  j["models"]["fem"]["cells_per_wavelength"]           = 24;
  j["models"]["fem"]["resonance_cells_per_wavelength"] = 24;
  j["models"]["fem"]["stator_cells_through_height"]    = 6;
  const json  sl  = run_study(j, {0.5}, true);
  const json &row = sl["rows"][0];
  BOOST_REQUIRE_MESSAGE(row["converged"].get<bool>(), row.dump());
  const json &fe = row["fem"];
  BOOST_TEST(fe["alpha"].is_number());
  BOOST_TEST(fe["alpha_error_estimate"].is_null());
  BOOST_TEST(row["delta"]["alpha"]["value"].is_number());
  BOOST_TEST(row["delta"]["alpha"]["error_estimate"].is_null());
  BOOST_TEST(row["delta"]["alpha"]["resolved"].is_null());
  BOOST_REQUIRE(fe.contains("error_bar_failures"));
  BOOST_TEST(fe["error_bar_failures"].dump().find("divisible") != std::string::npos, fe["error_bar_failures"].dump());
  // the reduced side is unaffected
  BOOST_TEST(row["reduced"]["alpha_error_estimate"].is_number());
  const std::string md = usm::compare::slenderness_markdown(sl);
  BOOST_TEST(md.find("| 0.5 | 3.27 | α |") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(the_report_reads_an_order_only_from_resolved_differences)
{
  auto row = [](double s, double d_alpha, double d_c, bool c_resolved) {
    json r{{"slenderness", s}, {"stator_height_m", 0.00654 * s}, {"converged", true}};
    r["fem"]     = {{"alpha", 0.26 + d_alpha}, {"c_m", 0.0027 + d_c}};
    r["reduced"] = {{"alpha", 0.26}, {"c_m", 0.0027}};
    r["delta"]   = {{"alpha", {{"value", d_alpha}, {"error_estimate", 1e-6}, {"resolved", true}}},
                    {"c_m", {{"value", d_c}, {"error_estimate", 1e-5}, {"resolved", c_resolved}}}};
    r["order"]   = json::object();
    return r;
  };
  json sl{{"rows", json::array({row(1, 0.01, 1e-4, true), row(0.5, 0.0025, 5e-5, false)})}};
  sl["rows"][1]["order"] = {{"alpha", 2.0}, {"c_m", 1.0}};
  const std::string md   = usm::compare::slenderness_markdown(sl);
  BOOST_TEST_MESSAGE(md);
  BOOST_TEST(md.find("falls as s² for α (order 2.00)") != std::string::npos);
  BOOST_TEST(md.find("No order is read for c̃") != std::string::npos);
  BOOST_TEST(md.find("(within the bars)") != std::string::npos);
  BOOST_TEST(usm::compare::slenderness_markdown(json::object()).empty());
}

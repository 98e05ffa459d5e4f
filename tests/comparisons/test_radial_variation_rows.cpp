// Assumption 7's planar rows solved (comparisons/src/radial_variation.cpp) on a coarse mesh. The
// strip calibrated to the annulus's free frequency reaches it on every mesh of its error-bar
// family, and its bar is the strip's at the row's factor plus the calibration's mesh error times
// the row's sensitivity to the factor, each part recomputed here from solves the study did not
// share; the rows at the material's factor carry no calibration part.
#define BOOST_TEST_MODULE radial_variation_rows
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/radial_variation.hpp>
#include <usm/convergence.hpp>
#include <usm/fem/modal.hpp>
#include <usm/fem/planar.hpp>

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
constexpr double r_m = 0.0272, r_a = 0.03, f_free_hz = 101431.09; // the annulus of the reference scene

/// The reference scene on p2 32 x 8 (its error-bar family is then the bracketing one, 16 x 4 ...
/// 64 x 16) with few reduced harmonics.
usm::Scene coarse_scene()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"]["reduced"]["harmonics"]             = 8;
  j["models"]["fem"]["cells_per_wavelength"]        = 32;
  j["models"]["fem"]["stator_cells_through_height"] = 8;
  j["studies"]                                    = {{"annular", json::object()}};
  return usm::parse_scene(j.dump(), "radial-test-scene.json");
}

/// The annular study's summary as run_radial_variation reads it. Its own rows' values are made up:
/// this test checks the planar rows.
json annular_summary()
{
  json a{{"mean_radius_m", r_m}, {"outer_radius_m", r_a}, {"f_free_hz", f_free_hz}, {"stall_torque_n_m", -2.28},
         {"no_load_speed_rad_s", -9.67}, {"b_mean_radius_m", 4e-3}, {"c_mean_radius_m", 4e-3}, {"b_outer_radius_m", 2e-3},
         {"c_outer_radius_m", 2e-3}};
  a["uniform_drive"] = a;
  return a;
}

double factor_of(const json &calibrations, const double r, const std::string &mesh)
{
  for (const auto &c : calibrations)
    if (c["radius_m"].get<double>() == r && c["mesh"] == mesh)
    {
      BOOST_TEST(!c.contains("failure"));
      // the calibration reaches the annulus's free frequency (to 1e-6; issue 11 asks 1e-4)
      BOOST_TEST(std::abs(c["achieved_hz"].get<double>() / f_free_hz - 1) < 1e-6);
      return c["modulus_factor"].get<double>();
    }
  BOOST_FAIL("no calibration at r = " << r << " on " << mesh);
  return NAN;
}
} // namespace

BOOST_AUTO_TEST_CASE(calibrated_rows_carry_the_calibrations_mesh_error)
{
  const usm::Scene scene = coarse_scene();
  const json       d     = usm::compare::run_radial_variation(scene, annular_summary(), nullptr);
  const json      &rows  = d["rows"];
  BOOST_TEST_REQUIRE(rows.size() == 10u);
  usm::fem::SolveOptions o;
  o.verbose = false;
  auto alpha = [&](const usm::Scene &s) {
    const auto n = usm::fem::normal_contact_study(s, o); // as the rows solve it
    BOOST_REQUIRE_MESSAGE(n.converged, n.failure);
    return n.alpha;
  };
  for (const auto &[index, r] : {std::pair{2u, r_m}, std::pair{7u, r_a}})
    BOOST_TEST_CONTEXT("row " << rows[index]["step"])
    {
      const json &row = rows[index];
      BOOST_TEST(row["model"] == "fem");
      BOOST_TEST_REQUIRE(row["converged"].get<bool>(), row["failure"]);
      // the row's factor is the one calibrated on its own mesh; its family's on theirs
      const double f = factor_of(d["modulus_calibrations"], r, "p2 32x8");
      BOOST_TEST(row["modulus_factor"].get<double>() == f);
      const std::vector<double> factors{factor_of(d["modulus_calibrations"], r, "p2 16x4"), f,
                                        factor_of(d["modulus_calibrations"], r, "p2 64x16")};
      BOOST_TEST(row["member_modulus_factors"] == json(factors));
      // the row is the planar scene at that radius at the calibrated factor
      const usm::Scene s = usm::compare::planar_scene_at_radius(scene, r, f);
      const double     a = alpha(s);
      BOOST_TEST(row["alpha"].get<double>() == a);
      // the strip's part: its family at the row's factor
      const double held = usm::compare::estimate_json({alpha(usm::compare::coarsened_fem_mesh(s, 1)), a,
                                                       alpha(usm::compare::refined_fem_mesh(s, 1))},
                                                      "", 1)["error_estimate"]
                            .get<double>();
      // the calibration's part: the factor's bar (order 2p) times the sensitivity, a one-sided
      // difference at f (1 + 1e-4)
      const json  &ce  = row["calibration_error"];
      const double e_f = usm::compare::estimate_json(factors, "", 1, usm::fe_estimate_settings(usm::FeQuantity::eigenvalue, 2))
                           ["error_estimate"]
                             .get<double>();
      BOOST_TEST(!ce.contains("failure"));
      BOOST_TEST(ce["factor_estimate"]["error_estimate"].get<double>() == e_f);
      BOOST_TEST(e_f > 0);
      usm::Scene moved                   = s;
      moved.motor.stator.modulus_factor = f * (1 + 1e-4);
      const double sensitivity           = (alpha(moved) - a) / (1e-4 * f);
      BOOST_TEST(ce["sensitivity"]["alpha"].get<double>() == sensitivity);
      BOOST_TEST(sensitivity != 0.0);
      BOOST_TEST_MESSAGE("r = " << r << ": alpha " << a << ", strip's bar " << held << ", calibration part "
                                << std::abs(sensitivity) * e_f << " (factors " << json(factors).dump() << ")");
      BOOST_TEST(row["alpha_error_estimate"].get<double>() == held + std::abs(sensitivity) * e_f);
      // every value of the row carries a bar
      for (const char *q : {"b_m", "c_m", "stall_torque_n_m", "no_load_speed_rad_s"})
        BOOST_TEST_CONTEXT(q) { BOOST_TEST(row[std::string(q) + "_error_estimate"].is_number()); }
    }
  // the material's factor (1) and the reduced beam: no calibration, no calibration part
  for (const std::size_t index : {3u, 4u, 8u, 9u})
    BOOST_TEST_CONTEXT("row " << rows[index]["step"])
    {
      const json &row = rows[index];
      BOOST_TEST_REQUIRE(row["converged"].get<bool>(), row["failure"]);
      BOOST_TEST(row["modulus_factor"].get<double>() == 1.0);
      BOOST_TEST(!row.contains("calibration_error"));
      BOOST_TEST(!row.contains("member_modulus_factors"));
      BOOST_TEST(row["alpha_error_estimate"].is_number());
    }
  BOOST_TEST(rows[3]["alpha"].get<double>() == alpha(usm::compare::planar_scene_at_radius(scene, r_m, 1.0)));
  // the calibrations: the two rows and their families' members, nothing else
  BOOST_TEST(d["modulus_calibrations"].size() == 6u);
}

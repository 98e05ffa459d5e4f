// Tests of the harness study "decomposition" (issue 11 §2): the chain of scenes changes exactly one
// setting per row, its first row is the plain reduced run and its last row the plain FE run of the
// scene (the harness's own normal_contact and speed_force studies, solved beside it), and a row that
// would change nothing is not solved again. A coarse scene keeps it short.
#define BOOST_TEST_MODULE decomposition
#include <usm/compare/decomposition.hpp>
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/harness.hpp>
#include <usm/fem/planar.hpp>
#include <usm/fem/modal.hpp>

#include "../support/parallel_fixture.hpp"

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

using nlohmann::json;
using usm::compare::DecompositionSetting;
using usm::compare::DecompositionStep;

namespace
{

/// The reference scene with few reduced harmonics and its own FE mesh (64 x 16: the coarsest on
/// which the default error-bar family, coarsened by 4 and 2, is used); only the studies the checks
/// compare with, and the decomposition.
json cheap_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["name"]                                    = "decomposition-test";
  j["models"]["reduced"]["harmonics"]          = 8;
  j["models"]["fem"]["speed_force_points"]     = 3;
  j["studies"] = {{"normal_contact", json::object()}, {"speed_force", {{"points", 3}}}, {"decomposition", json::object()}};
  return j;
}

usm::Scene scene_from(const json &j) { return usm::parse_scene(j.dump(), "decomposition-test.json"); }

/// Every field of a scene that a model reads, by its scene key: two scenes that agree here are the same run.
std::map<std::string, std::string> fields(const usm::Scene &s)
{
  std::map<std::string, std::string> f;
  auto put = [&](const std::string &k, const auto &v) { f[k] = json(v).dump(); };
  const auto &m = s.motor;
  put("motor.wavelength_m", m.wavelength_m), put("motor.n_waves", m.n_waves), put("motor.contact_width_m", m.contact_width_m);
  put("motor.axial_force_n", m.axial_force_n), put("motor.friction_coefficient", m.friction_coefficient);
  put("motor.reference_frequency_hz", m.reference_frequency_hz), put("motor.inner_radius_m", m.inner_radius_m);
  put("motor.outer_radius_m", m.outer_radius_m);
  const auto &st = m.stator;
  put("motor.stator.height_m", st.height_m), put("motor.stator.width_m", st.width_m);
  put("motor.stator.density_kg_m3", st.density_kg_m3), put("motor.stator.youngs_modulus_pa", st.youngs_modulus_pa);
  put("motor.stator.modulus_factor", st.modulus_factor), put("motor.stator.poisson_ratio", st.poisson_ratio);
  put("motor.stator.foundation_n_m2", st.foundation_n_m2), put("motor.stator.loss_factor", st.loss_factor);
  const auto &r = m.rotor;
  put("motor.rotor.height_m", r.height_m), put("motor.rotor.width_m", r.width_m), put("motor.rotor.density_kg_m3", r.density_kg_m3);
  put("motor.rotor.youngs_modulus_pa", r.youngs_modulus_pa), put("motor.rotor.poisson_ratio", r.poisson_ratio);
  put("motor.rotor.foundation_n_m2", r.foundation_n_m2), put("motor.rotor.rigid", r.rigid);
  const auto &c = m.layer;
  put("motor.layer.height_m", c.height_m), put("motor.layer.youngs_modulus_pa", c.youngs_modulus_pa);
  put("motor.layer.poisson_ratio", c.poisson_ratio), put("motor.layer.loss_tangent", c.loss_tangent);
  put("motor.layer.density_kg_m3", c.density_kg_m3), put("motor.layer.normal_damping_factor", c.normal_damping_factor);
  put("motor.layer.tangential_stiffness_factor", c.tangential_stiffness_factor);
  const auto &op = s.operating_point;
  put("operating_point.frequency_hz", op.frequency_hz), put("operating_point.rotor_speed_m_s", op.rotor_speed_m_s);
  put("operating_point.stator_amplitude_m", op.stator_amplitude_m ? json(*op.stator_amplitude_m) : json());
  put("operating_point.moment_amplitude_n", op.moment_amplitude_n ? json(*op.moment_amplitude_n) : json());
  put("operating_point.excitation", op.excitation == usm::Excitation::square_wave ? "square_wave" : "first_harmonic");
  if (s.reduced)
  {
    const auto &q = *s.reduced;
    put("models.reduced.harmonics", q.harmonics), put("models.reduced.coupled", q.coupled);
    put("models.reduced.normal_at_rotor_speed", q.normal_at_rotor_speed), put("models.reduced.load_vector", q.paper_load_vector);
    put("models.reduced.tolerance", q.tolerance), put("models.reduced.max_iterations", q.max_iterations);
  }
  if (s.fem)
  {
    const auto &q = *s.fem;
    const std::string p = "models.fem.";
    put(p + "degree", q.degree), put(p + "cells_per_wavelength", q.cells_per_wavelength), put(p + "plane_condition", q.plane_condition);
    put(p + "layer_model", q.layer_model), put(p + "stator_cells_through_height", q.stator_cells_through_height);
    put(p + "layer_cells_through_height", q.layer_cells_through_height);
    put(p + "rotor_cells_through_height", q.rotor_cells_through_height);
    put(p + "normal_penalty_factor", q.normal_penalty_factor), put(p + "tangential_penalty_factor", q.tangential_penalty_factor);
    put(p + "tolerance", q.tolerance), put(p + "max_iterations", q.max_iterations), put(p + "layer_inertia", q.layer_inertia);
    put(p + "tangential_coupling", q.tangential_coupling), put(p + "speed_force_points", q.speed_force_points);
    put(p + "resonance_frequency_min_hz", q.resonance_frequency_min_hz ? json(*q.resonance_frequency_min_hz) : json());
    put(p + "resonance_frequency_max_hz", q.resonance_frequency_max_hz ? json(*q.resonance_frequency_max_hz) : json());
    put(p + "resonance_cells_per_wavelength", q.resonance_cells_per_wavelength ? json(*q.resonance_cells_per_wavelength) : json());
    put(p + "modulus_calibration", q.modulus_calibration);
  }
  put("studies", s.studies.names());
  return f;
}

std::set<std::string> differing(const usm::Scene &a, const usm::Scene &b)
{
  const auto fa = fields(a), fb = fields(b);
  BOOST_REQUIRE(fa.size() == fb.size());
  std::set<std::string> d;
  for (const auto &[k, v] : fa)
    if (fb.at(k) != v)
      d.insert(k);
  return d;
}

/// The scene keys each setting of the chain stands for.
std::set<std::string> keys_of(const DecompositionSetting s)
{
  switch (s)
  {
  case DecompositionSetting::excitation: return {"operating_point.excitation"};
  case DecompositionSetting::modulus: return {"motor.stator.modulus_factor"};
  case DecompositionSetting::plane_condition: return {"models.fem.plane_condition"};
  case DecompositionSetting::layer_model: return {"models.fem.layer_model"};
  case DecompositionSetting::rotor: return {"motor.rotor.rigid"};
  case DecompositionSetting::tangential_coupling: return {"models.fem.tangential_coupling"};
  default: return {};
  }
}

/// A stand-in for the modulus calibration: a factor per plane condition and mesh, as the periodic
/// cell's free frequency depends on both (0.58 / 0.55 on the cheap scene's 64 cells per
/// wavelength, 1e-4 less per halving); counts its calls.
double fake_factor(const std::string &plane_condition, const int cells_per_wavelength)
{
  return (plane_condition == "stress" ? 0.58 : 0.55) - 1e-4 * std::log2(64.0 / cells_per_wavelength);
}
struct FakeCalibration
{
  int calls = 0;
  usm::Scene operator()(const usm::Scene &s)
  {
    ++calls;
    usm::Scene c = s;
    c.motor.stator.modulus_factor = fake_factor(s.fem->plane_condition, s.fem->cells_per_wavelength);
    c.fem->modulus_calibration    = "none";
    return c;
  }
};
} // namespace

// MPI, PETSc and SLEPc for the modulus calibration's periodic-cell solves
using usm::test::ParallelFixture;
BOOST_TEST_GLOBAL_FIXTURE(ParallelFixture);

// The scene key: a harness study like the others, named and selectable by --study.
BOOST_AUTO_TEST_CASE(the_scene_key_switches_the_study_on)
{
  usm::Scene scene = scene_from(cheap_json());
  BOOST_TEST(scene.studies.decomposition);
  BOOST_TEST(scene.studies.names() == std::vector<std::string>({"normal_contact", "speed_force", "decomposition"}),
             boost::test_tools::per_element());
  usm::restrict_to_study(scene, "decomposition");
  BOOST_TEST(scene.studies.names() == std::vector<std::string>({"decomposition"}), boost::test_tools::per_element());
  json j = cheap_json();
  j["studies"]["decomposition"] = 1; // a study is switched on by an object
  BOOST_CHECK_THROW(scene_from(j), usm::SceneError);
  j["studies"]["decomposition"] = {{"rows", 3}}; // it has no parameters
  BOOST_CHECK_THROW(scene_from(j), usm::SceneError);
}

// (d) Each computed row differs from the row before in exactly the setting it names; a "no change"
// row is the row before; the first row is the scene itself and the last its own FE configuration.
BOOST_AUTO_TEST_CASE(each_row_changes_exactly_the_named_setting)
{
  const json base = cheap_json();
  json       other = base; // every FE setting away from row 1's, and a calibrated modulus
  other["operating_point"]["excitation"]            = "first_harmonic";
  other["models"]["fem"]["plane_condition"]         = "strain";
  other["models"]["fem"]["layer_model"]             = "continuum";
  other["models"]["fem"]["tangential_coupling"]     = false;
  other["models"]["fem"]["modulus_calibration"]     = "free_frequency";
  other["motor"]["rotor"]["rigid"]                  = false;
  json mixed = base; // calibrated scene with plane strain: the plane step calibrates again
  mixed["models"]["fem"]["plane_condition"]     = "strain";
  mixed["models"]["fem"]["modulus_calibration"] = "free_frequency";

  for (const json &j : {base, other, mixed})
  {
    const usm::Scene scene = scene_from(j);
    FakeCalibration  fake;
    auto             calibrate = [&](const usm::Scene &s) { return fake(s); };
    const std::vector<DecompositionStep> chain = usm::compare::decomposition_chain(scene, calibrate);
    BOOST_TEST_CONTEXT("scene " << j["operating_point"]["excitation"] << " " << j["models"]["fem"].dump())
    {
      std::vector<std::string> steps;
      for (const auto &s : chain)
        steps.push_back(s.step);
      BOOST_TEST(steps == std::vector<std::string>({"0", "0b", "1", "2", "3", "4", "5", "6", "7"}), boost::test_tools::per_element());
      BOOST_TEST(differing(chain[0].scene, scene).empty()); // the scene as given
      BOOST_TEST(chain[0].model == "reduced");
      BOOST_TEST(chain[1].model == "reduced");

      // row 1: the FE configuration closest to the beam, from the scene with only the FE settings moved
      const usm::Scene &one = chain[2].scene;
      BOOST_TEST(chain[2].model == "fem");
      BOOST_TEST(chain[2].recomputed);
      BOOST_TEST(chain[2].calibrated_modulus);
      BOOST_TEST(one.motor.stator.modulus_factor == 0.58);
      BOOST_TEST((one.operating_point.excitation == usm::Excitation::first_harmonic));
      BOOST_TEST(one.fem->plane_condition == "stress");
      BOOST_TEST(one.fem->layer_model == "foundation");
      BOOST_TEST(one.motor.rotor.rigid);
      BOOST_TEST(!one.fem->tangential_coupling);
      BOOST_TEST(one.fem->modulus_calibration == "none");
      std::set<std::string> moved = differing(one, scene);
      for (const auto &k : {"operating_point.excitation", "motor.stator.modulus_factor", "models.fem.plane_condition",
                            "models.fem.layer_model", "motor.rotor.rigid", "models.fem.tangential_coupling",
                            "models.fem.modulus_calibration"})
        moved.erase(k);
      BOOST_TEST(moved.empty()); // nothing else

      for (std::size_t i = 1; i < chain.size(); ++i)
      {
        const DecompositionStep &s = chain[i], &before = chain[i - 1];
        BOOST_TEST_CONTEXT("row " << s.step << ": " << s.change)
        {
          BOOST_TEST(s.unavailable.empty());
          if (s.setting == DecompositionSetting::model)
            continue; // row 1, checked above
          if (!s.recomputed)
          {
            BOOST_TEST(differing(s.scene, before.scene).empty());
            BOOST_TEST(s.change.rfind("no change (scene has ", 0) == 0u);
            BOOST_TEST(s.same_as == (before.recomputed ? before.step : before.same_as));
            continue;
          }
          std::set<std::string> expected = keys_of(s.setting);
          // with the modulus calibrated, the plane condition's factor comes with it
          if (s.setting == DecompositionSetting::plane_condition && s.calibrated_modulus)
            expected.insert("motor.stator.modulus_factor");
          BOOST_TEST(differing(s.scene, before.scene) == expected, boost::test_tools::per_element());
        }
      }

      // the last row: the scene's own FE configuration (calibrated as usm-fem calibrates it)
      const usm::Scene own = scene.fem->modulus_calibration == "free_frequency" ? fake(scene) : scene;
      BOOST_TEST(differing(chain.back().scene, own).empty());
      // one calibration per plane condition the calibrated rows use and mesh: the rows' own and
      // their error-bar family's (studies.decomposition.error_bars = coarsened: 16x4, 32x8, 64x16)
      const bool calibrated_scene = scene.fem->modulus_calibration == "free_frequency";
      const int  conditions       = calibrated_scene && scene.fem->plane_condition == "strain" ? 2 : 1;
      BOOST_TEST(fake.calls == 3 * conditions + (calibrated_scene ? 1 : 0)); // + own above
      for (const auto &s : chain)
        BOOST_TEST_CONTEXT("row " << s.step)
        {
          if (!(s.model == "fem" && s.calibrated_modulus))
          {
            BOOST_TEST(s.family_modulus_factors.empty()); // nothing calibrated: the members hold the row's factor
            continue;
          }
          // each member's factor is its own mesh's, the row's own is the row's
          const std::string &plane = s.scene.fem->plane_condition;
          BOOST_TEST(s.family_modulus_factors == std::vector<double>({fake_factor(plane, 16), fake_factor(plane, 32), s.scene.motor.stator.modulus_factor}),
                     boost::test_tools::per_element());
          BOOST_TEST(s.scene.motor.stator.modulus_factor == fake_factor(plane, 64));
        }
    }
  }
  // the reference scene: square wave, plane stress, point layer, rigid rotor, F_T fed back
  const auto chain = usm::compare::decomposition_chain(scene_from(base), [](const usm::Scene &s) { return FakeCalibration()(s); });
  std::vector<int> recomputed;
  for (const auto &s : chain)
    recomputed.push_back(s.recomputed);
  BOOST_TEST(recomputed == std::vector<int>({1, 1, 1, 1, 1, 0, 0, 0, 1}), boost::test_tools::per_element());
  // first-harmonic scene: 0b and 2 change nothing
  json fh = base;
  fh["operating_point"]["excitation"] = "first_harmonic";
  const auto fchain = usm::compare::decomposition_chain(scene_from(fh), [](const usm::Scene &s) { return FakeCalibration()(s); });
  BOOST_TEST(!fchain[1].recomputed);
  BOOST_TEST(!fchain[3].recomputed);
  BOOST_TEST(fchain[3].same_as == "1");
}

// (a) row 0 is the plain reduced run, (b) the last row the plain FE run, (c) a "no change" row is
// not solved again: the harness's own studies on the same scene, solved in the same run.
BOOST_AUTO_TEST_CASE(first_and_last_rows_are_the_plain_runs)
{
  const usm::Scene  scene = scene_from(cheap_json());
  const std::string out   = (std::filesystem::temp_directory_path() / "usm_test_decomposition").string();
  std::filesystem::remove_all(out);
  usm::compare::Options options; // quiet, the FE solves with the default settings
  options.out_dir       = out;
  options.show_progress = false;
  const json result = usm::compare::compare_scene(scene, options);
  std::filesystem::remove_all(out);

  // contracts.md: the summary's `decomposition` is the array of rows; the rest beside it
  BOOST_REQUIRE(result.contains("decomposition"));
  BOOST_REQUIRE(result["decomposition"].is_array());
  BOOST_REQUIRE(result.contains("decomposition_study"));
  const json &d    = result["decomposition_study"];
  const json &rows = result["decomposition"];
  BOOST_REQUIRE(rows.size() == 9u);
  for (const auto &r : rows)
    std::cout << "row " << r["step"].get<std::string>() << " (" << r["model"].get<std::string>() << ", " << r["change"].get<std::string>()
              << "): alpha " << r["alpha"] << ", c " << r["c_m"] << ", stall " << r["stall_force_n"] << ", no-load "
              << r["no_load_speed_m_s"] << ", " << r["wall_time_s"] << " s\n";
  std::cout << "decomposition: " << d["wall_time_s"] << " s\n";
  BOOST_TEST(d["converged"].get<bool>());

  const json &red = result["models"]["reduced"];
  const json &r0  = rows.front();
  BOOST_TEST(r0["step"] == "0");
  for (const char *q : {"alpha", "b_m", "c_m", "moment_amplitude_n"})
    BOOST_TEST_CONTEXT(q) { BOOST_TEST(r0[q].get<double>() == red["normal_contact"][q].get<double>()); }
  for (const char *q : {"stall_force_n", "no_load_speed_m_s"})
    BOOST_TEST_CONTEXT(q) { BOOST_TEST(r0[q].get<double>() == red["speed_force"][q].get<double>()); }

  const json &fem  = result["models"]["fem"];
  const json &last = rows.back();
  BOOST_TEST(last["step"] == "7");
  BOOST_TEST(last["recomputed"].get<bool>());
  for (const char *q : {"alpha", "b_m", "c_m", "moment_amplitude_n"})
    BOOST_TEST_CONTEXT(q) { BOOST_TEST(last[q].get<double>() == fem["normal_contact"][q].get<double>()); }
  for (const char *q : {"stall_force_n", "no_load_speed_m_s", "stator_surface_speed_peak_m_s"})
    BOOST_TEST_CONTEXT(q) { BOOST_TEST(last[q].get<double>() == fem["speed_force"][q].get<double>()); }

  // (c) the reference scene has plane stress, the point layer and a rigid rotor: rows 4-6 repeat row 3
  for (const std::size_t i : {5u, 6u, 7u})
  {
    const json &r = rows[i];
    BOOST_TEST_CONTEXT("row " << r["step"])
    {
      BOOST_TEST(!r["recomputed"].get<bool>());
      BOOST_TEST(r["same_as"] == "3");
      BOOST_TEST(r["change"].get<std::string>().rfind("no change (scene has ", 0) == 0u);
      BOOST_TEST(r["wall_time_s"].get<double>() == 0.0);
      BOOST_TEST(r.value("error_estimates_wall_time_s", 0.0) == 0.0); // the bar is not solved again either
      BOOST_TEST(!r.contains("solves")); // nothing solved for it
      for (const char *q : {"alpha", "c_m", "stall_force_n", "no_load_speed_m_s"})
        BOOST_TEST_CONTEXT(q) { BOOST_TEST(r[q] == rows[4][q]); }
      BOOST_TEST(r["delta"]["alpha"].get<double>() == 0.0);
    }
  }
  // the solved rows: solves counted, values present (a failure would be null with its reason)
  for (const std::size_t i : {2u, 3u, 4u, 8u})
  {
    BOOST_TEST(rows[i]["solves"].get<int>() > 1);
    BOOST_TEST(rows[i]["failure"] == "");
  }
  // each row's change against the row before is the difference of the two rows
  for (std::size_t i = 1; i < rows.size(); ++i)
    BOOST_TEST(rows[i]["delta"]["alpha"].get<double>() == rows[i]["alpha"].get<double>() - rows[i - 1]["alpha"].get<double>());
  // the calibration is the one the chain used in row 1; then its error-bar family's members, each
  // calibrated on its own mesh
  BOOST_REQUIRE(d["modulus_calibrations"].size() == 3u);
  const json &cal = d["modulus_calibrations"];
  BOOST_TEST(rows[2]["settings"]["modulus_factor"] == cal[0]["modulus_factor"]);
  BOOST_TEST(cal[0]["mesh"] == "p2 64x16");
  BOOST_TEST(cal[1]["mesh"] == "p2 16x4");
  BOOST_TEST(cal[2]["mesh"] == "p2 32x8");
  for (const std::size_t i : {2u, 3u}) // rows 1 and 2: calibrated
    BOOST_TEST_CONTEXT("row " << rows[i]["step"])
    {
      BOOST_TEST(rows[i]["member_modulus_factors"] == json({cal[1]["modulus_factor"], cal[2]["modulus_factor"], cal[0]["modulus_factor"]}));
      for (std::size_t k = 0; k < 3; ++k) // each mesh's calibration reaches the target
        BOOST_TEST(std::abs(cal[k]["achieved_hz"].get<double>() / cal[k]["target_hz"].get<double>() - 1) < 1e-6);
    }
  BOOST_TEST(!rows[4].contains("member_modulus_factors")); // row 3: the scene's factor, no calibration
  // a calibrated row's bar: the family holding the row's factor (its coarsest member is that mesh
  // solved at the row's factor) plus the factor family's bar (formal order 2p) times the row's
  // sensitivity to the factor
  {
    usm::Scene coarse = usm::compare::coarsened_fem_mesh(usm::compare::decomposition_chain(scene, {}).at(2).scene, 2);
    coarse.motor.stator.modulus_factor = cal[0]["modulus_factor"].get<double>();
    usm::fem::SolveOptions o;
    o.verbose = false;
    const usm::fem::NormalContactResult n = usm::fem::normal_contact_study(coarse, o); // as the rows solve it
    BOOST_REQUIRE(n.converged);
    const json &r1 = rows[2];
    BOOST_TEST(r1["error_estimates"]["alpha"]["values"][0].get<double>() == n.alpha);
    const json &ce = r1["calibration_error"];
    BOOST_TEST(!ce.contains("failure"));
    const std::vector<double> factors{cal[1]["modulus_factor"].get<double>(), cal[2]["modulus_factor"].get<double>(),
                                      cal[0]["modulus_factor"].get<double>()};
    const double e_f = usm::compare::estimate_json(factors, "", 2, usm::fe_estimate_settings(usm::FeQuantity::eigenvalue, 2))["error_estimate"].get<double>();
    BOOST_TEST(ce["factor_estimate"]["error_estimate"].get<double>() == e_f);
    BOOST_TEST(e_f > 0);
    BOOST_TEST(e_f < 1e-3 * factors[2]); // the 64 x 16 factor is close to its mesh limit
    for (const char *q : {"alpha", "c_m", "moment_amplitude_n", "no_load_speed_m_s"})
      BOOST_TEST_CONTEXT(q)
      {
        const json  &e    = r1["error_estimates"][q];
        const double part = std::abs(ce["sensitivity"][q].get<double>()) * e_f;
        BOOST_TEST(e["calibration_part"].get<double>() == part);
        BOOST_TEST(r1[std::string(q) + "_error_estimate"].get<double>() == e["held_factor_error_estimate"].get<double>() + part);
        BOOST_TEST(ce["sensitivity"][q].get<double>() != 0.0); // the row moves with its factor
      }
  }

  // every value of a solved row carries its own error bar (studies.decomposition.error_bars =
  // coarsened by default: FE from the row's mesh coarsened by 4 and 2, reduced from N, 2N, 4N)
  BOOST_TEST(d["error_bars"] == "coarsened");
  for (const auto &r : rows)
    BOOST_TEST_CONTEXT("row " << r["step"])
    {
      BOOST_TEST(r.contains("error_estimates"));
      for (const char *q : {"alpha", "b_m", "c_m", "moment_amplitude_n", "stall_force_n", "no_load_speed_m_s"})
        BOOST_TEST_CONTEXT(q)
        {
          if (!r[q].is_number())
            continue;
          BOOST_REQUIRE(r.contains(std::string(q) + "_error_estimate"));
          const json &e = r[std::string(q) + "_error_estimate"];
          BOOST_TEST((e.is_number() && e.get<double>() >= 0));
          // the row's own value is the member the bar belongs to
          const json &est = r["error_estimates"][q];
          BOOST_TEST(est["values"][est["reported_member"].get<std::size_t>()].get<double>() == r[q].get<double>());
        }
      if (r["model"] == "reduced")
        BOOST_TEST(r["error_estimates"]["alpha"]["family"] == "N = 8, 16, 32");
    }
  BOOST_TEST(rows[2]["error_estimates"]["alpha"]["family"] == "p2 16x4, 32x8, 64x16 (the row)");
  // the bar of the last row holds against an answer on a mesh twice as fine in every direction
  // (not a member of its family): |x - x_fine| is at most the error of x if the bar is true
  {
    const usm::Scene fine = usm::compare::refined_fem_mesh(usm::compare::decomposition_chain(scene, {}).back().scene, 1);
    usm::fem::SolveOptions o;
    o.verbose = false;
    const usm::fem::NormalContactResult f = usm::fem::solve_normal_contact(fine, o);
    BOOST_REQUIRE(f.converged);
    for (const auto &[q, x] : {std::pair<std::string, double>{"alpha", f.alpha}, {"b_m", f.b_m}, {"c_m", f.c_m},
                               {"moment_amplitude_n", f.moment_amplitude_n}})
      BOOST_TEST_CONTEXT(q << " on " << fine.fem->cells_per_wavelength << "x" << fine.fem->stator_cells_through_height)
      {
        std::cout << q << ": row " << last[q] << " +- " << last[q + "_error_estimate"] << ", twice finer " << x << "; family "
                  << last["error_estimates"][q].dump() << "\n";
        BOOST_TEST(std::abs(last[q].get<double>() - x) <= last[q + "_error_estimate"].get<double>());
      }
  }
  // a change smaller than the two bars is marked: rows 5-7 repeat row 3 (change 0, no mark)
  BOOST_TEST(rows[5]["delta_resolved"]["alpha"].get<bool>() == false);

  // the audit's assumption 1 split by the rows: each part the relative change between its two rows
  {
    const json parts = usm::compare::assumption_1_parts(rows);
    BOOST_REQUIRE(parts.size() == 3u);
    const std::vector<std::pair<std::size_t, std::size_t>> pairs{{1, 2}, {2, 3}, {3, 4}}; // 0b->1, 1->2, 2->3
    for (std::size_t i = 0; i < 3; ++i)
    {
      const json &a = rows[pairs[i].first], &b = rows[pairs[i].second];
      BOOST_TEST(parts[i]["contact_length"].get<double>() ==
                 (b["alpha"].get<double>() - a["alpha"].get<double>()) / a["alpha"].get<double>());
      BOOST_TEST(parts[i]["no_load_speed"].get<double>() ==
                 (b["no_load_speed_m_s"].get<double>() - a["no_load_speed_m_s"].get<double>()) /
                   a["no_load_speed_m_s"].get<double>());
      // one convention: the audit's part is the decomposition table's own Δ of the later row, sign
      // included (the no-load speed is negative; the audit once used (x - y)/|y| there)
      BOOST_TEST(a["no_load_speed_m_s"].get<double>() < 0);
      BOOST_TEST(parts[i]["no_load_speed"].get<double>() == b["delta_relative"]["no_load_speed_m_s"].get<double>());
      BOOST_TEST(parts[i]["contact_length"].get<double>() == b["delta_relative"]["alpha"].get<double>());
    }
    BOOST_TEST(parts[0]["assumption"].get<std::string>().rfind("1a. ", 0) == 0u);
    BOOST_TEST(parts[2]["test"] == "decomposition row 3 against row 2");
  }

  json study    = d;
  study["rows"] = rows; // the report puts them back together as the study returned them
  const std::string md = usm::compare::decomposition_markdown(study);
  BOOST_TEST(md.find("| 7 | F_T fed back to the stator | fem |") != std::string::npos);
  BOOST_TEST(md.find(" ± ") != std::string::npos);
  BOOST_TEST(md.find("is each row's estimated discretisation error") != std::string::npos);
  BOOST_TEST(md.find("The largest change of α is at step ") != std::string::npos);
  BOOST_TEST(md.find("The largest change of the no-load speed is at step ") != std::string::npos);
}

// A member of a calibrated row's bar family whose own calibration fails leaves the calibration's
// part of the bar unknown, and the row's bars absent: never a bar without that part.
BOOST_AUTO_TEST_CASE(a_member_whose_calibration_fails_leaves_the_bar_out)
{
  const usm::Scene scene = scene_from(cheap_json());
  FakeCalibration  fake;
  auto calibrate = [&](const usm::Scene &s) {
    if (s.fem->cells_per_wavelength == 16)
      throw std::runtime_error("no bending pair (stand-in)");
    return fake(s);
  };
  const std::vector<DecompositionStep> chain = usm::compare::decomposition_chain(scene, calibrate);
  const DecompositionStep &one = chain[2];
  BOOST_TEST(one.unavailable.empty()); // the row's own mesh calibrated
  BOOST_REQUIRE(one.family_modulus_factors.size() == 3u);
  BOOST_TEST(std::isnan(one.family_modulus_factors[0]));
  BOOST_TEST(one.family_modulus_factors[1] == fake_factor("stress", 32));
  BOOST_TEST(one.family_modulus_factors[2] == one.scene.motor.stator.modulus_factor);
  BOOST_TEST(std::isnan(chain[3].family_modulus_factors[0])); // row 2: the failure is not tried again
  BOOST_TEST(fake.calls == 2);

  const json row = usm::compare::solve_decomposition_row(one, "coarsened");
  BOOST_REQUIRE(row["converged"].get<bool>());
  BOOST_TEST(row["member_modulus_factors"] == json({nullptr, fake_factor("stress", 32), fake_factor("stress", 64)}));
  BOOST_TEST(row["calibration_error"]["failure"] == "the modulus calibration failed on a member's mesh");
  for (const char *q : {"alpha", "c_m", "no_load_speed_m_s"})
    BOOST_TEST_CONTEXT(q)
    {
      BOOST_TEST(row[q].is_number());
      BOOST_TEST(row["error_estimates"][q]["held_factor_error_estimate"].is_number()); // the strip's part is known
      BOOST_TEST(row[std::string(q) + "_error_estimate"].is_null());                  // the whole bar is not
    }
}

// A row that fails is not computed, with its reason: never zeros.
BOOST_AUTO_TEST_CASE(a_failed_row_is_null_with_its_reason)
{
  json j = cheap_json();
  j["models"]["reduced"]["max_iterations"] = 1; // the reduced Newton cannot converge
  j["models"].erase("fem");
  const json d = usm::compare::run_decomposition(scene_from(j), {});
  const json &rows = d["rows"];
  BOOST_TEST(!d["converged"].get<bool>());
  BOOST_TEST(!rows[0]["converged"].get<bool>());
  BOOST_TEST(rows[0]["alpha"].is_null());
  BOOST_TEST(rows[0]["failure"].get<std::string>().rfind("normal contact: ", 0) == 0u);
  BOOST_TEST(rows[2]["failure"] == "the scene names no FE model (models.fem)");
  BOOST_TEST(rows[2]["no_load_speed_m_s"].is_null());
  const std::string md = usm::compare::decomposition_markdown(d);
  BOOST_TEST(md.find("- row 0: not computed (—): normal contact: ") != std::string::npos);
}

// The audit's assumption 1 reads each part's "within bars" from the later row's own flag
// (delta_resolved, against the row above it), not from a test of its own: rows written here by hand.
BOOST_AUTO_TEST_CASE(assumption_1_parts_read_the_rows_resolved_flags)
{
  auto row = [](const std::string &step, double alpha, double no_load) {
    return json{{"step", step},  {"converged", true}, {"alpha", alpha}, {"stall_force_n", 90.0}, {"no_load_speed_m_s", no_load},
                {"alpha_error_estimate", 0.05}, {"stall_force_n_error_estimate", 0.1}, {"no_load_speed_m_s_error_estimate", 0.05}};
  };
  json rows = json::array({row("0", 0.30, -0.40), row("0b", 0.31, -0.41), row("1", 0.32, -0.42), row("2", 0.33, -0.43),
                           row("3", 0.34, -0.44)});
  for (std::size_t i = 1; i < rows.size(); ++i)
  {
    json &r = rows[i], &p = rows[i - 1];
    for (const char *q : {"alpha", "stall_force_n", "no_load_speed_m_s"})
    {
      r["delta"][q]          = r[q].get<double>() - p[q].get<double>();
      r["delta_resolved"][q] = true; // the flags say resolved although |delta| is within the bars written above
    }
  }
  rows[2]["delta_resolved"]["alpha"]             = false; // 1 against 0b: alpha not resolved
  rows[4]["delta_resolved"]["no_load_speed_m_s"] = false; // 3 against 2: no-load speed not resolved
  rows[3]["delta_resolved"]["stall_force_n"]     = false; // 2 against 1: no change of the stall force: no mark
  const json parts = usm::compare::assumption_1_parts(rows);
  BOOST_REQUIRE(parts.size() == 3u);
  const std::string within = "; within the rows' error bars (no claim): ";
  BOOST_TEST(parts[0]["note"].get<std::string>().find(within + "contact_length") != std::string::npos);
  BOOST_TEST(parts[1]["note"].get<std::string>().find(within) == std::string::npos);
  BOOST_TEST(parts[2]["note"].get<std::string>().find(within + "no_load_speed") != std::string::npos);
  BOOST_TEST(parts[2]["note"].get<std::string>().find("contact_length") == std::string::npos);

  // a part whose rows are not neighbours has no delta between them: a programming error, named
  json swapped = rows;
  std::swap(swapped[0], swapped[1]); // 0b, 0, 1: row 1 follows row 0, not 0b
  BOOST_CHECK_THROW(usm::compare::assumption_1_parts(swapped), std::logic_error);
}

// Assumption 7 measured (comparisons/src/radial_variation.cpp): the planar scene at a radius, the
// audit items from the rows and the report section, on rows made here (no solve).
#define BOOST_TEST_MODULE radial_variation
#include <usm/compare/radial_variation.hpp>

#include <boost/test/unit_test.hpp>

#include <cmath>

using nlohmann::json;

namespace
{
usm::Scene reference() { return usm::load_scene(std::string(USM_SCENE_DIR) + "/reference.json"); }

json row(const std::string &step, const double alpha, const double alpha_bar, const double torque, const double speed)
{
  return {{"step", step}, {"chain", step[0] == 'm' ? "mean_radius" : "outer_radius"}, {"change", "c" + step}, {"converged", true},
          {"alpha", alpha}, {"alpha_error_estimate", alpha_bar}, {"b_m", 1e-3}, {"c_m", 1e-3}, {"stall_torque_n_m", torque},
          {"stall_torque_n_m_error_estimate", 1e-6}, {"no_load_speed_rad_s", speed}, {"no_load_speed_rad_s_error_estimate", 1e-4}};
}
} // namespace

BOOST_AUTO_TEST_CASE(planar_scene_at_a_radius_has_that_wavelength_and_the_annular_settings)
{
  const usm::Scene s = reference();
  const double r = 0.0272;
  const usm::Scene p = usm::compare::planar_scene_at_radius(s, r, 1.0);
  BOOST_TEST(std::abs(p.motor.wavelength_m - 2 * M_PI * r / s.motor.n_waves) < 1e-15);
  BOOST_TEST(p.motor.stator.modulus_factor == 1.0);
  BOOST_TEST(p.motor.rotor.rigid);
  BOOST_TEST((p.operating_point.excitation == usm::Excitation::first_harmonic));
  BOOST_TEST(p.fem->layer_model == "foundation");
  BOOST_TEST(p.fem->plane_condition == "stress");
  BOOST_TEST(!p.fem->tangential_coupling);
  // nothing else moves: the layer, the axial force and the amplitude are the scene's
  BOOST_TEST(p.motor.axial_force_n == s.motor.axial_force_n);
  BOOST_TEST(p.motor.layer.youngs_modulus_pa == s.motor.layer.youngs_modulus_pa);
  BOOST_TEST(*p.operating_point.stator_amplitude_m == *s.operating_point.stator_amplitude_m);
}

BOOST_AUTO_TEST_CASE(audit_items_name_the_changes_within_the_bars)
{
  // a1 against a0: alpha moves by 0.01 against a bar of 2e-4 (resolved), the torque by 1e-7
  // against 2e-6 (within the bars: named, no claim)
  json a0 = row("a0", 0.15, 1e-4, -2.2794, -9.65), a1 = row("a1", 0.16, 1e-4, -2.2794001, -9.59);
  json m0 = row("m0", 0.31, 1e-4, -2.2794, -9.65), m1 = row("m1", 0.31, 1e-4, -2.2794, -9.65);
  // deltas as run_radial_variation writes them (usm::compare::add_row_deltas)
  json rows = json::array();
  for (auto *r : {&m0, &m1, &a0, &a1})
    rows.push_back(*r);
  auto with_delta = [](json r, const json &prev) {
    json d = json::object(), res = json::object();
    for (const std::string q : {"alpha", "stall_torque_n_m", "no_load_speed_rad_s"})
    {
      d[q]   = (r[q].get<double>() - prev[q].get<double>()) / prev[q].get<double>();
      res[q] = std::abs(r[q].get<double>() - prev[q].get<double>()) >
               r[q + "_error_estimate"].get<double>() + prev[q + "_error_estimate"].get<double>();
    }
    r["delta_relative"] = d, r["delta_resolved"] = res;
    return r;
  };
  rows[1] = with_delta(m1, m0);
  rows[3] = with_delta(a1, a0);
  const json items = usm::compare::assumption_7_items(json{{"rows", rows}});
  BOOST_TEST_REQUIRE(items.size() == 2u); // 7a at r_a and at r_m; no strip rows (m2, a2) here
  const json &at_ra = items[0];
  BOOST_TEST(std::abs(at_ra["contact_length"].get<double>() - (0.16 / 0.15 - 1)) < 1e-12);
  const std::string note = at_ra["note"];
  BOOST_TEST(note.find("within the two rows' bars (no claim): stall_torque_n_m") != std::string::npos);
  BOOST_TEST(note.find("no_load_speed_rad_s") == std::string::npos); // resolved: 0.06 against 2e-4
  // the report marks the unresolved change
  const std::string md = usm::compare::radial_variation_markdown(json{{"rows", rows}, {"mean_radius_m", 0.0272}, {"outer_radius_m", 0.03}});
  BOOST_TEST(md.find("stall torque +0.0 % (within bars)") != std::string::npos); // the sentence, from the row
  BOOST_TEST(md.find("| a1 |") != std::string::npos);
  BOOST_TEST(usm::compare::assumption_7_items(json::object()).empty());
}

BOOST_AUTO_TEST_CASE(annular_section_shows_values_bars_and_observed_orders)
{
  json a{{"converged", true}, {"model", "m"}, {"excitation", "e"}, {"harmonics", 8}, {"stations", 3}, {"n_dofs", 10},
         {"mesh_family", "f"}, {"n_waves", 11}, {"mean_radius_m", 0.0272},
         {"stall_torque_n_m", -2.2794}, {"stall_torque_n_m_error_estimate", 1.6e-5},
         {"error_estimates", {{"stall_torque_n_m", {{"harmonics", {{"observed_order", 4.19}}}, {"mesh", {{"behaviour", "oscillatory"}}}}}}},
         {"zone", json::array({{{"radius_m", 0.0244}, {"b_m", 0.002}, {"c_m", 0.003}}, {{"radius_m", 0.03}, {"b_m", 0.001}, {"c_m", 0.001}}})}};
  const std::string md = usm::compare::annular_markdown(a);
  BOOST_TEST(md.find("| stall torque [N m] | -2.2794 | 1.6e-05 | 4.19 | oscillatory |") != std::string::npos);
  // alpha = (b + c) / (2 pi r / n_w) at r_a: 2 mm over 17.14 mm
  BOOST_TEST(md.find("| 30.00 | 1.0000 | 1.0000 | 0.1167 |") != std::string::npos);
  BOOST_TEST(usm::compare::annular_markdown(json{{"converged", false}, {"failure", "why"}}).find("not computed: why") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(annular_convergence_rows_list_both_families_with_members_and_bars)
{
  const json mesh = {{"family", {-2.283544, -2.283051, -2.282725}}, {"behaviour", "monotone"}, {"observed_order", 0.60},
                     {"error", 1.9e-3}, {"value", -2.282725}};
  const json harmonics = {{"family", {-2.28303, -2.282725, -2.28272}}, {"behaviour", "monotone"}, {"observed_order", 2.85},
                          {"error", 9.3e-5}, {"value", -2.282725}};
  const json a{{"converged", true}, {"harmonics", 8}, {"harmonic_family", {4, 8, 16}}, {"mesh_family", "f"},
               {"error_estimates",
                {{"stall_torque_n_m", {{"harmonics", harmonics}, {"mesh", mesh}}},
                 {"f_free_hz", {{"family", {101433.82, 101431.09, 101430.91}}, {"behaviour", "monotone"}, {"observed_order", 3.9},
                                {"error", 0.24}, {"value", 101431.09}}}}}};
  const std::string md = usm::compare::annular_convergence_markdown(a);
  BOOST_TEST_MESSAGE(md);
  BOOST_TEST(md.find("| stall torque [N m] | mesh | -2.283544, -2.283051, -2.282725 | monotone | 0.60 | 8.3e-04 |") != std::string::npos);
  BOOST_TEST(md.find("| stall torque [N m] | harmonics | -2.28303, -2.282725, -2.28272 | monotone | 2.85 | 4.1e-05 |") != std::string::npos);
  // the frequency has its mesh family only, shown in kHz
  BOOST_TEST(md.find("| free frequency, order n_w [kHz] | mesh | 101.4338, 101.4311, 101.4309 | monotone | 3.90 | 2.4e-06 |") !=
             std::string::npos);
  BOOST_TEST(md.find("no-load") == std::string::npos); // no estimate, no row
  BOOST_TEST(usm::compare::annular_convergence_markdown(json{{"converged", false}}).empty());
}

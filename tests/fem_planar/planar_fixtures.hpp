// Shared fixtures of the planar FE test programs (tests/fem_planar/test_planar_*.cpp): the scenes
// the stages are tested on and the helpers their checks use. Every expected value is derived in the
// tests independently of the model code.
#pragma once

#include "../support/quiet_options.hpp"

#include <usm/derived.hpp>
#include <usm/fem/planar.hpp>
#include <usm/reduced/studies.hpp>

#include <boost/test/unit_test.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace planar_test
{
using nlohmann::json;

inline json reference_json()
{
  std::ifstream in(std::string(USM_SCENE_DIR) + "/reference.json");
  BOOST_REQUIRE(in.good());
  json j;
  in >> j;
  j["models"].erase("reduced");
  j["models"]["fem"] = {{"degree", 2},
                        {"cells_per_wavelength", 64},
                        {"plane_condition", "stress"},
                        {"layer_model", "foundation"}};
  j["studies"] = {{"normal_contact", json::object()}};
  return j;
}

inline usm::Scene scene_from(const json &j) { return usm::parse_scene(j.dump(), "test-scene.json"); }

using usm::test::quiet;

/// Winkler limit, derived independently: rigid rotor, stator w cos(kx), layer k_z:
/// k_z w (2/k)(sin th - th cos th) = p lambda = F_axial / n_w, c = th / k.
inline double winkler_c(const usm::Scene &s, double w)
{
  const usm::Derived d = usm::derive(s);
  const double rhs = s.motor.axial_force_n / s.motor.n_waves * d.k / (2 * d.k_z * w);
  double a = 0, b = M_PI;
  for (int i = 0; i < 200; ++i)
  {
    const double m = 0.5 * (a + b);
    (std::sin(m) - m * std::cos(m) < rhs ? a : b) = m;
  }
  return 0.5 * (a + b) / d.k;
}

/// A slender, effectively rigid stator of height lambda/div with E scaled to keep E h^3.
inline json slender_stiff(int div, int cells)
{
  json j = reference_json();
  const double h = 0.0234 / div;
  j["motor"]["stator"]["height_m"]          = h;
  j["motor"]["stator"]["youngs_modulus_pa"] = 1.1e11 * 3000 * std::pow(0.00654 / h, 3);
  j["operating_point"]["excitation"]        = "first_harmonic";
  j["motor"]["layer"]["normal_damping_factor"] = 0.0;
  j["models"]["fem"]["cells_per_wavelength"] = cells;
  return j;
}

/// An elastic, Poisson-free layer (where the continuum and the point layer must agree) of the given
/// model, with the continuum's penalty eps_N in units of k_z.
inline json thin_elastic_layer(json j, const std::string &layer_model, double penalty)
{
  j["motor"]["layer"]["loss_tangent"]         = 0.0;
  j["motor"]["layer"]["poisson_ratio"]        = 0.0;
  j["models"]["fem"]["layer_model"]           = layer_model;
  j["models"]["fem"]["normal_penalty_factor"] = penalty;
  j["models"]["fem"]["max_iterations"]        = 60;
  return j;
}

/// slender_stiff with a flexible rotor strip of height lambda/div whose beam properties E I_r and
/// rho A_r are the reference rotor's (E and rho scaled with the height).
inline json slender_flexible(int div, int cells)
{
  json j = slender_stiff(div, cells);
  const double h = 0.0234 / div, h0 = 0.0035;
  j["motor"]["rotor"]["rigid"]             = false;
  j["motor"]["rotor"]["height_m"]          = h;
  j["motor"]["rotor"]["youngs_modulus_pa"] = 7e10 * std::pow(h0 / h, 3);
  j["motor"]["rotor"]["density_kg_m3"]     = 2650 * h0 / h;
  j["models"]["reduced"]                   = {{"harmonics", 32}};
  return j;
}

inline json slender_tangential(int div, int cells, double rotor_speed, bool coupled)
{
  json j = slender_stiff(div, cells);
  j["operating_point"]["rotor_speed_m_s"]     = rotor_speed;
  j["models"]["fem"]["tangential_coupling"]   = coupled;
  j["models"]["reduced"]                      = {{"harmonics", 32}};
  return j;
}

/// "p1 p2 ... | reduced q1 q2 ..." for the test log
inline std::string transitions_text(const std::vector<double> &fe, const std::vector<double> &reduced)
{
  std::ostringstream tp;
  for (double x : fe)
    tp << " " << x;
  tp << " | reduced";
  for (double x : reduced)
    tp << " " << x;
  return tp.str();
}

inline usm::fem::SolveOptions quiet_tangential()
{
  usm::fem::SolveOptions o = quiet();
  o.tangential             = true;
  return o;
}

/// The stator's relative power imbalance: excitation against the power through the contact.
inline double stator_imbalance(const usm::fem::PowerBalance &p)
{
  return std::abs(p.excitation - p.stator_to_layer_normal - p.stator_to_layer_tangential) / p.excitation;
}
} // namespace planar_test

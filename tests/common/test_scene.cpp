// Scene reading: the reference scene loads, derived quantities follow eqs. (5), (8), (28), (31),
// (32), and every kind of bad input is an error naming the key and the file.
#define BOOST_TEST_MODULE scene
#include <boost/test/unit_test.hpp>

#include <usm/derived.hpp>
#include <usm/results.hpp>
#include <usm/scene.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
const std::string reference = std::string(USM_SCENE_DIR) + "/reference.json";

std::string reference_text()
{
  std::ifstream in(reference);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Expects a SceneError whose message contains every one of `parts`.
void expect_error(const std::string &text, const std::vector<usm::Override> &ov,
                  const std::vector<std::string> &parts)
{
  try
  {
    usm::parse_scene(text, "scene.json", ov);
    BOOST_ERROR("no error raised");
  }
  catch (const usm::SceneError &e)
  {
    const std::string msg = e.what();
    for (const auto &p : parts)
      BOOST_TEST(msg.find(p) != std::string::npos, "message '" << msg << "' lacks '" << p << "'");
  }
}

std::string replace(std::string s, const std::string &from, const std::string &to)
{
  const auto pos = s.find(from);
  BOOST_REQUIRE(pos != std::string::npos);
  return s.replace(pos, from.size(), to);
}
} // namespace

BOOST_AUTO_TEST_CASE(reference_scene_and_derived_quantities)
{
  const usm::Scene s = usm::load_scene(reference);
  BOOST_TEST(s.name == "reference");
  BOOST_TEST(s.motor.n_waves == 11);
  BOOST_TEST(*s.operating_point.stator_amplitude_m == 2e-6);
  const usm::Derived d = usm::derive(s);
  const double k = 2 * M_PI / 0.0234;
  BOOST_TEST(d.k == k, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.v_w == 2 * M_PI * 42200 / k, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.v_d == -d.v_w, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.k_z == 0.0056 * 1e9 / 2e-4, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.k_x == 0.0056 * 1e9 / 2.6 / 2e-4, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.d_z / d.k_z == 0.1 / (2 * M_PI * 42200), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.d_x / d.k_x == 0.1 / (2 * M_PI * 42200), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.EI_s == 0.33e11 * 0.02 * std::pow(0.00654, 3) / 12, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(d.p == 900 / (11 * 0.0234), boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(overrides)
{
  const usm::Scene s = usm::parse_scene(reference_text(), "x.json",
                                        {usm::parse_override("motor.stator.width_m=0.0056"),
                                         usm::parse_override("models.reduced.harmonics=8")});
  BOOST_TEST(s.motor.stator.width_m == 0.0056);
  BOOST_TEST(s.reduced->harmonics == 8);
  expect_error(reference_text(), {usm::parse_override("motor.stator.widht_m=1")},
               {"scene.json", "motor.stator.widht_m", "unknown key"});
  BOOST_CHECK_THROW(usm::parse_override("novalue"), usm::SceneError);
}

BOOST_AUTO_TEST_CASE(bad_input_names_key_and_file)
{
  const std::string t = reference_text();
  expect_error(replace(t, "\"n_waves\": 11", "\"n_waves\": 11, \"colour\": 3"), {},
               {"scene.json", "motor.colour", "unknown key"});
  expect_error(replace(t, "\"friction_coefficient\": 0.1", "\"friction_coefficient\": \"high\""), {},
               {"scene.json", "motor.friction_coefficient", "expected a number"});
  expect_error(replace(t, "\"height_m\": 0.0002", "\"height_m\": -0.0002"), {},
               {"scene.json", "motor.layer.height_m", "out of range"});
  expect_error(replace(t, "\"wavelength_m\": 0.0234,", ""), {},
               {"scene.json", "motor.wavelength_m", "missing"});
  expect_error(replace(t, "\"square_wave\"", "\"triangle\""), {},
               {"operating_point.excitation", "not one of"});
  expect_error(replace(t, "\"harmonics\": 16", "\"harmonics\": 2.5"), {},
               {"models.reduced.harmonics", "integer"});
  expect_error(replace(t, "\"stator_amplitude_m\": 2e-06", "\"stator_amplitude_m\": 2e-06, \"moment_amplitude_n\": 1"),
               {}, {"exactly one"});
  expect_error(replace(t, "\"normal_contact\": {}", "\"normal_contact\": {}, \"dance\": {}"), {},
               {"studies.dance", "unknown key"});
  expect_error("{ not json", {}, {"scene.json", "not valid JSON"});
  BOOST_CHECK_THROW(usm::load_scene("/nonexistent/scene.json"), usm::SceneError);
  try
  {
    usm::load_scene("/nonexistent/scene.json");
  }
  catch (const usm::SceneError &e)
  {
    BOOST_TEST(std::string(e.what()).find("/nonexistent/scene.json") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(study_restriction)
{
  usm::Scene s = usm::load_scene(reference);
  usm::restrict_to_study(s, "speed_force");
  BOOST_TEST(s.studies.names() == std::vector<std::string>{"speed_force"});
  BOOST_CHECK_THROW(usm::restrict_to_study(s, "resonance"), usm::SceneError);
}

// write_atomically leaves no temporary behind when the rename fails (the target is a folder), and a
// study's files are taken back by discard_outputs_since (issue 12, item 7).
BOOST_AUTO_TEST_CASE(atomic_writes_leave_no_debris)
{
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("usm-atomic-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "summary.json"); // a folder where the file should go
  BOOST_CHECK_THROW(usm::write_atomically((dir / "summary.json").string(), "{}"), usm::IOError);
  for (const auto &e : fs::directory_iterator(dir))
    BOOST_TEST(e.path().filename().string().find("tmp") == std::string::npos, e.path());

  const std::size_t mark = usm::output_mark();
  usm::write_atomically((dir / "a.csv").string(), "x\n1\n");
  usm::write_atomically((dir / "b.csv").string(), "x\n2\n");
  BOOST_TEST(fs::exists(dir / "a.csv"));
  usm::discard_outputs_since(mark);
  BOOST_TEST(!fs::exists(dir / "a.csv"));
  BOOST_TEST(!fs::exists(dir / "b.csv"));
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(winkler_half_angle_balances_the_preload)
{
  // A cos(kx) pressed into a Winkler layer k_z by the preload p per unit length: the zone |kx| <
  // theta carries p lambda. Checked by Simpson's rule on the pressure, not by the closed form.
  const double lambda = 0.0234, k = 2 * M_PI / lambda, k_z = 2.8e10, p = 900 / (11 * lambda);
  for (const double A : {0.3e-6, 1e-6, 2e-6, 8e-6})
  {
    const double kappa = p * lambda * k / (2 * k_z * A);
    const double theta = usm::winkler_half_angle(kappa), c = theta / k;
    BOOST_TEST_REQUIRE(theta > 0.0);
    BOOST_TEST_REQUIRE(theta < M_PI);
    const int n = 2000;
    double    load = 0;
    for (int i = 0; i <= n; ++i)
    {
      const double x = -c + 2 * c * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      load += w * k_z * A * (std::cos(k * x) - std::cos(theta));
    }
    load *= 2 * c / n / 3;
    BOOST_TEST(load == p * lambda, boost::test_tools::tolerance(1e-10));
  }
  // small kappa: sin t - t cos t = t^3/3 + O(t^5); kappa >= pi: full contact
  BOOST_TEST(usm::winkler_half_angle(1e-9) == std::cbrt(3e-9), boost::test_tools::tolerance(1e-6));
  BOOST_TEST(usm::winkler_half_angle(M_PI) == M_PI);
  BOOST_TEST(usm::winkler_half_angle(10.0) == M_PI);
}

BOOST_AUTO_TEST_CASE(lame_constants_of_the_plane_conditions)
{
  // plane strain: the 3D constants; plane stress: lambda* + 2 mu = E / (1 - nu^2) (the plate
  // modulus) and lambda* = E nu / (1 - nu^2)
  const double E = 0.33e11, nu = 0.3;
  const auto   strain = usm::lame_constants(E, nu, false), stress = usm::lame_constants(E, nu, true);
  BOOST_TEST(strain.mu == E / 2.6, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(strain.lambda == E * nu / (1.3 * 0.4), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(stress.mu == strain.mu);
  BOOST_TEST(stress.lambda + 2 * stress.mu == E / (1 - nu * nu), boost::test_tools::tolerance(1e-14));
  BOOST_TEST(stress.lambda == E * nu / (1 - nu * nu), boost::test_tools::tolerance(1e-14));
}

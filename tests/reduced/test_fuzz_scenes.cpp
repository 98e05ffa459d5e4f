// Fuzz-style check of the reliability contract (issue 12): a few hundred mutated scenes (random key
// deletions, type swaps, extreme values, broken text) fed to usm-reduced. Every run must end with
// exit status 0, 1 or 2 (never a crash, a signal or 3), and
//   0: a summary that is converged and admissible, checked here against the mutated scene itself
//      (target amplitude met, |F_motor| <= mu F_axial, a contact zone within one wavelength);
//   1: a one-line reason on stderr that names the scene file;
//   2: a summary marked "converged": false.
// Seeded, so that every run of the test feeds the same scenes.
#define BOOST_TEST_MODULE fuzz_scenes
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <usm/process.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace
{
using nlohmann::json;
namespace fs = std::filesystem;

std::string read_text(const fs::path &p)
{
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Paths "a/b/c" of every leaf below the given sections.
void leaves(const json &j, const std::string &prefix, std::vector<std::string> &out)
{
  for (auto it = j.begin(); it != j.end(); ++it)
  {
    const std::string p = prefix + "/" + it.key();
    if (it->is_object() && !it->empty())
      leaves(*it, p, out);
    else
      out.push_back(p);
  }
}

json extreme_value(std::mt19937 &rng, const json &old, const std::string &path)
{
  // resource knobs get bounded extremes: the test is about admissibility, not about run time
  if (path.find("harmonics") != std::string::npos || path.find("max_iterations") != std::string::npos)
  {
    const std::vector<json> bounded{0, -1, 1, 2, 64, 1000000000000000LL, 3.5, "many"};
    return bounded[rng() % bounded.size()];
  }
  const double x = old.is_number() ? old.get<double>() : 1.0;
  const std::vector<json> values{0.0, -1.0, -x, 1e-300, 1e-30, 1e-10, 1e10, 1e20, 9e29, 1e30, 1e300, -1e300,
                                 x * 1e6, x * 1e-6, x * 1.5, 18446744073709551615ULL, 7, x * 10, x * 0.1,
                                 x * 100, x * 0.01, x * 1e3, x * 1e-3, x * 3, x * 0.3};
  return values[rng() % values.size()];
}

json other_type(std::mt19937 &rng)
{
  const std::vector<json> values{"text", true, nullptr, json::array({1, 2}), json::object(), "", json::array()};
  return values[rng() % values.size()];
}
} // namespace

BOOST_AUTO_TEST_CASE(mutated_scenes_keep_the_exit_contract)
{
  json base = json::parse(std::ifstream(USM_SCENE_DIR "/reference.json"));
  base["name"] = "fuzz";
  base["models"].erase("fem");
  base["models"]["reduced"]["harmonics"] = 8;
  base["studies"] = {{"normal_contact", json::object()}};

  std::vector<std::string> paths;
  for (const char *section : {"motor", "operating_point", "models"})
    leaves(base[section], std::string("/") + section, paths);

  const fs::path dir = fs::temp_directory_path() / ("usm-fuzz-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::mt19937 rng(20261217);
  int counts[4] = {0, 0, 0, 0};
  const int n_scenes = 300;
  for (int i = 0; i < n_scenes; ++i)
  {
    json scene = base;
    std::string what;
    const int n_mutations = 1 + static_cast<int>(rng() % 2);
    for (int m = 0; m < n_mutations; ++m)
    {
      const std::string &p = paths[rng() % paths.size()];
      const json::json_pointer ptr(p);
      if (!scene.contains(ptr))
        continue;
      const unsigned kind = rng() % 10;
      if (kind < 1)
      {
        scene.at(ptr.parent_pointer()).erase(ptr.back());
        what += " delete " + p;
      }
      else if (kind < 2)
      {
        scene[ptr] = other_type(rng);
        what += " " + p + "=" + scene[ptr].dump();
      }
      else
      {
        scene[ptr] = extreme_value(rng, scene[ptr], p);
        what += " " + p + "=" + scene[ptr].dump();
      }
    }
    if (rng() % 20 == 0) // moment instead of amplitude, both, or broken text
      scene["operating_point"]["moment_amplitude_n"] = 0.5, what += " +moment";
    std::string text = scene.dump(1);
    if (rng() % 25 == 0)
      text = text.substr(0, text.size() / 2), what += " truncated";

    const fs::path file = dir / ("scene" + std::to_string(i) + ".json");
    const fs::path out  = dir / ("out" + std::to_string(i));
    std::ofstream(file) << text;
    const fs::path err_file = dir / "stderr.txt";
    const usm::ProcessResult r = usm::run_process({USM_REDUCED_PROGRAM, file.string(), "--out", out.string(), "--quiet"},
                                                  {"", err_file.string(), 120.0});
    const std::string err = read_text(err_file);
    BOOST_TEST_CONTEXT("scene " << i << ":" << what << "; stderr: " << err.substr(0, 400))
    {
      BOOST_TEST(!r.signalled);
      BOOST_TEST(!r.timed_out);
      BOOST_TEST((r.exit_status == 0 || r.exit_status == 1 || r.exit_status == 2), "exit status " << r.exit_status);
      if (r.exit_status >= 0 && r.exit_status <= 3)
        ++counts[r.exit_status];
      if (r.exit_status == 1)
        BOOST_TEST(err.find(file.string()) != std::string::npos, "stderr names the scene file");
      if (r.exit_status == 0 || r.exit_status == 2)
      {
        BOOST_REQUIRE(fs::exists(out / "summary.json"));
        const json s = json::parse(read_text(out / "summary.json"));
        BOOST_TEST(s["converged"].get<bool>() == (r.exit_status == 0));
        if (r.exit_status == 0)
        {
          // admissible, judged from the scene itself (not from the model's own checks)
          const json &nc = s["normal_contact"];
          const double lambda = scene["motor"]["wavelength_m"].get<double>();
          BOOST_TEST(nc["b_m"].get<double>() + nc["c_m"].get<double>() <= lambda * (1 + 1e-12));
          if (scene["operating_point"].contains("stator_amplitude_m"))
          {
            const double target = scene["operating_point"]["stator_amplitude_m"].get<double>();
            BOOST_TEST(std::abs(nc["stator_amplitude_m"].get<double>() - target) <= 1e-5 * target);
          }
          if (nc.contains("tangential"))
          {
            const double mu = scene["motor"]["friction_coefficient"].get<double>();
            const double f  = scene["motor"]["axial_force_n"].get<double>();
            BOOST_TEST(std::abs(nc["tangential"]["motor_force_n"].get<double>()) <= mu * f * (1 + 1e-6));
          }
        }
      }
    }
    fs::remove_all(out);
  }
  BOOST_TEST_MESSAGE("exit 0: " << counts[0] << ", 1: " << counts[1] << ", 2: " << counts[2] << ", 3: " << counts[3]);
  // the mutations must exercise every outcome the contract names, or the test says little
  BOOST_TEST(counts[0] > 10);
  BOOST_TEST(counts[1] > 10);
  fs::remove_all(dir);
}

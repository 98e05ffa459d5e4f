// usm-regress: checks a summary.json against a baseline of headline quantities.
//
//   usm-regress out/regression/summary.json comparisons/baselines/regression_reduced.json
//   usm-regress ... --update      (rewrites the baseline's values from the summary)
//
// The baseline lists {"pointer": JSON pointer, "value": number, "relative_tolerance": number,
// "absolute_tolerance": number (optional)}. A quantity beyond its tolerance, or missing, fails
// with its old value, new value and tolerance.
#include <usm/results.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

int main(int argc, char **argv)
{
  CLI::App    app{"Checks a summary.json against a regression baseline", "usm-regress"};
  std::string summary_file, baseline_file;
  bool        update = false;
  app.add_option("summary", summary_file, "summary.json of a run")->required()->check(CLI::ExistingFile);
  app.add_option("baseline", baseline_file, "baseline file")->required()->check(CLI::ExistingFile);
  app.add_flag("--update", update, "rewrite the baseline values from the summary");
  CLI11_PARSE(app, argc, argv);
  try
  {
    const auto summary  = nlohmann::json::parse(std::ifstream(summary_file));
    auto       baseline = nlohmann::json::parse(std::ifstream(baseline_file));
    if (!summary.value("converged", false))
    {
      std::cerr << "usm-regress: " << summary_file << " is not a converged run\n";
      return 1;
    }
    int failures = 0;
    for (auto &q : baseline["quantities"])
    {
      const std::string p = q["pointer"];
      const nlohmann::json::json_pointer ptr(p);
      if (!summary.contains(ptr) || !summary.at(ptr).is_number())
      {
        std::cerr << fmt::format("FAIL {}: missing in {}\n", p, summary_file);
        ++failures;
        continue;
      }
      const double now = summary.at(ptr).get<double>();
      if (update)
      {
        q["value"] = now;
        continue;
      }
      const double old = q["value"].get<double>();
      const double tol = q.value("relative_tolerance", 0.0) * std::abs(old) + q.value("absolute_tolerance", 0.0);
      const bool   ok  = std::abs(now - old) <= tol;
      (ok ? std::cout : std::cerr) << fmt::format("{} {}: old {:.10g}, new {:.10g}, difference {:.3g}, tolerance {:.3g}\n",
                                                  ok ? "ok  " : "FAIL", p, old, now, now - old, tol);
      failures += !ok;
    }
    if (update)
    {
      usm::write_json(baseline_file, baseline);
      std::cout << "usm-regress: baseline " << baseline_file << " updated\n";
      return failures ? 1 : 0;
    }
    if (failures)
      std::cerr << fmt::format("usm-regress: {} quantities moved beyond their tolerance\n", failures);
    return failures ? 1 : 0;
  }
  catch (const std::exception &e)
  {
    std::cerr << "usm-regress: " << e.what() << "\n";
    return 1;
  }
}

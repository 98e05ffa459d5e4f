// usm-regress: checks a summary.json against a baseline of headline quantities.
//
//   usm-regress out/regression/summary.json comparisons/baselines/regression_reduced.json
//   usm-regress ... --update      (rewrites the baseline's values from the summary)
//
// The baseline is {"quantities": [{"pointer": JSON pointer, "value": number,
// "relative_tolerance": number >= 0, "absolute_tolerance": number >= 0 (optional)}, ...]} with at
// least one quantity and no other keys, so that a damaged baseline can never pass. A quantity
// beyond its tolerance, or missing, fails with its old value, new value and tolerance.
// Exit status (contracts.md): 0 every quantity within tolerance; 1 bad input (a baseline or summary
// that is not valid, a summary of a run that did not converge); 2 a quantity moved beyond its
// tolerance or is missing; 3 other errors (I/O).
#include <usm/cli.hpp>
#include <usm/exit_status.hpp>
#include <usm/results.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <set>

namespace
{
using nlohmann::json;

json read_json(const std::string &file)
{
  std::ifstream in(file);
  if (!in)
    throw usm::InputError(file + ": cannot be read");
  try
  {
    return json::parse(in);
  }
  catch (const json::exception &e)
  {
    throw usm::InputError(fmt::format("{}: not valid JSON: {}", file, e.what()));
  }
}

struct Quantity
{
  std::string pointer;
  double      value, relative_tolerance, absolute_tolerance;
};

/// Every entry checked: a damaged baseline is bad input, never a vacuous pass.
std::vector<Quantity> read_baseline(const json &baseline, const std::string &file, const bool updating)
{
  auto fail = [&](const std::string &where, const std::string &what) -> void {
    throw usm::InputError(fmt::format("{}: {}: {}", file, where, what));
  };
  if (!baseline.is_object())
    fail("baseline", "expected an object {\"quantities\": [...]}");
  for (const auto &[key, v] : baseline.items())
    if (key != "quantities" && key != "description")
      fail("key '" + key + "'", "unknown key (a baseline has \"quantities\" and an optional \"description\")");
  if (!baseline.contains("quantities") || !baseline["quantities"].is_array())
    fail("key 'quantities'", "missing or not an array");
  if (baseline["quantities"].empty())
    fail("key 'quantities'", "no quantity: an empty baseline checks nothing");
  std::vector<Quantity> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < baseline["quantities"].size(); ++i)
  {
    const json &q = baseline["quantities"][i];
    const std::string where = fmt::format("quantities[{}]", i);
    if (!q.is_object())
      fail(where, "expected an object");
    for (const auto &[key, v] : q.items())
      if (key != "pointer" && key != "value" && key != "relative_tolerance" && key != "absolute_tolerance" && key != "note")
        fail(where, "unknown key '" + key + "'");
    if (!q.contains("pointer") || !q["pointer"].is_string() || q["pointer"].get<std::string>().empty() ||
        q["pointer"].get<std::string>()[0] != '/')
      fail(where, "'pointer' must be a JSON pointer such as \"/normal_contact/c_m\"");
    Quantity e{q["pointer"].get<std::string>(), NAN, 0, 0};
    const std::string at = where + " (" + e.pointer + ")";
    if (!seen.insert(e.pointer).second)
      fail(at, "listed twice");
    if (!q.contains("relative_tolerance") && !q.contains("absolute_tolerance"))
      fail(at, "needs 'relative_tolerance' and/or 'absolute_tolerance'");
    for (const char *t : {"relative_tolerance", "absolute_tolerance"})
      if (q.contains(t) && (!q[t].is_number() || !(q[t].get<double>() >= 0) || !std::isfinite(q[t].get<double>())))
        fail(at, std::string("'") + t + "' must be a finite number >= 0");
    e.relative_tolerance = q.value("relative_tolerance", 0.0);
    e.absolute_tolerance = q.value("absolute_tolerance", 0.0);
    if (!updating && (!q.contains("value") || !q["value"].is_number()))
      fail(at, "'value' must be a number");
    if (q.contains("value") && q["value"].is_number())
      e.value = q["value"].get<double>();
    out.push_back(e);
  }
  return out;
}
} // namespace

int main(int argc, char **argv)
{
  return usm::run_guarded("usm-regress", [&]() -> int {
    CLI::App    app{"Checks a summary.json against a regression baseline", "usm-regress"};
    std::string summary_file, baseline_file;
    bool        update = false;
    app.add_option("summary", summary_file, "summary.json of a run")->required()->check(CLI::ExistingFile);
    app.add_option("baseline", baseline_file, "baseline file")->required()->check(CLI::ExistingFile);
    app.add_flag("--update", update, "rewrite the baseline values from the summary");
    int code = 0;
    if (!usm::parse_arguments(app, argc, argv, code))
      return code;

    const json summary  = read_json(summary_file);
    json       baseline = read_json(baseline_file);
    const auto quantities = read_baseline(baseline, baseline_file, update);
    if (!summary.is_object() || !summary.value("converged", false))
      throw usm::InputError(summary_file + ": not a converged run (\"converged\" is not true)");

    int failures = 0;
    for (std::size_t i = 0; i < quantities.size(); ++i)
    {
      const Quantity &q = quantities[i];
      const json::json_pointer ptr(q.pointer);
      if (!summary.contains(ptr) || !summary.at(ptr).is_number())
      {
        std::cerr << fmt::format("FAIL {}: missing in {} (baseline {}, quantities[{}])\n", q.pointer, summary_file,
                                 baseline_file, i);
        ++failures;
        continue;
      }
      const double now = summary.at(ptr).get<double>();
      if (update)
      {
        baseline["quantities"][i]["value"] = now;
        continue;
      }
      const double tol = q.relative_tolerance * std::abs(q.value) + q.absolute_tolerance;
      const bool   ok  = std::abs(now - q.value) <= tol;
      (ok ? std::cout : std::cerr) << fmt::format("{} {}: old {:.10g}, new {:.10g}, difference {:.3g}, tolerance {:.3g}\n",
                                                  ok ? "ok  " : "FAIL", q.pointer, q.value, now, now - q.value, tol);
      failures += !ok;
    }
    if (update)
    {
      if (failures) // a baseline that names a key the summary lacks is not rewritten
      {
        std::cerr << fmt::format("usm-regress: {} baselined quantities are missing in {}; baseline {} not updated\n",
                                 failures, summary_file, baseline_file);
        return usm::exit_not_converged;
      }
      usm::write_json(baseline_file, baseline);
      std::cout << "usm-regress: baseline " << baseline_file << " updated\n";
      return usm::exit_success;
    }
    std::cout << fmt::format("usm-regress: {} quantities checked, {} beyond tolerance ({})\n", quantities.size(),
                             failures, baseline_file);
    return failures ? usm::exit_not_converged : usm::exit_success;
  });
}

// The decomposition study in words (decomposition.hpp): the report's table with every row's error
// bar, the sentences generated from the rows, and the audit's assumption 1 split by them. Nothing
// here solves anything.
#include <usm/compare/decomposition.hpp>
#include "harness_support.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace usm::compare
{
using nlohmann::json;

using support::num;

json assumption_1_parts(const json &rows)
{
  json items = json::array();
  // the row of a step, and the row before it (the one its delta is against)
  auto row = [&](const std::string &step, const json **previous) -> const json * {
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].value("step", std::string()) == step)
      {
        *previous = i > 0 ? &rows[i - 1] : nullptr;
        return &rows[i];
      }
    return nullptr;
  };
  auto part = [&](const std::string &name, const std::string &from, const std::string &to, const std::string &note) {
    const json *before = nullptr, *ignored = nullptr;
    const json *a = row(from, &ignored), *b = row(to, &before);
    if (!a || !b || !a->value("converged", false) || !b->value("converged", false))
      return;
    if (before != a) // the parts read the later row's delta (add_deltas: against the row above it)
      throw std::logic_error(fmt::format("assumption_1_parts: decomposition row {} does not follow row {}", to, from));
    json        item{{"assumption", name}, {"test", fmt::format("decomposition row {} against row {}", to, from)},
                     {"resonance_frequency", nullptr}};
    std::string unresolved;
    const json  resolved = b->value("delta_resolved", json::object()), delta = b->value("delta", json::object());
    for (const auto &[key, q] : {std::pair<std::string, std::string>{"contact_length", "alpha"},
                                 {"stall_force", "stall_force_n"},
                                 {"no_load_speed", "no_load_speed_m_s"}})
    {
      const double x = (*b).value(q, json()).is_number() ? (*b)[q].get<double>() : NAN;
      const double y = (*a).value(q, json()).is_number() ? (*a)[q].get<double>() : NAN;
      item[key]      = num(support::relative_change(x, y));
      // a computed change the two rows' bars do not resolve (the row's own flag, decomposition.cpp)
      const json r = resolved.value(q, json()), d = delta.value(q, json());
      if (r.is_boolean() && !r.get<bool>() && d.is_number() && d.get<double>() != 0)
        unresolved += (unresolved.empty() ? "" : ", ") + key;
    }
    item["note"] = note + (unresolved.empty() ? "" : "; within the rows' error bars (no claim): " + unresolved);
    items.push_back(item);
  };
  part("1a. beam vs 2D strip at matched free k-mode (first harmonic)", "0b", "1",
       "the FE strip with its modulus calibrated to the beam's free frequency against the beam: the kinematics of the "
       "thick stator together with everything else the strip differs in at the higher harmonics; not further isolated");
  part("1b. excitation's harmonics (square wave), FE at matched free k-mode", "1", "2",
       "the square wave's higher harmonics on the calibrated strip (beam: row 0b against 0)");
  part("1c. dispersion mismatch: the paper's modulus factor on the 2D strip", "2", "3",
       "the strip's free k-mode moves from the beam's frequency to its own at the scene's factor; the dispersion "
       "diagnostics flag the harmonics near a branch");
  return items;
}

namespace
{
std::string value(const json &v, const char *format)
{
  return v.is_number() ? fmt::format(fmt::runtime(format), v.get<double>()) : "—";
}

std::string percent(const json &v)
{
  if (!v.is_number())
    return "—";
  return v.get<double>() == 0 ? "0" : fmt::format("{:+.1f} %", 100 * v.get<double>()); // 0: the same state (no "-0.0 %")
}

/// How the rows' ± were computed (studies.decomposition.error_bars).
std::string error_bar_note(const json &d)
{
  const std::string kind = d.value("error_bars", std::string("none"));
  if (kind == "none")
    return "The rows carry no error bars (studies.decomposition.error_bars = none).\n\n";
  return std::string("± is each row's estimated discretisation error (Richardson / Roache GCI, usm/convergence.hpp), "
                     "solved in this run for that row: reduced rows from N, 2N, 4N harmonics (the row is N); FE rows from ") +
         (kind == "bracketing" ? "the row's mesh coarsened and refined by 2 in every direction (the row is the middle member)"
                               : "the row's mesh coarsened by 4 and by 2 in every direction (the row is the finest member)") +
         "; a row with the calibrated modulus adds the calibration's own mesh error: the factor calibrated on each member's "
         "mesh gives its bar (at the eigenvalue's order 2p), times the row's sensitivity to the factor "
         "(`decomposition[i].calibration_error`)"
         ". A change marked \"(within bars)\" is not larger than the sum of the two rows' bars and supports no causal "
         "claim; the families of each row are in summary.json (`decomposition[i].error_estimates`).\n\n";
}

/// The computed step with the largest relative change of quantity q against its previous row (or nullptr).
const json *largest_change(const json &rows, const std::string &q)
{
  const json *best = nullptr;
  for (const auto &r : rows)
    if (r.value("recomputed", false) && r.contains("delta_relative") && r["delta_relative"][q].is_number() &&
        (!best || std::abs(r["delta_relative"][q].get<double>()) > std::abs((*best)["delta_relative"][q].get<double>())))
      best = &r;
  return best;
}
} // namespace

std::string row_value_with_bar(const json &r, const std::string &q, const double scale, const char *format)
{
  if (!r.value(q, json()).is_number())
    return "—";
  std::string s = fmt::format(fmt::runtime(format), scale * r[q].get<double>());
  const json  e = r.value(q + "_error_estimate", json());
  if (e.is_number())
    s += fmt::format(" ± {:.2g}", scale * e.get<double>());
  return s;
}

std::string row_change_percent(const json &r, const std::string &q)
{
  return percent(r.value("delta_relative", json::object()).value(q, json(nullptr)));
}

bool row_change_within_bars(const json &r, const std::string &q)
{
  const json delta    = r.value("delta_relative", json::object()).value(q, json(nullptr));
  const json resolved = r.value("delta_resolved", json::object()).value(q, json(nullptr));
  return resolved.is_boolean() && !resolved.get<bool>() && delta.is_number() && delta.get<double>() != 0;
}

std::string row_change(const json &r, const std::string &q)
{
  return row_change_percent(r, q) + (row_change_within_bars(r, q) ? " (within bars)" : "");
}

const json *row_of_step(const json &rows, const std::string &step)
{
  for (const auto &r : rows)
    if (r.value("step", std::string()) == step)
      return &r;
  return nullptr;
}

std::string decomposition_markdown(const json &d)
{
  const json &rows = d.at("rows");
  std::string md =
    "### Causal decomposition: reduced model to FE model, one change at a time\n\n"
    "Each row changes one thing against the row above (row 1: the model itself, the FE strip in its configuration "
    "closest to the beam's assumptions); from row 1 on the rows move towards the scene's own FE settings, and the "
    "last row is the FE model as the scene configures it. Every value is solved in this run; a \"no change\" row "
    "would change nothing on this scene and repeats the row it equals. Δ: relative change (x − x_above)/x_above (for the negative no-load speed, + is faster). "
    "Peak stator surface speed: reduced, the largest (h_s/2) v_w w_s'' over the wavelength (eq. 12); FE, the largest "
    "-v_w du_x/dx on the stator top, at stall. α, b, c, M̂ are the normal-contact state (as the normal_contact study "
    "solves it, without friction); with F_T fed back the FE zone at stall is `alpha_at_stall` in summary.json.\n\n" +
    error_bar_note(d) +
    "| step | change | model | α | Δα | b [mm] | c [mm] | M̂ [N m] | stall [N] | no-load [m/s] | Δ no-load | peak stator surface speed [m/s] | wall time (CPU) [s] |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string failures;
  for (const auto &r : rows)
  {
    const bool recomputed = r.value("recomputed", true);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r["step"].get<std::string>(),
                      r["change"].get<std::string>(), r["model"].get<std::string>(), row_value_with_bar(r, "alpha", 1, "{:.4f}"),
                      row_change(r, "alpha"), row_value_with_bar(r, "b_m", 1e3, "{:.3f}"), row_value_with_bar(r, "c_m", 1e3, "{:.3f}"),
                      row_value_with_bar(r, "moment_amplitude_n", 1, "{:.4g}"), row_value_with_bar(r, "stall_force_n", 1, "{:.3f}"),
                      row_value_with_bar(r, "no_load_speed_m_s", 1, "{:.4f}"), row_change(r, "no_load_speed_m_s"),
                      row_value_with_bar(r, "stator_surface_speed_peak_m_s", 1, "{:.3f}"),
                      recomputed ? value(r["wall_time_s"], "{:.2f}") + " (" + value(r.value("cpu_time_s", json(nullptr)), "{:.2f}") + ")" +
                                     (r.contains("error_estimates_wall_time_s")
                                        ? " + " + value(r["error_estimates_wall_time_s"], "{:.2f}") + " for its bar"
                                        : std::string())
                                 : "not recomputed (= row " + r.value("same_as", std::string()) + ")");
    if (recomputed && !r.value("converged", false))
      failures += fmt::format("- row {}: not computed (—): {}\n", r["step"].get<std::string>(), r.value("failure", std::string()));
  }
  md += "\n";
  if (!failures.empty())
    md += "Values shown as — were not computed:\n\n" + failures + "\n";

  // the generated reading: which single change moves alpha and the no-load speed most
  auto describe = [&](const std::string &q, const std::string &name, const char *format) {
    const json *r = largest_change(rows, q);
    if (!r)
      return fmt::format("No step has a computed change of {}. ", name);
    const double now = (*r)[q].get<double>(), before = now - (*r)["delta"][q].get<double>();
    return fmt::format("The largest change of {} is at step {} ({}): {} → {} ({}). ", name, (*r)["step"].get<std::string>(),
                       (*r)["change"].get<std::string>(), fmt::format(fmt::runtime(format), before),
                       fmt::format(fmt::runtime(format), now), percent((*r)["delta_relative"][q]));
  };
  md += describe("alpha", "α", "{:.4f}") + describe("no_load_speed_m_s", "the no-load speed", "{:.4f} m/s");
  {
    // the computed changes the bars do not resolve: the rows say nothing about their cause
    std::string within;
    for (const auto &r : rows)
      if (r.value("recomputed", false))
        for (const auto &[q, name] : {std::pair<std::string, std::string>{"alpha", "α"}, {"c_m", "c"}, {"no_load_speed_m_s", "no-load speed"}})
        {
          const json res = r.value("delta_resolved", json::object()).value(q, json(nullptr));
          if (res.is_boolean() && !res.get<bool>() && r["delta"][q].is_number() && r["delta"][q].get<double>() != 0)
            within += fmt::format("{}step {} ({})", within.empty() ? "" : ", ", r["step"].get<std::string>(), name);
        }
    if (!within.empty())
      md += "Changes not larger than their error bars (no claim about them): " + within + ". ";
  }
  if (!rows.empty() && rows.front()["alpha"].is_number() && rows.back()["alpha"].is_number())
    md += fmt::format("From row {} to row {}: α {:.4f} → {:.4f}", rows.front()["step"].get<std::string>(),
                      rows.back()["step"].get<std::string>(), rows.front()["alpha"].get<double>(), rows.back()["alpha"].get<double>()) +
          (rows.front()["no_load_speed_m_s"].is_number() && rows.back()["no_load_speed_m_s"].is_number()
             ? fmt::format(", no-load speed {:.4f} → {:.4f} m/s", rows.front()["no_load_speed_m_s"].get<double>(),
                           rows.back()["no_load_speed_m_s"].get<double>())
             : std::string()) +
          ".";
  md += "\n\n";

  // cost: where the study's time goes
  double reduced_time = 0, fem_time = 0;
  const json *slowest = nullptr;
  for (const auto &r : rows)
  {
    const double t = r.value("wall_time_s", 0.0) + r.value("error_estimates_wall_time_s", 0.0);
    (r["model"] == "reduced" ? reduced_time : fem_time) += t;
    if (!slowest || t > (*slowest).value("wall_time_s", 0.0))
      slowest = &r;
  }
  double calibration_time = 0;
  int    cell_solves      = 0;
  for (const auto &c : d.value("modulus_calibrations", json::array()))
    calibration_time += c.value("wall_time_s", 0.0), cell_solves += c.value("cell_solves", 0);
  md += fmt::format("Cost: {:.1f} s of wall time in all ({:.1f} s CPU); reduced rows {:.2f} s, FE rows {:.1f} s, modulus "
                    "calibration {:.1f} s ({} periodic-cell solves)",
                    d.value("wall_time_s", 0.0), d.value("cpu_time_s", 0.0), reduced_time, fem_time, calibration_time, cell_solves);
  if (slowest)
    md += fmt::format("; the longest row is {} ({:.1f} s)", (*slowest)["step"].get<std::string>(), slowest->value("wall_time_s", 0.0));
  const std::size_t at_once = d.value("rows_solved_at_once", std::size_t(1));
  if (at_once > 1)
    md += fmt::format(". The rows were solved {} at a time, each in its own thread: a row's times include the slowdown by the rows "
                      "beside it (measured, cause not isolated), and its CPU time is its thread's",
                      at_once);
  md += ".\n\n";
  return md;
}
} // namespace usm::compare

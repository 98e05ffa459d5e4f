// The validation report: Markdown beside the PNGs, with the exact inputs of every run.
#include <usm/compare/decomposition.hpp>
#include <usm/compare/radial_variation.hpp>
#include <usm/compare/slenderness.hpp>
#include <usm/compare/report_dispersion.hpp>
#include <usm/compare/harness.hpp>
#include "harness_rooms.h"
#include <usm/results.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace usm::compare
{
using nlohmann::json;
namespace
{
std::string cell(const json &v, const char *format = "{:.4g}")
{
  if (!v.is_number())
    return "—";
  return fmt::format(fmt::runtime(format), v.get<double>());
}

/// the numbers of a family, "a, b, c"
std::string joined(const json &values, const char *format)
{
  std::string out;
  for (const auto &v : values)
    out += (out.empty() ? "" : ", ") + cell(v, format);
  return out;
}

std::string pct(const json &v)
{
  if (!v.is_number())
    return "—";
  return fmt::format("{:+.2f} %", 100 * v.get<double>());
}

std::string image(const std::string &dir, const std::string &file, const std::string &caption)
{
  if (!std::filesystem::exists(dir + "/" + file))
    return "";
  return fmt::format("![{}]({})\n\n", caption, file);
}

/// "value ± error" with the error to two significant digits and the value to the same place.
std::string with_error(const json &v, const json &e)
{
  if (!v.is_number())
    return "—";
  const double x = v.get<double>();
  if (!e.is_number() || !(e.get<double>() > 0))
    return fmt::format("{:.5g}", x);
  const double err    = e.get<double>();
  if (err < 1e-9 * std::abs(x)) // converged to round-off: no bar worth printing
    return fmt::format("{:.5g}", x);
  const int    digits = std::clamp(1 - int(std::floor(std::log10(err))), 0, 12);
  const int    value_digits = std::clamp(digits + int(std::floor(std::log10(std::max(std::abs(x), err)))) + 1, 1, 15);
  if (std::abs(x) >= 1e-3 && std::abs(x) < 1e6)
    return fmt::format("{:.{}f} ± {:.2g}", x, digits, err);
  return fmt::format("{:.{}e} ± {:.2g}", x, std::max(value_digits - 1, 0), err);
}

} // namespace

/// The families behind the error bars: values, behaviour, observed order, estimate.
std::string rooms::error_bars_section(const json &r)
{
  if (!r.contains("error_estimates"))
    return "";
  std::string md = "### Error bars\n\nRichardson extrapolation with Roache's grid convergence index from three members of a "
                   "family: FE, the scene's mesh between its coarsening and its refinement by 2 in every direction (the bar is "
                   "the middle member's); the axisymmetric stator, its mesh and two global refinements (the bar is the coarsest's); "
                   "reduced model, N, 2N and 4N harmonics (the bar is N's). Safety factor 1.25 where the observed order is "
                   "within half of the formal order, 3 otherwise; an oscillating family gets 3 times its largest change; an order "
                   "far above the formal one (behaviour monotone_above_formal: an error that changes sign near the middle member "
                   "looks like fast convergence) at least 1.25 times the family's range (Eca and Hoekstra 2014).\n\n"
                   "| model | quantity | family | values (coarsest first) | behaviour | observed order | relative error estimate |\n"
                   "|---|---|---|---|---|---|---|\n";
  for (const auto &[model, e] : r["error_estimates"].items())
  {
    if (e.contains("error"))
    {
      md += fmt::format("| {} | — | — | — | not computed: {} | — | — |\n", model, e["error"].get<std::string>());
      continue;
    }
    if (!e.contains("quantities"))
      continue;
    for (const auto &[key, q] : e["quantities"].items())
    {
      const std::string values = joined(q["values"], "{:.7g}");
      const json  &x = q["values"][q["reported_member"].get<std::size_t>()];
      const double rel_err = q["error_estimate"].is_number() && x.is_number() && x.get<double>() != 0
                               ? q["error_estimate"].get<double>() / std::abs(x.get<double>())
                               : NAN;
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", model, key, q["family"].get<std::string>(), values,
                        q["behaviour"].get<std::string>(), cell(q["observed_order"], "{:.2f}"),
                        std::isfinite(rel_err) ? fmt::format("{:.1e}", rel_err) : std::string("—"));
    }
  }
  // a member's jump is "—" where its sweep met no turning point: say how each sweep ended
  if (r["error_estimates"].contains("fem") && r["error_estimates"]["fem"].contains("jump_sweep_ends"))
  {
    std::string ends;
    for (const auto &m : r["error_estimates"]["fem"]["jump_sweep_ends"])
      for (const char *k : {"sweep_up_end", "sweep_down_end"})
        if (!m.value(k, std::string()).empty())
          ends += fmt::format("{}{} {}: {}", ends.empty() ? "" : "; ", m.value("mesh", std::string()),
                              std::string(k) == "sweep_up_end" ? "sweep up" : "sweep down", m.value(k, std::string()));
    md += "\nThe FE jump members' sweeps (each traced to its first turning point) ended: " + ends + ".\n";
  }
  // a calibrated scene: the planar members held the scene's factor; each bar adds the calibration's part
  if (r["error_estimates"].contains("fem") && r["error_estimates"]["fem"].contains("modulus_calibration_error"))
  {
    const json &fe = r["error_estimates"]["fem"];
    const json &c  = fe["modulus_calibration_error"];
    const json &fq = c["factor_estimate"];
    const std::string factors = joined(fq["values"], "{:.7f}");
    md += fmt::format("\nThe stator's modulus is calibrated to the beam's free frequency. The planar members (values above) hold the "
                      "factor calibrated on the scene's mesh, {}; the factor calibrated on the three meshes is {} (observed order {}, "
                      "bar e_f = {} at the eigenvalue's formal order 2p). Each planar bar is the held-factor family's plus the "
                      "calibration's mesh error carried by the value's sensitivity, |dq/df| e_f, with dq/df from the scene's studies "
                      "solved again at the factor moved by {} ({} s). The periodic cell's frequencies come from members calibrated on "
                      "their own meshes.{}\n\n| quantity | held-factor bar | dq/df | calibration part | bar |\n|---|---|---|---|---|\n",
                      cell(c["held_modulus_factor"], "{:.7f}"), factors, cell(fq["observed_order"], "{:.2f}"),
                      cell(fq["error_estimate"], "{:.2g}"), cell(c["factor_step"], "{:.2g}"), cell(c.value("wall_time_s", json()), "{:.0f}"),
                      c.contains("failure") ? " Not available: " + c["failure"].dump() + "." : "");
    for (const auto &[key, q] : fe["quantities"].items())
      if (q.contains("calibration_part"))
        md += fmt::format("| {} | {} | {} | {} | {} |\n", key, cell(q["held_factor_error_estimate"], "{:.2g}"),
                          cell(c["sensitivity"].value(key, json()), "{:.3g}"), cell(q["calibration_part"], "{:.2g}"),
                          cell(q["error_estimate"], "{:.2g}"));
  }
  return md + "\n";
}

namespace
{
using rooms::error_bars_section;

/// "—" in a table means "not computed": list every study section of every model that failed, with its reason.
std::string not_computed(const json &r)
{
  std::string md;
  if (!r.contains("models"))
    return md;
  for (const auto &[model, m] : r["models"].items())
    for (const auto &[study, section] : m.items())
      if (section.is_object() && section.contains("converged") && section["converged"].is_boolean() &&
          !section["converged"].get<bool>())
      {
        std::string why = section.value("failure", std::string());
        if (why.empty())
          why = section.value("error", std::string("no reason recorded"));
        md += fmt::format("- {} `{}`: not computed (—): {}\n", model, study, why);
      }
  return md.empty() ? md : "Values shown as — were not computed:\n\n" + md + "\n";
}

/// The reduced model's figures (the paper's Figs. 5-15) and the overlays of both models.
std::string figures(const std::string &top, const std::string &name)
{
  std::string md;
  const std::string red = name + "/reduced/";
  md += image(top, name + "/normal_force_overlay.png", "F_N overlay");
  md += image(top, name + "/speed_force_overlay.png", "speed-force overlay (reduced vs FE)");
  md += image(top, name + "/resonance_overlay.png", "resonance overlay (reduced vs FE)");
  for (const auto &[f, c] : std::vector<std::pair<std::string, std::string>>{
         {"resonance.png", "Resonance (Fig. 5)"}, {"resonance_alpha.png", "alpha along the resonance curve"},
         {"alpha_vs_amplitude.png", "Fig. 6"}, {"rotor_deformation.png", "Fig. 7"}, {"distribution_v-0.8_forces.png", "Fig. 8"},
         {"distribution_v-0.8_velocities.png", "Fig. 9"}, {"tangential_stiffness.png", "Fig. 10"},
         {"speed_force.png", "speed-force"}, {"speed_force_stator_amplitude.png", "Fig. 12"}, {"speed_force_axial_force.png", "Fig. 13"},
         {"speed_force_layer_height.png", "Fig. 14"}, {"speed_force_rotor_height.png", "Fig. 15"},
         {"frequency_vs_alpha.png", "f(alpha)"}})
    md += image(top, red + f, c);
  return md;
}

/// The assumption audit's table (formulation §7).
std::string audit_markdown(const json &r)
{
  std::string md;
  if (r.contains("assumption_audit"))
  {
    md += "### Assumption audit (formulation §7)\n\nEffect of each assumption, as the relative change of the quantity when the "
          "assumption is lifted (or, for 1, the FE value against the reduced one): (x − y)/y, the convention of every table "
          "in this report (for the negative no-load speed, + is faster).\n\n"
          "| assumption | how tested | contact length | resonance frequency | stall force | no-load speed | note |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const auto &a : r["assumption_audit"]["items"])
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", a["assumption"].get<std::string>(), a["test"].get<std::string>(),
                        pct(a["contact_length"]), pct(a["resonance_frequency"]), pct(a["stall_force"]), pct(a["no_load_speed"]),
                        a["note"].get<std::string>());
    md += "\n";
  }
  return md;
}

/// A one-change family's table (fem_convergence.cpp, one_change_family): per quantity both
/// families' values on the three meshes, behaviour, order and the finest member's estimate.
std::string one_change_table(const json &oc, const std::array<std::pair<const char *, const char *>, 2> &sides)
{
  std::string md = "| quantity | family | values on the three meshes | behaviour | observed order | relative error estimate (finest) |\n"
                   "|---|---|---|---|---|---|\n";
  for (const auto &[k, q] : oc["quantities"].items())
    for (const auto &[side, label] : sides)
    {
      const json &e = q[side];
      const std::string values = joined(e["values"], "{:.7g}");
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", k, label, values, e.value("behaviour", std::string("—")),
                        cell(e.value("observed_order", json(nullptr)), "{:.2f}"),
                        cell(e.value("relative_error_estimate", json(nullptr)), "{:.1e}"));
    }
  return md;
}

std::string mesh_list(const json &oc)
{
  std::string meshes;
  for (const auto &m : oc["meshes"])
    meshes += (meshes.empty() ? "" : ", ") + fmt::format("{} × {}", m["cells_per_wavelength"].get<int>(), m["stator_cells_through_height"].get<int>());
  return meshes;
}

/// An estimate of a one-change family's member (finest if `member` < 0): NaN where absent or null.
double member_estimate(const json &oc, const char *key, const char *side, const int member = -1)
{
  if (!oc["quantities"].contains(key))
    return NAN;
  const json &e = oc["quantities"][key][side];
  if (member < 0)
  {
    const json v = e.value("relative_error_estimate", json(nullptr));
    return v.is_number() ? v.get<double>() : NAN;
  }
  const json each = e.value("relative_error_estimates", json(nullptr));
  return each.is_array() && std::size_t(member) < each.size() && each[member].is_number() ? each[member].get<double>() : NAN;
}

/// The FE convergence study's one change "normal dashpot removed": b, c, alpha, the entry's F_N
/// and F_motor with and without d_z on the same meshes (d_x kept); the sentences follow the rows.
std::string order_cause_markdown(const json &oc)
{
  const char *with_dz = "with_normal_damping", *without_dz = "without_normal_damping";
  std::string md = fmt::format("Why b and F_motor converge slowly, one change at a time ({}; p{}, {} cells). The layer moves "
                               "through the zone from x = c (entry) to x = −b (exit). With the normal dashpot the force "
                               "F_N = k_z c + d_z dc/dt (eq. 40) jumps to d_z dc/dt > 0 at the entry, where the compression c "
                               "is zero (entry_normal_force_n_m), and falls to zero at the exit while c is still positive; "
                               "without it both ends are zeros of c. The tangential dashpot d_x is the same in both "
                               "families.\n\n",
                               oc["change"].get<std::string>(), oc["degree"].get<int>(), mesh_list(oc)) +
                   one_change_table(oc, {{{with_dz, "with d_z"}, {without_dz, "d_z = 0"}}});
  const double with = member_estimate(oc, "b_m", with_dz), without = member_estimate(oc, "b_m", without_dz);
  if (std::isfinite(with) && std::isfinite(without))
    md += without < 0.5 * with
            ? fmt::format("\nWithout d_z b's estimated error on the finest mesh is {:.1e} against {:.1e}: the normal dashpot is "
                          "what holds b back, while c, the end where F_N jumps, converges at order {} with it.",
                          without, with, cell(oc["quantities"]["c_m"][with_dz].value("observed_order", json(nullptr)), "{:.2f}"))
            : fmt::format("\nWithout d_z b's estimated error on the finest mesh is {:.1e} against {:.1e}: the change "
                          "does not isolate the cause of b's slow convergence.",
                          without, with);
  const double fw = member_estimate(oc, "motor_force_n", with_dz), fo = member_estimate(oc, "motor_force_n", without_dz);
  if (std::isfinite(fw) && std::isfinite(fo))
    md += fo < 0.5 * fw ? fmt::format(" F_motor's estimate falls from {:.1e} to {:.1e} without d_z, with d_x unchanged: the "
                                      "normal dashpot, not the tangential one, holds it back as well.",
                                      fw, fo)
                        : fmt::format(" F_motor's estimate is {:.1e} without d_z against {:.1e} with it: the normal dashpot "
                                      "is not what holds F_motor's convergence back.",
                                      fo, fw);
  else
    md += " F_motor was not estimated in both families (no stick/slip probe, or a family without an order).";
  if (oc["quantities"].contains("entry_normal_force_n_m"))
  {
    const json &e = oc["quantities"]["entry_normal_force_n_m"][with_dz];
    const std::string values = joined(e["values"], "{:.5g}");
    md += fmt::format(" The entry's jump of F_N, d_z dc/dt at x = c, is {} N/m on the three meshes ({}, observed order {}). "
                      "Why the jump has no mesh limit is not isolated by these rows: a likely mechanism is that under a "
                      "step of the surface load the 2D stator's surface slope, which sets d_z dc/dt, is singular at the "
                      "step, while the beam's is smooth. docs/x_damping.md section 6 changes one thing at a time at the "
                      "entry, outside this report: the jump's mesh dependence grows with d_z; F_motor does not follow the "
                      "jump's value, nor F_T fed back, but the resolution through the height at the entry; and on meshes "
                      "refined there (models.fem.x_focus_m) F_motor stays inside this family's bar.",
                      values, e.value("behaviour", std::string("no behaviour")), cell(e.value("observed_order", json(nullptr)), "{:.2f}"));
  }
  return md + "\n\n";
}

/// The FE convergence study's one change "grading": the scene's degree, the same cell counts with
/// the cells concentrated in the contact half wavelength; estimates on the scene's own mesh.
std::string grading_markdown(const json &g)
{
  std::string md = fmt::format("Grading the mesh towards the contact zone, one change ({}; p{}, {} cells):\n\n",
                               g["change"].get<std::string>(), g["degree"].get<int>(), mesh_list(g)) +
                   one_change_table(g, {{{"uniform", "uniform"}, {"graded", "graded"}}});
  if (!g["scene_mesh_member"].is_number())
    return md + "\nThe family has no member with the scene's own cell counts.\n\n";
  const int   m = g["scene_mesh_member"].get<int>();
  std::string below, above;
  for (const auto &[k, q] : g["quantities"].items())
  {
    (void)q;
    const double u = member_estimate(g, k.c_str(), "uniform", m), e = member_estimate(g, k.c_str(), "graded", m);
    auto              sci = [](double x) { return std::isfinite(x) ? fmt::format("{:.1e}", x) : std::string("—"); };
    const std::string s   = fmt::format("{} {} (uniform {})", k, sci(e), sci(u));
    std::string      &to  = std::isfinite(e) && e < 1e-3 ? below : above;
    to += (to.empty() ? "" : ", ") + s;
  }
  const json &mesh = g["meshes"][m];
  md += fmt::format("\nOn the scene's own cell counts ({} × {}), graded: estimated relative error below 1e-3 for {}; not below "
                    "1e-3 (or not estimated) for {}.\n\n",
                    mesh["cells_per_wavelength"].get<int>(), mesh["stator_cells_through_height"].get<int>(),
                    below.empty() ? "none" : below, above.empty() ? "none" : above);
  return md;
}

/// Convergence and cost: the reduced model in N, the FE model refined in every direction, the
/// annular study's families, the FE penalty study.
std::string convergence_markdown(const json &r, const std::string &top, const std::string &name)
{
  std::string md;
  if (r.contains("convergence_and_cost"))
  {
    const json &c = r["convergence_and_cost"];
    md += "### Convergence and cost\n\n";
    if (c.contains("reduced"))
    {
      md += "Reduced model, relative error against N = " + cell(c["reduced"]["reference_harmonics"], "{:.0f}") + ":\n\n| N | b | c | no-load speed | F_motor at 3/4 no-load | wall time [s] |\n|---|---|---|---|---|---|\n";
      for (std::size_t i = 0; i < c["reduced"]["c_m"].size(); ++i)
        md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c["reduced"]["c_m"][i]["resolution"].get<int>(),
                          cell(c["reduced"]["b_m"][i]["error"], "{:.2e}"), cell(c["reduced"]["c_m"][i]["error"], "{:.2e}"),
                          cell(c["reduced"]["no_load_speed_m_s"][i]["error"], "{:.2e}"),
                          cell(c["reduced"]["motor_force_at_3_4_no_load_n"][i]["error"], "{:.2e}"),
                          cell(c["reduced"]["c_m"][i]["wall_time_s"], "{:.2e}"));
      md += "\nObserved orders in N: " + c["reduced"]["observed_order"].dump() + "\n\n";
    }
    if (c.contains("fem") && c["fem"].contains("points"))
    {
      const json &f = c["fem"];
      md += "FE model, refined in " + f["refinement"].get<std::string>() +
            " (same cell aspect ratio at every level). Errors are relative, against the reference below (the "
            "Richardson value of the degree with the smallest error estimate), beside each run's own estimate (GCI "
            "from its degree's finest three levels; — for a level outside them). F_motor: stick/slip, F_T fed back, at v_r = " +
            cell(f["probe_rotor_speed_m_s"], "{:.4f}") + " m/s (half the FE no-load speed).\n\n"
            "| p | cells (x × stator height) | unknowns | wall time [s] | alpha | error (est.) | c [mm] | error (est.) | "
            "F_motor [N] | error (est.) | f_free [kHz] | error (est.) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      auto ee = [](const json &p, const char *k) {
        return fmt::format("{} ({})", cell(p["relative_error"].value(k, json(nullptr)), "{:.1e}"),
                           cell(p["relative_error_estimate"].value(k, json(nullptr)), "{:.1e}"));
      };
      for (const auto &p : f["points"])
      {
        const json &v = p["values"];
        md += fmt::format("| {} | {} × {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", p["degree"].get<int>(),
                          p["cells_per_wavelength"].get<int>(), p["stator_cells_through_height"].get<int>(), cell(p["dofs"], "{:.0f}"),
                          cell(p["wall_time_s"], "{:.2f}"), cell(v.value("alpha", json(nullptr)), "{:.7f}"), ee(p, "alpha"),
                          cell(v.value("c_m", json(nullptr)).is_number() ? json(1e3 * v["c_m"].get<double>()) : json(nullptr), "{:.6f}"),
                          ee(p, "c_m"), cell(v.value("motor_force_n", json(nullptr)), "{:.6f}"), ee(p, "motor_force_n"),
                          cell(v.value("f_free_hz", json(nullptr)).is_number() ? json(1e-3 * v["f_free_hz"].get<double>()) : json(nullptr), "{:.5f}"),
                          ee(p, "f_free_hz"));
      }
      md += "\nObserved orders (finest three levels of each degree; formal: 2 for the contact quantities, limited by the "
            "kink of F_N at the zone ends, 2p for the frequencies) and the reference values:\n\n| quantity |";
      std::vector<std::string> degrees;
      for (const auto &[p, d] : f["by_degree"].items())
        degrees.push_back(p), md += " " + p + " order (behaviour) |";
      md += " reference | its relative error estimate |\n|---|";
      for (std::size_t i = 0; i < degrees.size(); ++i)
        md += "---|";
      md += "---|---|\n";
      for (const auto &[k, ref] : f["reference"].items())
      {
        md += "| " + k + " |";
        for (const auto &p : degrees)
        {
          const json &d = f["by_degree"][p];
          md += d.contains(k) ? fmt::format(" {} ({}) |", cell(d[k]["observed_order"], "{:.2f}"), d[k]["behaviour"].get<std::string>())
                              : std::string(" — |");
        }
        const double rel_bar = ref["error_estimate"].get<double>() / std::abs(ref["value"].get<double>());
        md += fmt::format(" {} | {:.1e} ({}) |\n", cell(ref["value"], "{:.8g}"), rel_bar, ref["from"].get<std::string>());
      }
      md += fmt::format("\nThe estimates held (true error within the estimate plus the reference's own bar) in {} of {} "
                        "cases. Cheapest run with every quantity's estimated error below 1e-3: {}.\n\n",
                        f["estimates_checked"].get<int>() > 0 ? f["estimates_holding"].get<int>() : 0, f["estimates_checked"].get<int>(),
                        f["cheapest_all_below_1e-3"].is_null() ? std::string("none")
                                                               : fmt::format("p{} with {} × {} cells ({:.2f} s)",
                                                                             f["cheapest_all_below_1e-3"]["degree"].get<int>(),
                                                                             f["cheapest_all_below_1e-3"]["cells_per_wavelength"].get<int>(),
                                                                             f["cheapest_all_below_1e-3"]["stator_cells_through_height"].get<int>(),
                                                                             f["cheapest_all_below_1e-3"]["wall_time_s"].get<double>()));
      if (f.contains("order_cause") && f["order_cause"].is_object())
        md += order_cause_markdown(f["order_cause"]);
      if (f.contains("grading") && f["grading"].is_object())
        md += grading_markdown(f["grading"]);
      md += image(top, name + "/work_precision.png", "work-precision") + image(top, name + "/fem_convergence.png", "FE convergence");
    }
    if (r.contains("models") && r["models"].contains("fem") && r["models"]["fem"].contains("annular"))
      md += annular_convergence_markdown(r["models"]["fem"]["annular"]);
    if (c.contains("fem_penalty"))
    {
      md += "FE penalty study (continuum layer, elastic, 128 cells per wavelength at most):\n\n| penalty / (E_c/h_c) | converged | alpha | Newton iterations |\n|---|---|---|---|\n";
      for (const auto &p : c["fem_penalty"])
        md += fmt::format("| {} | {} | {} | {} |\n", cell(p["penalty_factor"], "{:g}"), p.value("converged", false) ? "yes" : "no",
                          cell(p.value("alpha", json(nullptr)), "{:.6f}"), p.value("iterations", 0));
      md += "\n";
    }
  }
  return md;
}

/// The stability suite (stiff and extreme cases of the reduced model).
std::string stability_markdown(const json &r)
{
  std::string md;
  if (r.contains("stability"))
  {
    md += "### Stiff and extreme cases (reduced model)\n\n| parameter | value | converged | Newton its | condition | alpha | stall [N] | no-load [m/s] |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto &s : r["stability"]["reduced_sweeps"])
      for (const auto &c : s["cases"])
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", s["parameter"].get<std::string>(), cell(c["value"], "{:g}"),
                          c["converged"].get<bool>() ? "yes" : "no: " + c["error"].get<std::string>(), c["newton_iterations"].get<int>(),
                          cell(c["condition_number"], "{:.2e}"), cell(c["alpha"], "{:.4f}"), cell(c["stall_force_n"], "{:.3f}"),
                          cell(c["no_load_speed_m_s"], "{:.4f}"));
    md += "\nSmoothness in each parameter (reversals: excess total variation over the net change, relative to the range; 0 = monotone):\n\n";
    for (const auto &s : r["stability"]["reduced_sweeps"])
      md += fmt::format("- {} ({}): reversals {}, {}\n", s["parameter"].get<std::string>(), s["quantity"].get<std::string>(),
                        cell(s["roughness"], "{:.3f}"), s["smooth"].get<bool>() ? "smooth (monotone)" : "NOT monotone or not all converged");
    md += "\nRotor speed at stall and beyond no-load:\n\n| v_r / no-load | v_r [m/s] | F_motor [N] | subzones |\n|---|---|---|---|\n";
    for (const auto &s : r["stability"]["rotor_speed"])
      if (s.contains("rotor_speed_m_s"))
        md += fmt::format("| {} | {} | {} | {} |\n", cell(s["multiple_of_no_load"], "{:g}"), cell(s["rotor_speed_m_s"], "{:.4f}"),
                          cell(s["motor_force_n"], "{:.3f}"), s["subzones"].get<int>());
    md += "\n";
  }
  return md;
}

/// The summary table: paper, reduced and FE values with their bars and the verdicts.
std::string summary_table(const json &r)
{
  std::string md;
  md += "### Summary: paper, reduced model, FE model\n\n"
        "Each model value with its estimated discretisation error (± , see *Error bars* below; none shown: no "
        "estimate). The reduced linear frequencies are closed forms of the beam (no truncation in N); the reduced jump "
        "frequencies carry the bar of their N family where the sweep ends at a turning point in every member (a sweep "
        "that ends otherwise ends at its last continuation step, whose place is the step's); the decoupled FE no-load "
        "speed carries the bar of its own mesh family (a decoupled curve per member); the FE jump frequencies carry "
        "the bar of the mesh family (the resonance's mesh coarsened and refined by 2 in every direction), each "
        "member's sweep traced to its first turning point, where the scene's sweep has one. A FE turning point "
        "is not compared with a reduced branch end that is none (\"not comparable\"). \"reduced vs paper\" and \"FE vs "
        "reduced\" are relative changes (x − y)/y, the convention of every table in this report: for the negative "
        "no-load speed, − is slower.\n\n"
        "| quantity | unit | paper | reduced | FE | reduced vs paper | FE vs reduced | verdict | note |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto &row : r["comparison"])
  {
    std::string v;
    if (row["verdict_fem_vs_reduced"].is_string())
      v = "FE/reduced " + row["verdict_fem_vs_reduced"].get<std::string>();
    else if (row["verdict_reduced_vs_paper"].is_string())
      v = "reduced/paper " + row["verdict_reduced_vs_paper"].get<std::string>();
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", row["quantity"].get<std::string>(), row["unit"].get<std::string>(),
                      cell(row["paper"]), with_error(row["reduced"], row.value("reduced_error_estimate", json(nullptr))),
                      with_error(row["fem"], row.value("fem_error_estimate", json(nullptr))), pct(row["reduced_vs_paper"]),
                      pct(row["fem_vs_reduced"]), v, row["note"].get<std::string>());
  }
  md += "\nVerdicts: a FE-reduced difference within the sum of the two error bars \"agrees within discretisation "
        "error\"; beyond them but within the solvers' band (models.reduced.tolerance + models.fem.tolerance, relative to "
        "the value: where neither mesh nor N matters, as for the stall force mu F_axial, the algebraic error is what is "
        "left) \"agrees within the solvers' tolerances\"; otherwise agrees < 2 %, close < 10 %, differs, marked "
        "\"beyond the error bars\" (or \"no error bar\" where neither value has one). Paper values are Table 1, Sec. 4 "
        "and App. B.\n\n";
  return md;
}

std::string scene_section(const json &r, const std::string &top)
{
  const std::string name = r["scene"];
  std::string md = fmt::format("## Scene `{}`\n\nSource: `{}`. Wall time {:.1f} s. All model runs converged: **{}**.\n\n", name,
                               r.value("source", std::string()), r.value("wall_time_s", 0.0), r.value("converged", false) ? "yes" : "no");
  md += summary_table(r);
  md += error_bars_section(r);
  if (r.contains("models") && r["models"].contains("fem") && r["models"]["fem"].contains("modal"))
    md += dispersion_markdown(r["models"]["fem"]["modal"]);
  md += not_computed(r);
  md += figures(top, name);

  md += audit_markdown(r);
  if (r.contains("decomposition") && r["decomposition"].is_array())
  {
    json d    = r.value("decomposition_study", json::object());
    d["rows"] = r["decomposition"];
    md += decomposition_markdown(d);
  }
  if (r.contains("models") && r["models"].contains("fem") && r["models"]["fem"].contains("annular"))
  {
    md += "#" + annular_markdown(r["models"]["fem"]["annular"]);
    for (const auto &[f, c] : std::vector<std::pair<std::string, std::string>>{
           {"annular_torque_speed.png", "annular model: torque-speed"}, {"annular_normal_force_map.png", "annular model: F_N over (r, r theta~)"},
           {"annular_half_no_load_slip_map.png", "annular model: stick/slip at half the no-load speed"}})
      md += image(top, name + "/fem_annular/" + f, c);
  }
  if (r.contains("radial_variation"))
    md += "#" + radial_variation_markdown(r["radial_variation"]);
  if (r.contains("slenderness"))
    md += "#" + slenderness_markdown(r["slenderness"]);
  md += convergence_markdown(r, top, name);
  md += stability_markdown(r);
  md += "### Inputs of this run\n\n```json\n" + r["inputs"].dump(2) + "\n```\n\n";
  return md;
}
} // namespace

void write_report(const std::vector<json> &scenes, const std::string &out_dir)
{
  std::string md = "# usm-contact validation report\n\nReduced model (the paper's Bernoulli-Euler / Fourier-Galerkin "
                   "model, Sec. 3) beside the deal.II finite-element models, on the scenes below. Every number is computed "
                   "in this run; the paper's values are quoted for comparison only.\n\n";
  const Capabilities cap = capabilities();
  md += fmt::format("Build: FE planar model {}, FE modal model {}, FE annular model {}.\n\n", cap.fem_planar ? "yes" : "no", cap.fem_modal ? "yes" : "no", cap.fem_annular ? "yes" : "no");
  md += R"(## Inconsistencies found in the seed paper

Each is handled as stated; the numbers behind them are in the scene sections below.

1. Eq. (22) as printed does not sum to a square wave (its "-1" terms accumulate over j); the code
   uses M_hat sign(cos k x), symmetric about the crest, as the text describes.
2. The load vector (62) has -4 M_hat k sin(n pi/2); projecting M'' of that square wave gives
   -4 M_hat n k sin(n pi/2). Equal for n = 1, a factor 3 apart for n = 3 (option
   `models.reduced.load_vector = paper`).
3. Eqs. (13), (16) carry +v_d h_bar w_r'' with h_bar = -h_r/2 - h_c; the layer surface below the
   rotor's neutral axis moves by +(h_r/2 + h_c) w_r', so the sign is reversed. Eq. (48) has the
   consistent sign.
4. Eq. (47) (from the velocity condition (15)) gives w_c' = -(v_w/v_d) w_s' - w_r', which
   contradicts the derivative of (46) unless v_r = 0; the code uses the convected rate v_d g'. The
   two agree where Sec. 3.3 solves the normal problem (v_r = 0).
5. Eq. (36) has +(h_s/2) F_T'; the virtual work of -F_T at z = h_s/2 gives -(h_s/2) F_T'. Only
   the optional coupled mode uses this term.
6. Table 1 gives eta_s the unit s: it is a viscous time (eq. 24), not a loss factor.
7. Eq. (B1) [v_r] = h_s Omega w_s(c*)/(2 c*) does not follow from the pure-stick derivation the
   text describes, which gives h_s v_w |w_s'(c*)|/(2 c*); and w_s(c*) = 1.75 um is not reproducible
   with c* = 3.25 mm and a 2 um amplitude (w_hat cos(k c*) = 1.29 um).
8. lambda = 23.4 mm with n_w = 11 means a circumference of 257 mm (r = 41 mm), while the text gives
   r_a = 30 mm and the torque example a 90 mm motor. The planar models use lambda only; the
   axisymmetric model uses the scene's radii.
9. The beam cross sections are not given; the 48 kHz full-contact frequency is reproduced with the
   20 mm annulus width (48.8 kHz), not with the contact width s (63 kHz).
10. With eta_s = 0 (Table 1) the sweep-down branch of the resonance curve has no turning point:
    as alpha -> 0 the contact damping vanishes and the amplitude diverges at the free frequency.

)";
  json all = json::array();
  for (const auto &s : scenes)
  {
    md += scene_section(s, out_dir);
    all.push_back(s);
  }
  write_atomically(out_dir + "/report.md", md);
  write_json(out_dir + "/summary.json", json{{"model", "compare"}, {"scenes", all}});
}
} // namespace usm::compare

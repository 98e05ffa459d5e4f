// The summary table of a scene's run (harness_rooms.h): one row per compared quantity, quantity |
// paper | reduced | FE, each model's value with its error bar and the verdicts. The paper's values
// are the rows' data here; nothing here solves anything.
#include "harness_rooms.h"

#include <cmath>
#include <string>

namespace usm::compare
{
using nlohmann::json;
using support::num;

std::string verdict(const double d)
{
  const double a = std::abs(d);
  return a < 0.02 ? "agrees" : a < 0.10 ? "close" : "differs";
}

namespace rooms
{
namespace
{
/// A compared value with its estimated discretisation error (NaN: no estimate).
struct Value
{
  double v = NAN, e = NAN;
  Value(double value = NAN, double error = NAN) : v(value), e(error) {}
};

/// The value at a JSON pointer of a model summary, scaled, with its "<key>_error_estimate".
Value value(const json &model, const std::string &pointer, double scale = 1.0)
{
  return {scale * get(model, pointer), std::abs(scale) * support::optional_number(model, pointer + "_error_estimate")};
}

/// One row of the summary table: quantity | paper | reduced | FE, each model's value with its
/// error bar. The FE-vs-reduced verdict uses the bars: a difference within the combined
/// discretisation error is "agrees within discretisation error" whatever its size. A difference
/// beyond those bars but within the solvers' band (the sum of the two models' relative Newton
/// tolerances times the value: where the mesh and N do not matter, as for the stall force
/// mu F_axial, what is left is the algebraic error) "agrees within the solvers' tolerances".
json row(const double solver_tolerance, const std::string &quantity, const std::string &unit, double paper, Value reduced,
         Value fem, const std::string &note = "")
{
  json r{{"quantity", quantity}, {"unit", unit}, {"paper", num(paper)}, {"reduced", num(reduced.v)}, {"fem", num(fem.v)},
         {"reduced_error_estimate", num(reduced.e)}, {"fem_error_estimate", num(fem.e)}, {"note", note}};
  const double d_red = rel(reduced.v, paper), d_fem = rel(fem.v, std::isfinite(reduced.v) ? reduced.v : paper);
  r["reduced_vs_paper"] = num(d_red);
  r["fem_vs_reduced"]   = num(std::isfinite(reduced.v) ? d_fem : NAN);
  r["fem_vs_paper"]     = num(std::isfinite(reduced.v) ? rel(fem.v, paper) : d_fem);
  r["verdict_reduced_vs_paper"] = std::isfinite(d_red) ? json(verdict(d_red)) : json(nullptr);
  if (std::isfinite(reduced.v) && std::isfinite(d_fem))
  {
    const double bar = (std::isfinite(reduced.e) ? reduced.e : 0.0) + (std::isfinite(fem.e) ? fem.e : 0.0);
    const bool   has_bar = std::isfinite(reduced.e) || std::isfinite(fem.e);
    const double band = solver_tolerance * std::abs(reduced.v), diff = std::abs(fem.v - reduced.v);
    r["combined_error_estimate"] = has_bar ? json(bar) : json(nullptr);
    r["solver_tolerance_band"]   = num(band);
    r["verdict_fem_vs_reduced"]  = has_bar && diff <= bar ? std::string("agrees within discretisation error")
                                   : diff <= bar + band   ? std::string("agrees within the solvers' tolerances")
                                   : has_bar              ? verdict(d_fem) + " (beyond the error bars)"
                                                          : verdict(d_fem) + " (no error bar)";
  }
  else
    r["verdict_fem_vs_reduced"] = nullptr;
  return r;
}

std::string trace_ends(const json &traces)
{
  std::string s;
  for (const auto &t : traces)
    s += (s.empty() ? "" : "; ") + t.value("name", std::string()) + ": " + t.value("ended", std::string());
  return s;
}
} // namespace

json comparison_rows(const SceneRunState &st)
{
  json rows = json::array();
  // the two Newton solves' relative tolerances (models.reduced.tolerance + models.fem.tolerance)
  const double solver_tolerance = (st.scene.reduced ? st.scene.reduced->tolerance : 0.0) + (st.scene.fem ? st.scene.fem->tolerance : 0.0);
  auto add = [&](auto &&...args) { rows.push_back(row(solver_tolerance, args...)); };
  const json &r = st.reduced;
  const json &f = st.fem;
  add("c* (App. B reference state)", "mm", 3.25, value(r, "/reference_state/c_star_m", 1e3),
      value(f, "/reference_state/c_star_m", 1e3), "rigid rotor, d = 0, 2 um");
  add("w_s(c*)", "um", 1.75, value(r, "/reference_state/w_s_at_c_star_m", 1e6),
      value(f, "/reference_state/w_s_at_c_star_m", 1e6), "FE: stator mid-plane, as the beam's neutral axis");
  add("[v_r] by eq. (B1)", "m/s", 0.47, value(r, "/reference_state/v_r_ref_m_s"), NAN);
  add("pure-stick no-load speed (derived)", "m/s", 0.47, value(r, "/reference_state/v_r_pure_stick_m_s"), NAN,
      "eq. (B1) re-derived: h_s v_w |w_s'(c)| / (2c)");
  add("stall force (reference state)", "N", 0.1 * st.scene.motor.axial_force_n,
      value(r, "/reference_state/stall_force_n"), NAN);
  add("f(alpha = 0), free stator", "kHz", 42.0, value(r, "/reference_state/f_free_hz", 1e-3),
      value(f, "/modal/f_free_hz", 1e-3), "reduced: beam; FE: periodic cell, 2D continuum");
  add("f(alpha = 1), full contact, rigid rotor", "kHz", 48.0,
      value(r, "/reference_state/f_full_contact_rigid_hz", 1e-3), value(f, "/modal/f_full_contact_hz", 1e-3));
  add("f(alpha = 1), full contact, flexible rotor", "kHz", 48.0,
      value(r, "/reference_state/f_full_contact_flexible_hz/0", 1e-3),
      value(f, "/modal/f_full_contact_flexible_hz", 1e-3));
  add("f axisymmetric stator, n = n_w", "kHz", 42.0, NAN, value(f, "/modal/f_axisymmetric_hz", 1e-3),
      "real radii, clamped at r_i");
  add("contact fraction alpha (operating point)", "-", NAN, value(r, "/normal_contact/alpha"),
      value(f, "/normal_contact/alpha"));
  add("contact end b", "mm", NAN, value(r, "/normal_contact/b_m", 1e3), value(f, "/normal_contact/b_m", 1e3));
  add("contact begin c", "mm", NAN, value(r, "/normal_contact/c_m", 1e3), value(f, "/normal_contact/c_m", 1e3));
  add("stator peak deflection / first-harmonic amplitude", "-", NAN,
      value(r, "/normal_contact/stator_peak_m", 1.0 / get(r, "/normal_contact/stator_amplitude_m")),
      value(f, "/normal_contact/stator_peak_m", 1.0 / get(f, "/normal_contact/stator_amplitude_m")),
      "higher harmonics of the stator shape (contact-force harmonics near a dispersion branch)");
  add("moment amplitude for the target amplitude", "N m", NAN, value(r, "/normal_contact/moment_amplitude_n"),
      value(f, "/normal_contact/moment_amplitude_n"), "distance from the stator resonance");
  add("stall force (operating point)", "N", 0.1 * st.scene.motor.axial_force_n, value(r, "/speed_force/stall_force_n"),
      value(f, "/speed_force/stall_force_n"), "FE: stick/slip with F_T fed back to the stator");
  add("no-load speed (operating point)", "m/s", -0.47, value(r, "/speed_force/no_load_speed_m_s"),
      value(f, "/speed_force/no_load_speed_m_s"),
      "paper: v_r/[v_r] ~ -1 at no load; FE: 2D stator surface speed");
  add("peak stator surface speed", "m/s", NAN, value(f, "/speed_force/beam_surface_speed_peak_m_s"),
      value(f, "/speed_force/stator_surface_speed_peak_m_s"),
      "reduced column: beam (h_s/2) v_w k^2 w^ at the FE's amplitude; FE: -v_w du_x/dx on the 2D stator top");
  add("no-load speed, F_T not fed back (paper's decoupling)", "m/s", NAN, NAN,
      st.scene.studies.coupling ? value(f, "/speed_force/decoupled/no_load_speed_m_s") : Value{},
      "FE with tangential_coupling = false");
  // The jump rows. The FE's jump is a turning point of its sweep by definition (NaN where there is
  // none); the reduced sweep's "jump" is its branch end, a turning point or not. A turning point and
  // a branch end that is none (the amplitude diverging, the range's end) are not the same event, so
  // the FE-reduced verdict then says so instead of measuring the difference.
  auto jump_row = [&](const std::string &quantity, const double paper, const std::string &sweep, const std::string &note) {
    const std::string reduced_end = r.contains("resonance") ? r["resonance"].value(sweep + "_end", std::string()) : "";
    add(quantity, "kHz", paper, value(r, "/resonance/" + sweep + "_jump_hz", 1e-3),
        value(f, "/resonance/" + sweep + "_jump_hz", 1e-3),
        (r.contains("resonance") ? "reduced branch end: " + reduced_end : std::string()) + note);
    json &x = rows.back();
    if (x["verdict_fem_vs_reduced"].is_string() && reduced_end != "turning point")
      x["verdict_fem_vs_reduced"] = "not comparable (the FE value is a turning point, the reduced branch end is none)";
  };
  jump_row("sweep-down jump frequency", 42.0, "sweep_down",
           f.contains("resonance") && f["resonance"].contains("traces")
             ? "; FE traces end: " + trace_ends(f["resonance"]["traces"]) + " (FE range from models.fem)"
             : std::string());
  jump_row("sweep-up jump frequency", NAN, "sweep_up", "");
  // drop rows that no model filled
  json kept = json::array();
  for (const auto &x : rows)
    if (!x["reduced"].is_null() || !x["fem"].is_null())
      kept.push_back(x);
  return kept;
}
} // namespace rooms
} // namespace usm::compare

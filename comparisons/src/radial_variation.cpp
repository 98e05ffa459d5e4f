// Assumption 7 measured (issue 14): from the annular model to the planar models at one radius, one
// change at a time (radial_variation.hpp).
#include <usm/compare/decomposition.hpp>
#include <usm/compare/radial_variation.hpp>
#include "decomposition_rows.h"
#include <usm/results.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace usm::compare
{
using nlohmann::json;

namespace
{
using Clock = std::chrono::steady_clock;
double seconds_since(const Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

const std::vector<std::string> &quantities()
{
  static const std::vector<std::string> q{"alpha", "b_m", "c_m", "stall_torque_n_m", "no_load_speed_rad_s"};
  return q;
}

json number_or_null(const double x) { return std::isfinite(x) ? json(x) : json(); }

double number(const json &j, const std::string &key)
{
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

/// Row of the annular study (`source`: the summary itself or its `uniform_drive`), zone at the mean
/// or the outer radius.
json annular_row(const json &source, const bool outer, const double n_waves, const double radius)
{
  const std::string at = outer ? "_outer_radius" : "_mean_radius";
  json r{{"model", "annular"}, {"radius_m", radius}, {"converged", true}};
  for (const std::string q : {"stall_torque_n_m", "no_load_speed_rad_s"})
    r[q] = source[q], r[q + "_error_estimate"] = source.value(q + "_error_estimate", json());
  r["b_m"]                  = source["b" + at + "_m"];
  r["c_m"]                  = source["c" + at + "_m"];
  r["b_m_error_estimate"]   = source.value("b" + at + "_m_error_estimate", json());
  r["c_m_error_estimate"]   = source.value("c" + at + "_m_error_estimate", json());
  const double wavelength   = 2 * M_PI * radius / n_waves;
  r["alpha"]                = number_or_null((number(r, "b_m") + number(r, "c_m")) / wavelength);
  r["alpha_error_estimate"] = number_or_null((number(r, "b_m_error_estimate") + number(r, "c_m_error_estimate")) / wavelength);
  return r;
}

/// A planar row at radius r: the decomposition's row (studies normal_contact and speed_force with
/// its error bars), force and speed turned into torque -F_motor r and angular speed v / r.
/// `calibrate_member`: the row's modulus is calibrated, and each member of its error-bar family
/// calibrates it on its own mesh (returns the factor), so that the bar includes the calibration's
/// mesh error.
json planar_row(const Scene &s, const std::string &model, const double radius, const std::string &error_bars,
                const std::function<double(const Scene &)> &calibrate_member = {})
{
  DecompositionStep st;
  st.model = model;
  st.scene = s;
  if (calibrate_member)
  {
    st.calibrated_modulus = true;
    decomposition_rows::calibrate_row_family(st, error_bars, calibrate_member);
  }
  json row = solve_decomposition_row(st, error_bars);
  json r{{"model", model}, {"radius_m", radius}, {"converged", row.value("converged", false)},
         {"failure", row.value("failure", std::string())}, {"wall_time_s", row.value("wall_time_s", 0.0)},
         {"error_estimates_wall_time_s", row.value("error_estimates_wall_time_s", 0.0)},
         {"modulus_factor", s.motor.stator.modulus_factor}, {"wavelength_m", s.motor.wavelength_m}};
  if (row.contains("member_modulus_factors"))
    r["member_modulus_factors"] = row["member_modulus_factors"];
  // the calibration's part of the bars: the factor's family and the sensitivities (planar units)
  if (row.contains("calibration_error"))
    r["calibration_error"] = row["calibration_error"];
  for (const std::string q : {"alpha", "b_m", "c_m"})
    r[q] = row.value(q, json()), r[q + "_error_estimate"] = row.value(q + "_error_estimate", json());
  const auto scaled = [&](const std::string &from, const std::string &to, const double factor) {
    r[to]                     = number_or_null(number(row, from) * factor);
    r[to + "_error_estimate"] = number_or_null(number(row, from + "_error_estimate") * std::abs(factor));
  };
  // signs as the annular model's torque on the rotor (negative: the rotor driven against the wave);
  // the planar F_motor is positive where it drives the rotor to negative speeds (formulation §2)
  scaled("stall_force_n", "stall_torque_n_m", -radius);
  scaled("no_load_speed_m_s", "no_load_speed_rad_s", 1 / radius);
  return r;
}

/// The chain at one radius, each row with its deltas against the one before.
json chain(const std::string &name, std::vector<std::pair<std::string, json>> rows)
{
  json out = json::array();
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    json &r      = rows[i].second;
    r["chain"]   = name;
    r["step"]    = fmt::format("{}{}", name == "mean_radius" ? "m" : "a", i);
    r["change"]  = rows[i].first;
    if (i > 0)
      add_row_deltas(r, rows[i - 1].second, quantities());
    out.push_back(r);
  }
  return out;
}

/// " (change against the row above)" of a row of the chain, "" for the first row
std::string change_text(const json &row, const std::string &q)
{
  if (!row.value("delta_relative", json::object()).contains(q))
    return "";
  // "(-0.1 %)", "(-0.1 %, within bars)"
  return " (" + row_change_percent(row, q) + (row_change_within_bars(row, q) ? ", within bars" : "") + ")";
}
} // namespace

Scene planar_scene_at_radius(const Scene &scene, const double radius_m, const double modulus_factor)
{
  Scene s                        = scene;
  s.motor.wavelength_m           = 2 * M_PI * radius_m / scene.motor.n_waves;
  s.motor.stator.modulus_factor  = modulus_factor;
  s.motor.rotor.rigid            = true;
  s.operating_point.excitation   = Excitation::first_harmonic;
  s.operating_point.rotor_speed_m_s = 0.0;
  if (s.fem)
  {
    s.fem->plane_condition     = "stress";
    s.fem->layer_model         = "foundation";
    s.fem->tangential_coupling = false;
    s.fem->modulus_calibration = "none";
  }
  return s;
}

json run_radial_variation(const Scene &scene, const json &annular, const std::function<void(const std::string &)> &progress)
{
  const auto t0  = Clock::now();
  auto       say = [&](const std::string &m) {
    if (progress)
      progress(m);
  };
  const double n_w = scene.motor.n_waves, r_m = annular.at("mean_radius_m").get<double>(),
               r_a = annular.at("outer_radius_m").get<double>();
  const std::string bars = scene.studies.decomposition_error_bars;
  json calibrations = json::array();
  // the strip at radius r (on the scene's mesh or a member's) with its modulus calibrated to the
  // annulus's free frequency (order n_w), from the material's factor 1
  auto calibrated_factor = [&](Scene s, const double r) {
#ifdef USM_HAVE_FEM_MODAL
    s.motor.stator.modulus_factor = 1.0;
    // a failure: recorded, then the row's (or its member's)
    return decomposition_rows::recorded_calibration(s, annular.at("f_free_hz").get<double>(), {{"radius_m", r}}, calibrations)
      .motor.stator.modulus_factor;
#else
    (void)r;
    return s.motor.stator.modulus_factor;
#endif
  };
  auto calibrated = [&](const double r) -> std::pair<Scene, std::string> {
    Scene s = planar_scene_at_radius(scene, r, 1.0);
#ifdef USM_HAVE_FEM_MODAL
    s.motor.stator.modulus_factor = calibrated_factor(s, r);
    return {s, ""};
#else
    return {s, "this build has no FE modal model (no calibration)"};
#endif
  };
  auto row_at = [&](const Scene &s, const std::string &model, const double r, const std::string &unavailable,
                    const bool calibrated_modulus = false) {
    say(fmt::format("radial variation: {} at r = {:.2f} mm, modulus factor {:.4g}", model, 1e3 * r, s.motor.stator.modulus_factor));
    if (!unavailable.empty())
      return json{{"model", model}, {"radius_m", r}, {"converged", false}, {"failure", unavailable}};
    if (calibrated_modulus) // each member of the row's error-bar family calibrated on its own mesh
      return planar_row(s, model, r, bars, [&](const Scene &member) { return calibrated_factor(member, r); });
    return planar_row(s, model, r, bars);
  };
  json rows = json::array();
  for (const bool outer : {false, true})
  {
    const double r     = outer ? r_a : r_m;
    const auto [sc, u] = calibrated(r);
    const std::string where = outer ? "outer radius r_a" : "mean radius r_m";
    std::vector<std::pair<std::string, json>> c{
      {"annular model as computed (zone at the " + where + ")", annular_row(annular, outer, n_w, r)},
      {"the drive's surface wave of the mean-radius station at every station (compliances unchanged)",
       annular_row(annular.at("uniform_drive"), outer, n_w, r)},
      {"annulus -> planar FE strip at the " + where + " (lambda = 2 pi r / n_w), modulus calibrated so that its free k-mode "
       "equals the annulus's free frequency; also changes: plane stress, the stator's support (foundation k_s instead of "
       "the clamp at r_i), the amplitude target (mid-plane instead of the top surface), the rotor speed omega_r r uniform",
       row_at(sc, "fem", r, u, true)},
      {"modulus: calibrated -> the annulus's material (factor 1)", row_at(planar_scene_at_radius(scene, r, 1.0), "fem", r, "")},
      {"planar FE strip -> reduced beam (same material, radius, excitation)", row_at(planar_scene_at_radius(scene, r, 1.0), "reduced", r, "")}};
    for (const auto &x : chain(outer ? "outer_radius" : "mean_radius", c))
      rows.push_back(x);
  }
  bool all = true;
  for (const auto &r : rows)
    all = all && r.value("converged", false);
  return json{{"rows", rows}, {"converged", all}, {"modulus_calibrations", calibrations}, {"error_bars", bars},
              {"mean_radius_m", r_m}, {"outer_radius_m", r_a}, {"wall_time_s", seconds_since(t0)}};
}

json assumption_7_items(const json &rv)
{
  json items = json::array();
  if (!rv.contains("rows"))
    return items;
  const auto item = [&](const std::string &name, const std::string &test, const std::string &step, const std::string &extra) {
    const json *r = row_of_step(rv["rows"], step);
    if (!r || !r->value("converged", false) || !r->contains("delta_relative"))
      return;
    const json &d = (*r)["delta_relative"];
    std::vector<std::string> unresolved;
    for (const auto &q : quantities())
      if ((*r)["delta_resolved"].contains(q) && (*r)["delta_resolved"][q].is_boolean() && !(*r)["delta_resolved"][q].get<bool>())
        unresolved.push_back(q);
    std::string note = extra;
    if (!unresolved.empty())
      note += fmt::format("{}within the two rows' bars (no claim): {}", note.empty() ? "" : "; ", fmt::join(unresolved, ", "));
    items.push_back({{"assumption", name}, {"test", test}, {"contact_length", d.value("alpha", json())},
                     {"resonance_frequency", nullptr}, {"stall_force", d.value("stall_torque_n_m", json())},
                     {"no_load_speed", d.value("no_load_speed_rad_s", json())}, {"note", note}});
  };
  item("7a. radial variation of the drive across the strip", "annular model, drive uniform (mean-radius station's) vs as computed; zone at r_a",
       "a1", "relative change of the uniform-drive row against the annular model (torque for stall force, rad/s for speed)");
  item("7a. radial variation of the drive across the strip", "as above, zone at r_m", "m1", "");
  item("7b. annulus -> planar strip at one radius (confounded)", "planar FE at r_m (modulus calibrated to the annulus's f_free) vs annular at uniform drive",
       "m2", "also changes plane stress, support, amplitude target and the rotor speed's radial variation");
  item("7b. annulus -> planar strip at one radius (confounded)", "as above at r_a", "a2", "");
  return items;
}

namespace
{
/// the annular study's headline values: summary key, label, display scale
const std::vector<std::tuple<std::string, std::string, double>> &annular_headlines()
{
  static const std::vector<std::tuple<std::string, std::string, double>> h{
    {"f_free_hz", "free frequency, order n_w [kHz]", 1e-3},  {"stall_torque_n_m", "stall torque [N m]", 1},
    {"no_load_speed_rad_s", "no-load speed [rad/s]", 1},      {"b_mean_radius_m", "b at the mean radius [mm]", 1e3},
    {"c_mean_radius_m", "c at the mean radius [mm]", 1e3},    {"b_outer_radius_m", "b at r_a [mm]", 1e3},
    {"c_outer_radius_m", "c at r_a [mm]", 1e3}};
  return h;
}
} // namespace

std::string annular_convergence_markdown(const json &a)
{
  if (!a.value("converged", false) || !a.contains("error_estimates"))
    return "";
  const json &e = a["error_estimates"];
  std::string md = fmt::format(
    "Annular model: each headline value's families, in the harmonics (M = {}) at the study's mesh and in the (r, z) "
    "mesh ({}) at M = {} (formal order 2 for the contact values, 2p for the frequency; the bar of the reported member, "
    "relative):\n\n| quantity | family | members | behaviour | observed order | bar |\n| --- | --- | --- | --- | --- | --- |\n",
    a.value("harmonic_family", json::array()).dump(), a.value("mesh_family", std::string()), a.value("harmonics", 0));
  const auto row = [&](const std::string &label, const char *family, const json &f, const double scale) {
    if (!f.is_object() || !f.contains("family"))
      return;
    std::vector<std::string> members;
    for (const auto &v : f["family"])
      members.push_back(v.is_number() ? fmt::format("{:.7g}", scale * v.get<double>()) : std::string("—"));
    // a missing or null entry reads as NaN (operator[] on a const json would not be defined there)
    const auto   number_or_nan = [&](const char *k) { return f.value(k, json()).is_number() ? f[k].get<double>() : NAN; };
    const double value = number_or_nan("value"), bar = number_or_nan("error");
    md += fmt::format("| {} | {} | {} | {} | {} | {:.1e} |\n", label, family, fmt::join(members, ", "),
                      f.value("behaviour", std::string("—")),
                      f.value("observed_order", json(nullptr)).is_number() ? fmt::format("{:.2f}", f["observed_order"].get<double>())
                                                                           : std::string("—"),
                      bar / std::abs(value));
  };
  for (const auto &[key, label, scale] : annular_headlines())
  {
    if (!e.contains(key))
      continue;
    if (e[key].contains("harmonics") || e[key].contains("mesh"))
    {
      row(label, "harmonics", e[key].value("harmonics", json()), scale);
      row(label, "mesh", e[key].value("mesh", json()), scale);
    }
    else
      row(label, "mesh", e[key], scale);
  }
  return md + "\n";
}

std::string annular_markdown(const json &a)
{
  std::string md = "## Annular model (stator annulus in 3D elasticity, contact per radius)\n\n";
  if (!a.value("converged", false))
    return md + "not computed: " + a.value("failure", std::string("no reason recorded")) + "\n\n";
  md += a.value("model", std::string()) + ". Excitation: " + a.value("excitation", std::string()) +
        fmt::format(". M = {} harmonics, {} stations across the strip, {} unknowns; mesh family: {}.\n\n", a.value("harmonics", 0),
                    a.value("stations", 0), a.value("n_dofs", 0), a.value("mesh_family", std::string()));
  md += "| quantity | value | error bar (harmonics + mesh) | observed order in M | observed order in the mesh |\n"
        "| --- | --- | --- | --- | --- |\n";
  // the observed order of a family, or its behaviour where it has none
  const auto order = [&](const std::string &key, const std::string &family) {
    const json &e = a.value("error_estimates", json::object());
    if (!e.contains(key))
      return std::string("-");
    const json &f = family.empty() ? e[key] : e[key].value(family, json::object());
    if (f.contains("observed_order") && f["observed_order"].is_number())
      return fmt::format("{:.2f}", f["observed_order"].get<double>());
    return f.value("behaviour", std::string("-"));
  };
  for (const auto &[key, label, scale] : annular_headlines())
    md += fmt::format("| {} | {:.6g} | {:.2g} | {} | {} |\n", label, number(a, key) * scale, number(a, key + "_error_estimate") * scale,
                      key == "f_free_hz" ? std::string("-") : order(key, "harmonics"), key == "f_free_hz" ? order(key, "") : order(key, "mesh"));
  md += fmt::format("| Coulomb torque mu n_w int int F_N r^2 (all slip, circumferential) [N m] | {:.6g} | | | |\n"
                    "| no-load speed [rpm] | {:.5g} | | | |\n| power balance at stall (relative) | {:.2g} | | | |\n\n",
                    number(a, "coulomb_torque_n_m"), number(a, "no_load_speed_rpm"),
                    a.contains("stall_power_w") ? number(a["stall_power_w"], "balance_relative") : NAN);
  if (a.contains("zone") && a["zone"].is_array() && !a["zone"].empty())
  {
    md += "Zone per radius (arc lengths about the crest; every fourth station):\n\n| r [mm] | b [mm] | c [mm] | alpha |\n| --- | --- | --- | --- |\n";
    const auto &z = a["zone"];
    std::vector<std::size_t> shown;
    for (std::size_t j = 0; j < z.size(); j += 4)
      shown.push_back(j);
    if (shown.back() + 1 != z.size())
      shown.push_back(z.size() - 1);
    for (const std::size_t j : shown)
    {
      const double r = number(z[j], "radius_m"), b = number(z[j], "b_m"), c = number(z[j], "c_m");
      md += fmt::format("| {:.2f} | {:.4f} | {:.4f} | {:.4f} |\n", 1e3 * r, 1e3 * b, 1e3 * c,
                        (b + c) / (2 * M_PI * r / number(a, "n_waves")));
    }
    md += "\n";
  }
  return md;
}

std::string radial_variation_markdown(const json &rv)
{
  std::string md = "## Assumption 7 measured: the annular model against the planar models at one radius\n\n";
  if (!rv.contains("rows"))
    return md + "not run\n\n";
  md += fmt::format("Two chains, one change at a time, every row computed in this run with its error bar (annular: harmonics "
                    "M/2, M, 2M plus the (r, z) mesh family; planar: studies.decomposition.error_bars = {}). Torque of a "
                    "planar row = -F_motor r (the annular model's sign: torque on the rotor), speed = v / r; alpha = (b + c) / (2 pi r / n_w) at the row's radius. A change "
                    "within the two rows' bars is marked and makes no claim. r_m = {:.2f} mm, r_a = {:.2f} mm.\n\n",
                    rv.value("error_bars", std::string("?")), 1e3 * number(rv, "mean_radius_m"), 1e3 * number(rv, "outer_radius_m"));
  for (const std::string ch : {"mean_radius", "outer_radius"})
  {
    md += fmt::format("**Zone at the {}**\n\n| step | change | alpha | b [mm] | c [mm] | stall torque [N m] | no-load speed [rad/s] |\n"
                      "| --- | --- | --- | --- | --- | --- | --- |\n",
                      ch == "mean_radius" ? "mean radius" : "outer radius");
    for (const auto &r : rv["rows"])
    {
      if (r.value("chain", std::string()) != ch)
        continue;
      if (!r.value("converged", false))
      {
        md += fmt::format("| {} | {} | not computed: {} | | | | |\n", r.value("step", std::string()), r.value("change", std::string()),
                          r.value("failure", std::string()));
        continue;
      }
      md += fmt::format("| {} | {} | {}{} | {}{} | {}{} | {}{} | {}{} |\n", r.value("step", std::string()), r.value("change", std::string()),
                        row_value_with_bar(r, "alpha", 1, "{:.4f}"), change_text(r, "alpha"),
                        row_value_with_bar(r, "b_m", 1e3, "{:.4f}"), change_text(r, "b_m"), row_value_with_bar(r, "c_m", 1e3, "{:.4f}"),
                        change_text(r, "c_m"), row_value_with_bar(r, "stall_torque_n_m", 1, "{:.4f}"),
                        change_text(r, "stall_torque_n_m"), row_value_with_bar(r, "no_load_speed_rad_s", 1, "{:.4f}"),
                        change_text(r, "no_load_speed_rad_s"));
    }
    md += "\n";
  }
  // the sentences, from the rows: what the drive's radial variation does (the only single-cause step)
  const json *a1 = row_of_step(rv["rows"], "a1");
  if (a1 && a1->value("converged", false))
  {
    const auto part = [&](const std::string &q, const std::string &what) { return what + " " + row_change(*a1, q); };
    md += "Making the drive uniform across the strip (the only step that changes one cause) moves: " + part("alpha", "alpha at r_a") + ", " +
          part("stall_torque_n_m", "stall torque") + ", " + part("no_load_speed_rad_s", "no-load speed") +
          ". The step from the annulus to the strip at one radius changes several things at once (named in its row); its "
          "differences are the sum of those and are not attributed to any one of them.\n\n";
  }
  return md;
}
} // namespace usm::compare

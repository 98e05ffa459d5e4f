// The slender limit at a fixed beam (slenderness.hpp): the FE strip and the reduced beam on scenes
// that change only the stator's slenderness, each row with its error bars.
#include "harness_support.h"
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/slenderness.hpp>
#include <usm/exit_status.hpp>
#include <usm/reduced/studies.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/jump_frequencies.hpp>
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>
#include <new>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::num;
using support::seconds_since;

Scene slender_scene(const Scene &scene, const double s)
{
  if (!(s > 0) || !std::isfinite(s))
    throw SceneError(fmt::format("{}: key 'studies.slenderness.factors': {} is not a positive number", scene.source_file, s));
  Scene out = scene;
  auto &st  = out.motor.stator;
  st.height_m *= s;
  st.youngs_modulus_pa /= s * s * s;
  st.density_kg_m3 /= s;
  return out;
}

namespace
{
using Values = std::map<std::string, double>;

const std::vector<std::string> &quantities()
{
  static const std::vector<std::string> q{"alpha", "b_m", "c_m", "moment_amplitude_n", "sweep_up_jump_hz"};
  return q;
}

bool with_jump(const Scene &s) { return s.studies.resonance.has_value(); }

/// The reduced model's normal contact at the operating point (eqs. 36-43) and, where the scene has
/// a resonance study, its sweep-up jump (a member whose sweep does not end at a turning point
/// reads NaN, as in reduced_error_estimates).
Values reduced_values(const Scene &s, const int harmonics)
{
  Values v;
  const reduced::NormalContactModel m(s, harmonics);
  const reduced::NormalSolution     sol = m.solve();
  v["alpha"]              = sol.alpha(m.wavelength());
  v["b_m"]                = sol.b;
  v["c_m"]                = sol.c;
  v["moment_amplitude_n"] = sol.moment_amplitude;
  v["sweep_up_jump_hz"]   = NAN;
  if (with_jump(s))
  {
    const auto &q = *s.studies.resonance;
    const reduced::ResonanceCurve c =
      reduced::resonance_curve(s, harmonics, q.frequency_min_hz, q.frequency_max_hz, q.max_steps, q.step, false);
    if (c.sweep_up_end == "turning point" && c.sweep_up_jump_hz)
      v["sweep_up_jump_hz"] = *c.sweep_up_jump_hz;
  }
  return v;
}

#ifdef USM_HAVE_FEM_PLANAR
/// The FE normal contact at the operating point and the sweep-up jump (jump_frequencies_study: the
/// sweep to its first turning point, the same jump as the whole resonance study's), at the scene's
/// modulus factor. Throws where a solve does not converge.
Values fem_values(const Scene &s, const fem::SolveOptions &o)
{
  Values v;
  const fem::NormalContactResult n = fem::normal_contact_study(s, o);
  if (!n.converged)
    throw std::runtime_error(fmt::format("FE normal contact on {}: {}", fem_mesh_name(s), n.failure));
  v["alpha"]              = n.alpha;
  v["b_m"]                = n.b_m;
  v["c_m"]                = n.c_m;
  v["moment_amplitude_n"] = n.moment_amplitude_n;
  v["sweep_up_jump_hz"]   = NAN;
  if (with_jump(s))
  {
    const fem::JumpFrequencyResult j = fem::jump_frequencies_study(s, true, false, o);
    if (!j.converged)
      throw std::runtime_error(fmt::format("FE sweep up on {}: {}", fem_mesh_name(s), j.failure));
    if (j.sweep_up_end == "first turning point")
      v["sweep_up_jump_hz"] = j.sweep_up_jump_hz;
  }
  return v;
}
#endif

/// A member of a bar's family: its values, or NaN for each (so that the bars are absent, never
/// made up) with the reason appended to `failures`.
Values member_or_nan(const std::function<Values()> &solve, json &failures)
{
  try
  {
    return solve();
  }
  catch (const std::exception &e)
  {
    if (support::ends_the_harness_run(e))
      throw;
    failures.push_back(e.what());
    Values v;
    for (const auto &q : quantities())
      v[q] = NAN;
    return v;
  }
}

json values_json(const Values &v)
{
  json j = json::object();
  for (const auto &q : quantities())
    j[q] = num(v.at(q));
  return j;
}

/// Writes "<q>_error_estimate" into `model` from the family's estimates.
void attach(json &model, const json &estimates)
{
  for (const auto &q : quantities())
    model[q + "_error_estimate"] = estimates.contains(q) ? estimates[q]["error_estimate"] : json(nullptr);
  model["error_estimates"] = estimates;
}

json reduced_row(const Scene &s, const bool error_bars)
{
  const int n = s.reduced->harmonics;
  json      r = values_json(reduced_values(s, n));
  r["harmonics"] = n;
  if (!error_bars)
    return r;
  json                failures = json::array();
  std::vector<Values> members{member_or_nan([&] { return reduced_values(s, 2 * n); }, failures),
                              member_or_nan([&] { return reduced_values(s, 4 * n); }, failures)};
  if (!failures.empty())
    r["error_bar_failures"] = failures;
  json est = json::object();
  for (const auto &q : quantities())
  {
    const double v = r[q].is_number() ? r[q].get<double>() : NAN;
    est[q] = estimate_json({v, members[0].at(q), members[1].at(q)}, fmt::format("N = {}, {}, {}", n, 2 * n, 4 * n), 0);
  }
  attach(r, est);
  return r;
}

#ifdef USM_HAVE_FEM_PLANAR
/// The row's FE scene: calibrated on its own mesh where the scene asks (the factor then held by
/// the row's family), else at the scene's factor.
Scene fem_scene_of(const Scene &s)
{
  Scene out = s;
#ifdef USM_HAVE_FEM_MODAL
  if (s.fem->modulus_calibration == "free_frequency")
  {
    out = fem::with_calibrated_modulus(s, fem::beam_free_frequency_hz(s));
    out.fem->modulus_calibration = "none";
  }
#else
  if (s.fem->modulus_calibration == "free_frequency")
    throw std::runtime_error("the modulus calibration needs fem/modal, which this build lacks");
#endif
  return out;
}

json fem_row(const Scene &given, const bool error_bars, const std::string &family_kind, const fem::SolveOptions &o)
{
  const Scene  s          = fem_scene_of(given);
  const bool   calibrated = given.fem->modulus_calibration == "free_frequency";
  const Values v          = fem_values(s, o);
  json         r          = values_json(v);
  r["modulus_factor"]     = s.motor.stator.modulus_factor;
  r["mesh"]               = fem_mesh_name(s);
  if (!error_bars)
    return r;
  // the row's other members at the held factor: its mesh coarsened by 4 and 2 in every direction
  // (the decomposition's "coarsened" family: the bar of the finest member, Roache's GCI), or
  // coarsened and refined by 2 ("bracketing": the row in the middle)
  // A member that cannot be solved (a mesh that cannot be coarsened, a sweep that does not
  // converge) leaves the row's values and takes away the bars it would give.
  const bool  bracketing = family_kind == "bracketing";
  const auto  member_mesh = [&](const Scene &x, const int m) {
    return bracketing ? (m == 0 ? coarsened_fem_mesh(x, 1) : refined_fem_mesh(x, 1)) : coarsened_fem_mesh(x, m == 0 ? 2 : 1);
  };
  const std::size_t   reported = bracketing ? 1 : 2;
  std::vector<Values> members;
  std::vector<double> factors;
  std::vector<std::string> names;
  json failures = json::array();
  for (const int m : {0, 1})
  {
    members.push_back(member_or_nan([&] { return fem_values(member_mesh(s, m), o); }, failures));
    try
    {
      names.push_back(fem_mesh_name(member_mesh(s, m)));
    }
    catch (const SceneError &)
    {
      names.push_back(fmt::format("{} {} by {}", fem_mesh_name(s), bracketing && m == 1 ? "refined" : "coarsened",
                                  bracketing ? 2 : (m == 0 ? 4 : 2)));
    }
#ifdef USM_HAVE_FEM_MODAL
    if (calibrated)
    {
      const Values f = member_or_nan(
        [&] {
          return Values{{"factor", fem::with_calibrated_modulus(member_mesh(given, m), fem::beam_free_frequency_hz(given))
                                     .motor.stator.modulus_factor}};
        },
        failures);
      factors.push_back(f.count("factor") ? f.at("factor") : NAN);
    }
#endif
  }
  // the family coarsest first, the row at `reported`
  const auto in_order = [&](const double a, const double b, const double row) {
    return bracketing ? std::vector<double>{a, row, b} : std::vector<double>{a, b, row};
  };
  const std::string family = bracketing ? fmt::format("{}, {} (the row), {} (held factor)", names[0], fem_mesh_name(s), names[1])
                                        : fmt::format("{}, {}, {} (held factor)", names[0], names[1], fem_mesh_name(s));
  json est = json::object();
  for (const auto &q : quantities())
    est[q] = estimate_json(in_order(members[0].at(q), members[1].at(q), v.at(q)), family, reported);
  if (calibrated)
  {
    // the calibration's own mesh error carried by the sensitivity (add_calibration_part)
    factors = in_order(factors.size() > 0 ? factors[0] : NAN, factors.size() > 1 ? factors[1] : NAN, s.motor.stator.modulus_factor);
    const json   e   = estimate_json(factors, family, reported, fe_estimate_settings(FeQuantity::eigenvalue, s.fem->degree));
    const double e_f = e["error_estimate"].is_number() ? e["error_estimate"].get<double>() : NAN;
    const double step = 1e-4 * s.motor.stator.modulus_factor;
    Scene        moved = s;
    moved.motor.stator.modulus_factor += step;
    const Values m = member_or_nan([&] { return fem_values(moved, o); }, failures);
    json calibration{{"factor_estimate", e}, {"factor_step", step}, {"sensitivity", json::object()}};
    for (const auto &q : quantities())
      calibration["sensitivity"][q] = num(add_calibration_part(est[q], v.at(q), m.at(q), step, e_f));
    r["calibration_error"] = calibration;
  }
  if (!failures.empty())
    r["error_bar_failures"] = failures;
  attach(r, est);
  return r;
}
#endif

/// j[key], or null where j is not an object holding it (a const json's operator[] must not be
/// asked for a missing key)
const json &entry(const json &j, const std::string &key)
{
  static const json null;
  return j.is_object() && j.contains(key) ? j[key] : null;
}

double bar_of(const json &model, const std::string &q)
{
  const json &b = entry(model, q + "_error_estimate");
  return b.is_number() ? b.get<double>() : NAN;
}
} // namespace

json run_slenderness(const Scene &scene, const StudySettings::Slenderness &settings,
                     const std::function<void(const std::string &)> &progress
#ifdef USM_HAVE_FEM_PLANAR
                     ,
                     const fem::SolveOptions &options
#endif
)
{
  const auto  t0 = Clock::now();
  const auto &factors = settings.factors;
  const bool  error_bars = settings.error_bars;
  json        out{{"factors", factors},
           {"held", "rho A, E I and the foundation of the scene's beam: h_s x s, E / s^3, rho / s"},
           {"error_bar_family", settings.error_bar_family},
           {"rows", json::array()}};
#ifndef USM_HAVE_FEM_PLANAR
  out["not_run"] = "usm-compare was built without fem/planar";
  return out;
#else
  if (!scene.reduced || !scene.fem)
  {
    out["not_run"] = "the scene needs both models.reduced and models.fem";
    return out;
  }
  fem::SolveOptions o = options;
  o.verbose           = false;
  o.vtu_file.clear();
  json previous;
  for (const double s : factors)
  {
    progress(fmt::format("slenderness: s = {:g} (stator height {:.4g} mm)", s, 1e3 * scene.motor.stator.height_m * s));
    Scene sc             = slender_scene(scene, s);
    sc.studies.resonance = settings.resonance;
    json row{{"slenderness", s}, {"stator_height_m", sc.motor.stator.height_m},
             {"youngs_modulus_pa", sc.motor.stator.youngs_modulus_pa}, {"density_kg_m3", sc.motor.stator.density_kg_m3}};
    const auto tr = Clock::now();
    try
    {
      row["reduced"] = reduced_row(sc, error_bars);
      row["fem"]     = fem_row(sc, error_bars, settings.error_bar_family, o);
      row["converged"] = true;
    }
    catch (const std::exception &e)
    {
      if (support::ends_the_harness_run(e))
        throw;
      row["converged"] = false;
      row["failure"]   = e.what();
    }
    row["wall_time_s"] = seconds_since(tr);
    if (row["converged"].get<bool>())
    {
      json delta = json::object(), order = json::object();
      for (const auto &q : quantities())
      {
        const json &f = row["fem"][q], &r = row["reduced"][q];
        if (!f.is_number() || !r.is_number())
        {
          delta[q] = nullptr;
          continue;
        }
        const double d = f.get<double>() - r.get<double>();
        const double bar = bar_of(row["fem"], q) + bar_of(row["reduced"], q);
        delta[q] = {{"value", d}, {"error_estimate", num(bar)}, {"resolved", std::isfinite(bar) ? json(std::abs(d) > bar) : json(nullptr)}};
        // observed order in s against the row before: log(delta_prev / delta) / log(s_prev / s)
        if (!previous.is_null() && previous["delta"][q].is_object())
        {
          const double dp = previous["delta"][q]["value"].get<double>(), sp = previous["slenderness"].get<double>();
          order[q] = num(dp * d > 0 && sp != s ? std::log(dp / d) / std::log(sp / s) : NAN);
        }
      }
      row["delta"] = delta;
      row["order"] = order;
      previous     = row;
    }
    else
      previous = json();
    out["rows"].push_back(row);
  }
  out["wall_time_s"] = seconds_since(t0);
  return out;
#endif
}

std::string slenderness_markdown(const json &sl)
{
  if (!sl.contains("rows") || sl["rows"].empty())
    return sl.contains("not_run") ? "## The slender limit at a fixed beam\n\nNot run: " + sl["not_run"].get<std::string>() + "\n\n" : "";
  struct Q
  {
    std::string key, name, unit;
    double      scale;
    int         digits;
  };
  const std::vector<Q> qs{{"alpha", "α", "", 1, 5},
                          {"b_m", "b̃", "mm", 1e3, 5},
                          {"c_m", "c̃", "mm", 1e3, 5},
                          {"moment_amplitude_n", "M̂", "N m", 1, 5},
                          {"sweep_up_jump_hz", "sweep-up jump", "Hz", 1, 2}};
  auto val = [](const json &m, const Q &q, const std::string &k) -> std::string {
    if (!entry(m, k).is_number())
      return "—";
    return fmt::format("{:.{}f}", q.scale * m[k].get<double>(), q.digits);
  };
  auto bar = [](const json &m, const Q &q, const std::string &k) -> std::string {
    const auto b = k + "_error_estimate";
    if (!entry(m, b).is_number())
      return "";
    return fmt::format(" ± {:.2g}", q.scale * m[b].get<double>());
  };
  std::string md = "## The slender limit at a fixed beam\n\n"
                   "One change: the stator's slenderness s (height s h_s, modulus E/s³, density ρ/s), so that ρA, EI "
                   "and the foundation of the reduced model's beam are those of the scene on every row; the reduced "
                   "model's rows are computed all the same. The 2D strip's thickness corrections (shear, rotary "
                   "inertia, through-thickness compliance, the surface's distance from the mid-plane) fall with s, "
                   "formally as s². FE rows on the scene's mesh" +
                   std::string(sl["rows"][0].contains("fem") && sl["rows"][0]["fem"].contains("calibration_error")
                                 ? ", the modulus calibrated on each row's own scene and mesh"
                                 : "") +
                   "; bars: FE the mesh " +
                   std::string(sl.value("error_bar_family", std::string("coarsened")) == "bracketing"
                                 ? "coarsened and refined by 2 in every direction"
                                 : "coarsened by 4 and 2") +
                   " (and the calibration's part), reduced N, 2N, 4N. "
                   "Order: log(Δ_prev/Δ)/log(s_prev/s) against the row before.\n\n";
  md += "| s | h_s [mm] | quantity | FE | reduced | FE − reduced | order in s |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto &row : sl["rows"])
  {
    const std::string head = fmt::format("| {:g} | {:.4g} ", row["slenderness"].get<double>(), 1e3 * row["stator_height_m"].get<double>());
    if (!row.value("converged", false))
    {
      md += head + "| — | not computed: " + row.value("failure", std::string()) + " | | | |\n";
      continue;
    }
    for (const auto &q : qs)
    {
      const json &d = entry(entry(row, "delta"), q.key);
      std::string dv = "—", ov = "—";
      if (d.is_object())
      {
        dv = fmt::format("{:+.{}f}", q.scale * d["value"].get<double>(), q.digits);
        if (d["error_estimate"].is_number())
          dv += fmt::format(" ± {:.2g}{}", q.scale * d["error_estimate"].get<double>(),
                            d["resolved"].get<bool>() ? "" : " (within the bars)");
      }
      if (entry(entry(row, "order"), q.key).is_number())
        ov = fmt::format("{:.2f}", row["order"][q.key].get<double>());
      const json &fe = entry(row, "fem"), &red = entry(row, "reduced");
      md += head + fmt::format("| {}{} | {}{} | {}{} | {} | {} |\n", q.name, q.unit.empty() ? "" : " [" + q.unit + "]",
                               val(fe, q, q.key), bar(fe, q, q.key), val(red, q, q.key), bar(red, q, q.key), dv, ov);
    }
  }
  // the paragraph: what the rows show, per quantity, from the last two rows' orders
  md += "\n";
  const json &last = sl["rows"].back();
  if (last.value("converged", false))
  {
    std::vector<std::string> limit, other, unresolved;
    for (const auto &q : qs)
    {
      if (!entry(entry(last, "order"), q.key).is_number() || sl["rows"].size() < 2)
        continue;
      // an order is read only from differences both rows resolve (beyond their bars)
      const json &prev = sl["rows"][sl["rows"].size() - 2];
      auto resolved = [&q](const json &row) {
        const json &d = entry(entry(row, "delta"), q.key);
        return d.is_object() && d["resolved"].is_boolean() && d["resolved"].get<bool>();
      };
      if (!resolved(last) || !resolved(prev))
      {
        unresolved.push_back(q.name);
        continue;
      }
      const double p = last["order"][q.key].get<double>();
      (p > 1.5 && p < 2.5 ? limit : other).push_back(fmt::format("{} (order {:.2f})", q.name, p));
    }
    if (!limit.empty())
      md += fmt::format("Between the last two rows the FE − reduced difference falls as s² for {}: there it is the "
                        "strip's thickness, and the two models meet in the slender limit. ",
                        fmt::join(limit, ", "));
    if (!other.empty())
      md += fmt::format("Not at the formal order between the last two rows: {}; its cause is not isolated by these rows. ",
                        fmt::join(other, ", "));
    if (!unresolved.empty())
      md += fmt::format("No order is read for {}: a difference of the last two rows lies within its bars. ",
                        fmt::join(unresolved, ", "));
    md += "\n\n";
  }
  return md;
}
} // namespace usm::compare

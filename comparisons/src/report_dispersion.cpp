// The report's dispersion table (issue 11, formulation.md §3): see report_dispersion.hpp.
#include <usm/compare/report_dispersion.hpp>

#include <fmt/format.h>

#include <cmath>

namespace usm::compare
{
using nlohmann::json;
namespace
{
std::string number(const json &v, const char *format)
{
  if (!v.is_number())
    return "—";
  return fmt::format(fmt::runtime(format), v.get<double>());
}

std::string percent(const json &v)
{
  if (!v.is_number())
    return "—";
  return fmt::format("{:+.2f} %", 100 * v.get<double>());
}

std::string kilohertz(const json &v)
{
  return v.is_number() ? fmt::format("{:.2f}", 1e-3 * v.get<double>()) : "—";
}

std::string flag(const json &h)
{
  const bool beam = h.value("beam_flagged", false), strip = h.value("strip_flagged", false);
  if (beam && strip)
    return "**beam, strip**";
  if (beam || strip)
    return beam ? "**beam**" : "**strip**";
  return h.value("flagged", false) ? "**yes**" : "";
}
/// Beam theories against the strip: which thickness effect carries the Bernoulli-Euler branch to
/// the strip's (empty where the summary predates strip_material_beams).
std::string thickness_effects_markdown(const json &d)
{
  const json harmonics = d.value("harmonics", json::array());
  if (harmonics.empty() || !harmonics[0].contains("strip_material_beams"))
    return "";
  const json  p = d.value("parameters", json::object());
  std::string md = fmt::format(
    "\n\nWhich thickness effect separates the beam's branch from the strip's: the flexural branch at n k of a beam of the "
    "strip's own material and section (modulus factor {}, plane {}; plane strain bends with E / (1 - nu^2)), one effect "
    "at a time: Bernoulli-Euler (the reduced model's kind of beam), rotary inertia alone, shear alone (Cowper's kappa = "
    "{}), both (Timoshenko); each with f_beam / f_strip - 1. The strip's branch is the dispersion table's (the one nearest n Omega): "
    "the comparison holds where that is its flexural (A0) branch.\n\n"
    "| n | n k h_s | strip branch [kHz] | Bernoulli-Euler [kHz] | rotary inertia | shear | Timoshenko |\n|---|---|---|---|---|---|---|\n",
    number(p.value("strip_modulus_factor", json()), "{:.4g}"), p.value("plane_condition", std::string("?")),
    number(p.value("shear_coefficient", json()), "{:.4f}"));
  auto cell = [](const json &b, const std::string &t) {
    return fmt::format("{} ({})", kilohertz(b.value(t + "_hz", json())), percent(b.value(t + "_vs_strip", json())));
  };
  for (const json &h : harmonics)
  {
    const json b = h.value("strip_material_beams", json::object());
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", number(h.value("n", json()), "{:.0f}"),
                      number(h.value("wavenumber_times_height", json()), "{:.2f}"), kilohertz(h.value("strip_branch_hz", json())),
                      cell(b, "bernoulli_euler"), cell(b, "rotary_inertia"), cell(b, "shear"), cell(b, "timoshenko"));
  }
  // the computed reading at n = 1: the share of the Bernoulli-Euler gap that each effect closes alone
  const json   b1  = harmonics[0].value("strip_material_beams", json::object());
  const auto   gap = [&](const std::string &t) {
    const json v = b1.value(t + "_vs_strip", json());
    return v.is_number() ? std::abs(v.get<double>()) : NAN;
  };
  const double be = gap("bernoulli_euler"), ri = gap("rotary_inertia"), sh = gap("shear"), ti = gap("timoshenko");
  if (std::isfinite(be) && std::isfinite(ri) && std::isfinite(sh) && std::isfinite(ti) && be > 0)
    md += fmt::format(
      "\nAt n = 1 the Bernoulli-Euler beam lies {} from the strip's branch; rotary inertia alone closes {:.0f} % of that "
      "gap, shear alone {:.0f} %, both {:.0f} % (the Timoshenko beam {} from it).",
      percent(b1.value("bernoulli_euler_vs_strip", json())), 100 * (1 - ri / be), 100 * (1 - sh / be), 100 * (1 - ti / be),
      percent(b1.value("timoshenko_vs_strip", json())));
  return md;
}
} // namespace

std::string dispersion_markdown(const json &modal)
{
  if (!modal.is_object())
    return "";
  if (!modal.contains("dispersion"))
  {
    if (modal.contains("converged") && modal["converged"].is_boolean() && !modal["converged"].get<bool>())
      return fmt::format("Dispersion diagnostics: not computed (—): {}\n\n",
                         modal.value("error", modal.value("failure", std::string("no reason recorded"))));
    return "";
  }
  const json &d = modal["dispersion"];
  const json  p = d.value("parameters", json::object());
  std::string md = "### Dispersion: contact-force harmonics against the stator's branches\n\n";
  md += fmt::format(
    "Harmonic n of the wave-frame steady state loads the stator at wave number n k and frequency n f. Distance: "
    "(n Omega - omega_branch) / omega_branch; flagged within ±{:.0f} %. Beam: the reduced model's Bernoulli-Euler "
    "stator on k_s, modulus factor {}, omega_b^2 rho A = f E I (n k)^4 + k_s, K_dyn/K_static = 1 - (n Omega)^2 / "
    "omega_b^2. Strip: the FE free stator (plane {}, modulus factor {}, calibration `{}`) on a periodic cell of length "
    "lambda / n, {} cells of degree {} along it, square cells through the height; its branch nearest n Omega among the "
    "modes of the cell's fundamental harmonic (wave number n k), and the ratio of the top's receptances to a "
    "travelling unit pressure, static over dynamic, with its sign (negative: in antiphase, above a branch). "
    "Wall time {} s.\n\n",
    100 * d.value("flag_distance", 0.0), number(p.value("beam_modulus_factor", json()), "{:.4g}"),
    p.value("plane_condition", std::string("?")), number(p.value("strip_modulus_factor", json()), "{:.4g}"),
    p.value("modulus_calibration", std::string("none")), number(p.value("cells_per_wavelength", json()), "{:.0f}"),
    number(p.value("degree", json()), "{:.0f}"), number(d.value("wall_time_s", json()), "{:.1f}"));
  md += "| n | nk [1/m] | n f [kHz] | excitation weight | beam branch [kHz] | distance | beam K_dyn/K_static | "
        "strip branch [kHz] | distance | strip ratio | flag |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json &h : d.value("harmonics", json::array()))
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", number(h.value("n", json()), "{:.0f}"),
                      number(h.value("wavenumber_1_m", json()), "{:.1f}"), kilohertz(h.value("frequency_hz", json())),
                      number(h.value("excitation_weight", json()), "{:.4f}"), kilohertz(h.value("beam_branch_hz", json())),
                      percent(h.value("beam_distance", json())),
                      number(h.value("beam_dynamic_stiffness_ratio", json()), "{:.4f}"),
                      kilohertz(h.value("strip_branch_hz", json())), percent(h.value("strip_distance", json())),
                      number(h.value("strip_dynamic_stiffness_ratio", json()), "{:.4f}"), flag(h));
  const json flagged = d.value("flagged", json::array());
  std::string list;
  for (const json &n : flagged)
    list += (list.empty() ? "" : ", ") + n.dump();
  md += "\nFlagged harmonics: " + (list.empty() ? std::string("none") : list) + ".";
  if (d.contains("surface_waves") && d["surface_waves"].is_object())
  {
    const json  &w     = d["surface_waves"];
    const double limit = w.value("rayleigh_limit_distance", NAN);
    md += fmt::format(
      " Surface waves: every harmonic travels at v_w = lambda f = {} m/s; the strip's shear and Rayleigh speeds are {} "
      "and {} m/s, so for n k h_s >> 1 its branch is the Rayleigh wave and the distance tends to v_w / c_R - 1 = {}{}. "
      "A normal load moving at v_w meets a surface {} times as compliant as a static one (half-plane, steady; "
      "docs/x_damping.md §6.5).",
      number(w.value("wave_speed_m_s", json()), "{:.1f}"), number(w.value("strip_shear_wave_speed_m_s", json()), "{:.1f}"),
      number(w.value("strip_rayleigh_speed_m_s", json()), "{:.1f}"), percent(w.value("rayleigh_limit_distance", json())),
      std::abs(limit) <= d.value("flag_distance", 0.0) ? " (within the flag distance: the high harmonics are flagged by it)" : "",
      number(w.value("moving_load_compliance_factor", json()), "{:.2f}"));
  }
  md += thickness_effects_markdown(d);
  if (d.contains("harmonics_requested") && d["harmonics_requested"].is_number() &&
      d["harmonics_requested"].get<std::size_t>() > d.value("harmonics", json::array()).size())
    md += fmt::format(" Computed up to n = {} of the N = {} harmonics.", d["harmonics"].size(),
                      d["harmonics_requested"].get<std::size_t>());
  return md + "\n\n";
}
} // namespace usm::compare

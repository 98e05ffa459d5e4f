// The assumption audit (formulation §7) of a scene's run (harness_rooms.h): for each of the
// paper's assumptions, the relative effect of lifting it on the contact length, the resonance
// frequency, the stall force and the no-load speed, or why it is not measured. One function per
// assumption; each returns its items.
#include "harness_rooms.h"
#include <usm/compare/radial_variation.hpp>
#include <usm/compare/decomposition.hpp>
#include <usm/reduced/studies.hpp>
#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/independent_solves.hpp>
#endif

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace usm::compare::rooms
{
using nlohmann::json;
using support::num;

namespace
{
/// What every item is measured against: the reduced model at the scene's operating point.
struct AuditContext
{
  const SceneRunState &st;
  int                  n;      ///< the reduced model's harmonics
  ReducedPoint         base;   ///< the reduced model at the scene itself (with speed-force)
  double               f_beam; ///< the beam's free frequency (alpha = 0)
  const json          &f;      ///< the FE model's summary
};

/// One audit item: the effects of v against the base point (relative changes), d_freq the
/// relative change of the resonance frequency.
json effect(const AuditContext &a, const std::string &name, const std::string &how, const ReducedPoint &v, double d_freq,
            const std::string &note)
{
  return {{"assumption", name},
          {"test", how},
          {"contact_length", num(rel(v.alpha, a.base.alpha))},
          {"resonance_frequency", num(d_freq)},
          {"stall_force", num(rel(v.stall, a.base.stall))},
          {"no_load_speed", num(rel(v.no_load, a.base.no_load))},
          {"note", note}};
}

} // namespace

std::string thickness_effects_note(const json &fem_summary, const Scene &scene)
{
  // the contact surface: the FE top's first harmonic against the prescribed mid-plane one, beside
  // the first-order Poisson thinning 1 - nu (k h_s)^2 / 8 of a bent plane-stress strip
  const double top = support::optional_number(fem_summary, "/normal_contact/stator_top_amplitude_m"),
               mid = support::optional_number(fem_summary, "/normal_contact/stator_amplitude_m");
  const double kh = derive(scene).k * scene.motor.stator.height_m;
  const std::string surface =
    std::isfinite(top) && std::isfinite(mid) && mid > 0
      ? fmt::format("; contact surface: the FE stator top's first harmonic is {:.5f} of the mid-plane's (the beam: 1; "
                    "first-order Poisson thinning 1 - nu (k h_s)^2/8 = {:.5f})",
                    top / mid, 1 - scene.motor.stator.poisson_ratio * kh * kh / 8)
      : std::string();
  const std::string beams = "/modal/dispersion/harmonics/0/strip_material_beams/";
  const double      be = support::optional_number(fem_summary, beams + "bernoulli_euler_vs_strip"),
               ri = support::optional_number(fem_summary, beams + "rotary_inertia_vs_strip"),
               sh = support::optional_number(fem_summary, beams + "shear_vs_strip"),
               ti = support::optional_number(fem_summary, beams + "timoshenko_vs_strip");
  if (!(std::isfinite(be) && std::isfinite(ri) && std::isfinite(sh) && std::isfinite(ti)))
    return surface;
  return fmt::format("; frequency, one thickness effect at a time (beams of the strip's material at k): Bernoulli-Euler {:+.1f} %, "
                     "rotary inertia alone {:+.1f} %, shear alone {:+.1f} %, Timoshenko {:+.1f} % from the strip's branch",
                     100 * be, 100 * ri, 100 * sh, 100 * ti) +
         surface;
}

namespace
{
/// 1. Bernoulli-Euler beams, with the parts 1a-1c the decomposition's rows split it into.
json audit_item_beams(const AuditContext &a)
{
  const SceneRunState &st = a.st;
  ReducedPoint         v;
  v.alpha    = get(a.f, "/normal_contact/alpha");
  json items = json::array();
  const std::string frequency_cause = thickness_effects_note(a.f, st.scene);
  items.push_back(effect(
    a, "1. Bernoulli-Euler stator and rotor (k h_s = " + fmt::format("{:.2f}", derive(st.scene).k * st.scene.motor.stator.height_m) + ")",
    "FE 2D stator (same layer model) vs reduced beam; FE periodic-cell frequency vs beam", v,
    rel(get(a.f, "/modal/f_free_hz"), a.f_beam),
    std::isfinite(v.alpha)
      ? (st.decomposition_rows.empty()
           ? "confounded: this difference contains the dispersion mismatch of the modulus factor and the "
             "excitation's harmonics besides the kinematics; the causal decomposition (studies.decomposition) "
             "separates them"
           : "confounded: split into 1a-1c below from the decomposition's rows") +
          frequency_cause
      : "FE normal contact not run" + frequency_cause));
  for (const auto &part : assumption_1_parts(st.decomposition_rows))
    items.push_back(part);
  return items;
}

#ifdef USM_HAVE_FEM_PLANAR
/// Item 2's speed-force part: the decoupled curves of both layer models (elastic), and one
/// operating point with F_T fed back; fills v's stall and no-load speed, adds to the note.
void point_vs_continuum_speed_force(const AuditContext &a, Scene pt, Scene ct, ReducedPoint &v, std::string &note)
{
  const SceneRunState &st = a.st;
  // the whole curves with F_T not fed back (the paper's decoupling)
  pt.fem->tangential_coupling = ct.fem->tangential_coupling = false;
  const fem::SolveOptions o = st.fem_options();
  st.say("FE planar model: decoupled speed-force, point layer vs continuum layer (elastic)");
  // each pair of solves below is independent: at once where the program runs as one process
  fem::SpeedForceResult sa, sb;
  fem::run_independent_solves({[&](const fem::SolveOptions &x) { sa = fem::speed_force_study(pt, x, 2, 1.0); },
                               [&](const fem::SolveOptions &x) { sb = fem::speed_force_study(ct, x, 2, 1.0); }},
                              o);
  if (!(sa.converged && sb.converged && sa.drives_at_stall && sb.drives_at_stall))
  {
    note += "; decoupled speed-force did not converge: " + sa.failure + " " + sb.failure;
    return;
  }
  v.stall   = a.base.stall * (1 + rel(sa.stall_force_n, sb.stall_force_n));
  v.no_load = a.base.no_load * (1 + rel(sa.no_load_speed_m_s, sb.no_load_speed_m_s));
  note += fmt::format("; stick/slip, F_T not fed back: stall {:.3f} / {:.3f} N, no-load speed {:.4f} / {:.4f} m/s "
                      "(point / continuum)",
                      sa.stall_force_n, sb.stall_force_n, sa.no_load_speed_m_s, sb.no_load_speed_m_s);
  // one operating point with F_T fed back (the coupled continuum's whole curve costs
  // ~100 s at 64 cells, README): half the point layer's decoupled no-load speed
  const double v_op = 0.5 * sa.no_load_speed_m_s;
  for (Scene *sc : {&pt, &ct})
    sc->fem->tangential_coupling = true, sc->operating_point.rotor_speed_m_s = v_op;
  st.say(fmt::format("FE planar model: stick/slip with F_T fed back at v_r = {:.4f} m/s, point vs continuum layer", v_op));
  fem::NormalContactResult ca, cb;
  fem::run_independent_solves({[&](const fem::SolveOptions &x) { ca = fem::operating_point_study(pt, x); },
                               [&](const fem::SolveOptions &x) { cb = fem::operating_point_study(ct, x); }},
                              o);
  if (ca.converged && cb.converged)
    note += fmt::format("; F_T fed back, v_r = {:.4f} m/s: F_motor {:.3f} / {:.3f} N (point / continuum)", v_op,
                        ca.tangential.motor_force_n, cb.tangential.motor_force_n);
  else
    note += fmt::format("; F_T fed back, v_r = {:.4f} m/s: did not converge ({} / {})", v_op,
                        ca.converged ? "point converged" : ca.failure, cb.converged ? "continuum converged" : cb.failure);
}
#endif

/// 2. point foundation vs continuum layer (FE, both layer models elastic)
json audit_item_point_layer(const AuditContext &a)
{
  ReducedPoint v;
  std::string  note = "FE continuum-layer run not available";
#ifdef USM_HAVE_FEM_PLANAR
  const SceneRunState &st = a.st;
  if (st.scene.fem)
  {
    // both layer models elastic: the layer's geometry and Poisson effect alone
    Scene pt = st.scene, ct = st.scene;
    pt.motor.layer.loss_tangent = ct.motor.layer.loss_tangent = 0.0;
    pt.fem->layer_model = "foundation";
    ct.fem->layer_model = "continuum";
    try
    {
      fem::NormalContactResult ra, rb; // independent: at once where the program runs as one process
      fem::run_independent_solves({[&](const fem::SolveOptions &x) { ra = fem::normal_contact_study(pt, x); },
                                   [&](const fem::SolveOptions &x) { rb = fem::normal_contact_study(ct, x); }},
                                  st.fem_options());
      if (ra.converged && rb.converged)
      {
        v.alpha = a.base.alpha * (1 + rel(ra.alpha, rb.alpha));
        note = fmt::format("FE, elastic layer (tan delta = 0): alpha {:.4f} with the point layer, {:.4f} with the continuum",
                           ra.alpha, rb.alpha);
        if (st.scene.studies.speed_force)
          point_vs_continuum_speed_force(a, pt, ct, v, note);
      }
      else
        note = "FE solve did not converge: " + ra.failure + " " + rb.failure;
    }
    catch (const std::exception &e)
    {
      note = std::string("FE solve failed: ") + e.what();
    }
  }
#endif
  return json::array({effect(a, "2. point (decoupled) layer instead of a continuum", "FE with layer_model foundation vs continuum",
                             v, NAN, note)});
}

/// 3. massless layer: not measured (the steady problem with inertia is hyperbolic)
json audit_item_massless_layer(const AuditContext &a)
{
  const Scene &scene = a.st.scene;
  return json::array(
    {effect(a, "3. massless layer (T_c = 0)", "not measured: no model here carries layer inertia in contact", ReducedPoint{}, NAN,
            "with inertia |v_d| ~ 990 m/s exceeds the layer's shear wave speed (~" +
              fmt::format("{:.0f}", std::sqrt(derive(scene).shear_modulus_c / scene.motor.layer.density_kg_m3)) +
              " m/s): the steady problem is hyperbolic")});
}

/// 4. normal and tangential problems decoupled: the reduced model's coupled fixed point
json audit_item_decoupled(const AuditContext &a)
{
  const auto v = reduced_point(with(a.st.scene, [](Scene &s) { s.reduced->coupled = true; }), true, a.n);
  return json::array(
    {effect(a, "4. normal and tangential problems decoupled", "reduced, coupled fixed point vs decoupled", v, NAN,
            v.converged ? fmt::format("coupled zone at 3/4 no-load: [-{:.4f}, {:.4f}] mm against [-{:.4f}, {:.4f}] mm decoupled",
                                      v.b * 1e3, v.c * 1e3, a.base.b * 1e3, a.base.c * 1e3)
                        : v.error)});
}

/// 5. steady state: the stator's distance from resonance for the contact force's harmonics
json audit_item_higher_harmonics(const AuditContext &a)
{
  reduced::NormalContactModel m(a.st.scene, a.n);
  std::string                 d;
  for (int h = 2; h <= 5; ++h)
    d += fmt::format("{}n={}: {:.3f}", h > 2 ? ", " : "", h, m.stator_resonance_distance(h));
  return json::array({effect(a, "5. steady state, higher harmonics of the excitation neglected",
                             "dynamic/static stiffness of the stator for the contact-force harmonics (0 = resonance)",
                             ReducedPoint{}, NAN, "beam: " + d)});
}

/// 6. the layer relaxes before the next crest (eq. 41)
json audit_item_relaxation(const AuditContext &a)
{
  return json::array({effect(a, "6. layer relaxes before the next crest (eq. 41)",
                             "residual compression at re-entry, exp(-free time / tau)", ReducedPoint{}, NAN,
                             fmt::format("residual fraction {:.2e}", a.base.relaxation))});
}

/// 7. no radial variation across the contact strip: the FE axisymmetric mode's profile over the strip
json audit_item_radial_variation(const AuditContext &a)
{
  const double ratio = get(a.f, "/modal/radial_profile_ratio");
  json items = json::array({effect(a, "7. no radial variation across the contact strip",
                                   "FE axisymmetric mode: max/min |U_z| over [r_a - s, r_a]", ReducedPoint{}, NAN,
                                   std::isfinite(ratio) ? fmt::format("ratio {:.4f}", ratio) : "FE modal not run")});
  // measured on the contact values where the annular study ran (radial_variation.cpp)
  for (const auto &part : assumption_7_items(a.st.radial_variation))
    items.push_back(part);
  return items;
}

/// 8. normal state computed at v_r = 0: the reduced model re-solving it at each v_r
json audit_item_normal_at_rest(const AuditContext &a)
{
  const auto v = reduced_point(with(a.st.scene, [](Scene &s) { s.reduced->normal_at_rotor_speed = true; }), true, a.n);
  return json::array({effect(a, "8. normal state computed at v_r = 0", "reduced, normal problem re-solved at each v_r", v, NAN,
                             v.converged ? "" : v.error)});
}

/// 9. one friction coefficient: not measured
json audit_item_friction(const AuditContext &a)
{
  return json::array(
    {effect(a, "9. mu_stick = mu_slip", "not measured: the models have one friction coefficient", ReducedPoint{}, NAN, "")});
}

/// 10. modulus factor and cross sections: stator width = contact width in the reduced model
json audit_item_cross_sections(const AuditContext &a)
{
  const Scene &scene  = a.st.scene;
  auto         narrow = [](Scene &s) { s.motor.stator.width_m = s.motor.contact_width_m; };
  const auto   v      = reduced_point(with(scene, narrow), true, a.n);
  const double f1     = reduced::reference_state(scene, a.n).f_full_rigid_hz;
  const double f2     = reduced::reference_state(with(scene, narrow), a.n).f_full_rigid_hz;
  const double fe     = get(a.f, "/modal/modulus_factor_equivalent");
  return json::array(
    {effect(a, "10. modulus factor 0.3 and unstated cross sections",
            "reduced with stator width = contact width s instead of the annulus width; FE equivalent modulus factor", v,
            rel(f2, f1),
            fmt::format("f(alpha=1): {:.2f} kHz (width {:.1f} mm) vs {:.2f} kHz (width {:.1f} mm); FE equivalent modulus factor {}",
                        f1 * 1e-3, scene.motor.stator.width_m * 1e3, f2 * 1e-3, scene.motor.contact_width_m * 1e3,
                        std::isfinite(fe) ? fmt::format("{:.3f}", fe) : "n/a"))});
}

/// 11. rigid or flexible rotor switched, in the reduced model and in the FE (its own base state)
json audit_item_rotor(const AuditContext &a)
{
  const Scene &scene = a.st.scene;
  const json  &f     = a.f;
  json         items = json::array();
  const auto   v     = reduced_point(with(scene, [](Scene &s) { s.motor.rotor.rigid = !s.motor.rotor.rigid; }), true, a.n);
  items.push_back(effect(a, std::string("11. ") + (scene.motor.rotor.rigid ? "rigid rotor (flexible instead)" : "flexible rotor (rigid instead)"),
                         "reduced, rotor model switched", v, NAN, v.converged ? "" : v.error));
  // the same switch in the FE (2D rotor strip), effects relative to the FE's own base state
  ReducedPoint fv;
  std::string  note = "FE speed-force with the rotor switched not run";
  if (f.contains("speed_force") && f["speed_force"].contains("rotor_switched"))
  {
    const json &w = f["speed_force"]["rotor_switched"];
    if (w.value("converged", false))
    {
      fv.alpha   = a.base.alpha * (1 + rel(get(w, "/alpha"), get(w, "/base_alpha")));
      fv.stall   = a.base.stall * (1 + rel(get(w, "/stall_force_n"), get(f, "/speed_force/stall_force_n")));
      fv.no_load = a.base.no_load * (1 + rel(get(w, "/no_load_speed_m_s"), get(f, "/speed_force/no_load_speed_m_s")));
      note = fmt::format("FE at stall: alpha {:.4f} -> {:.4f}, rotor first-harmonic amplitude {:.3g} um -> {:.3g} um, "
                         "peak rotor-bottom surface speed {:.3f} m/s (beam arm (h_r/2 + h_c) at that amplitude: {:.3f}); "
                         "no-load speed {:.4f} -> {:.4f} m/s",
                         get(w, "/base_alpha"), get(w, "/alpha"), 1e6 * get(w, "/base_rotor_amplitude_m"),
                         1e6 * get(w, "/rotor_amplitude_m"),
                         get(w, "/rotor_surface_speed_peak_m_s"),
                         get(w, "/rotor_beam_surface_speed_peak_m_s"), get(f, "/speed_force/no_load_speed_m_s"),
                         get(w, "/no_load_speed_m_s"));
    }
    else
      note = "FE with the rotor switched failed: " + w.value("error", std::string());
  }
  items.push_back(effect(a, std::string("11. ") + (scene.motor.rotor.rigid ? "rigid rotor (flexible instead), FE" : "flexible rotor (rigid instead), FE"),
                         "FE, rotor model switched (2D rotor strip of height h_r, point layer)", fv, NAN, note));
  return items;
}
} // namespace

json audit(const SceneRunState &st)
{
  st.say("assumption audit (formulation 7)");
  const int          n = st.scene.reduced ? st.scene.reduced->harmonics : 16;
  const AuditContext a{st, n, reduced_point(st.scene, true, n), reduced::linearised_frequency_hz(st.scene, 0.0), st.fem};
  json               items = json::array();
  for (const auto &item : {audit_item_beams, audit_item_point_layer, audit_item_massless_layer, audit_item_decoupled,
                           audit_item_higher_harmonics, audit_item_relaxation, audit_item_radial_variation,
                           audit_item_normal_at_rest, audit_item_friction, audit_item_cross_sections, audit_item_rotor})
    for (const auto &x : item(a))
      items.push_back(x);
  return json{{"base", point_json(a.base)}, {"items", items}};
}
} // namespace usm::compare::rooms

#include <usm/compare/error_estimates.hpp>
#include <usm/compare/fem_convergence.hpp>
#include <usm/compare/decomposition.hpp>
#include <usm/compare/harness.hpp>
#include "harness_support.h"
#include <usm/reduced/studies.hpp>
#include <usm/results.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif
#ifdef USM_HAVE_FEM_ANNULAR
#include <usm/fem/annular.hpp>
#endif
#include <usm/compare/radial_variation.hpp>

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <functional>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::num;
using support::seconds_since;

namespace
{
/// A study's result in a model summary (NaN: the study was not run or did not converge; a key
/// missing from a section that is there throws, naming it)
double get(const json &j, const std::string &pointer) { return support::study_number(j, pointer); }

double rel(double a, double b) { return (std::isfinite(a) && std::isfinite(b) && b != 0) ? (a - b) / std::abs(b) : NAN; }

Scene with(const Scene &base, const std::function<void(Scene &)> &change)
{
  Scene s = base;
  change(s);
  return s;
}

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
/// discretisation error is "agrees within discretisation error" whatever its size.
json row(const std::string &quantity, const std::string &unit, double paper, Value reduced, Value fem,
         const std::string &note = "")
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
    r["combined_error_estimate"] = has_bar ? json(bar) : json(nullptr);
    r["verdict_fem_vs_reduced"]  = has_bar && std::abs(fem.v - reduced.v) <= bar ? std::string("agrees within discretisation error")
                                   : has_bar ? verdict(d_fem) + " (beyond the error bars)"
                                             : verdict(d_fem) + " (no error bar)";
  }
  else
    r["verdict_fem_vs_reduced"] = nullptr;
  return r;
}

struct ReducedPoint
{
  bool   converged = false;
  std::string error;
  double alpha = NAN, b = NAN, c = NAN, amplitude_peak = NAN, moment = NAN, condition = NAN;
  int    iterations = 0;
  double stall = NAN, no_load = NAN, relaxation = NAN;
  double time = 0;
};

/// Normal state (+ speed-force if asked) of the reduced model, with a conditioning estimate of
/// the Newton matrix at the solution (2-norm condition number of the scaled Jacobian).
ReducedPoint reduced_point(const Scene &scene, const bool speed_force, const int harmonics)
{
  ReducedPoint p;
  const auto   t0 = Clock::now();
  try
  {
    reduced::NormalContactModel   m(scene, harmonics);
    const reduced::NormalSolution s = m.solve();
    p.alpha = s.alpha(scene.motor.wavelength_m);
    p.b = s.b;
    p.c = s.c;
    p.moment = s.moment_amplitude;
    p.iterations = s.iterations;
    p.relaxation = m.relaxation_residual(s);
    if (!s.full_contact)
    {
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      m.residual(m.pack(s), s.moment_amplitude, 2 * M_PI * scene.operating_point.frequency_hz, r, &J, nullptr);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      const auto sv = svd.singularValues();
      p.condition = sv(0) / sv(sv.size() - 1);
      if (speed_force)
      {
        const reduced::SpeedForceCurve c = reduced::speed_force_curve(scene, harmonics, 5, 1.0);
        p.stall   = c.stall_force_n;
        p.no_load = c.no_load_speed_m_s;
        if (scene.reduced && scene.reduced->coupled && std::isfinite(p.no_load))
        {
          // the coupled contact zone depends on v_r: take it at 3/4 of the no-load speed
          const auto op = reduced::solve_operating_point(scene, harmonics, 0.75 * p.no_load, &s);
          p.alpha = op.normal.alpha(scene.motor.wavelength_m);
          p.b     = op.normal.b;
          p.c     = op.normal.c;
        }
      }
    }
    p.converged = true;
  }
  catch (const std::exception &e)
  {
    p.error = e.what();
  }
  p.time = seconds_since(t0);
  return p;
}

json point_json(const ReducedPoint &p)
{
  return json{{"converged", p.converged}, {"error", p.error},        {"alpha", num(p.alpha)},
              {"b_m", num(p.b)},          {"c_m", num(p.c)},         {"newton_iterations", p.iterations},
              {"condition_number", num(p.condition)}, {"stall_force_n", num(p.stall)},
              {"no_load_speed_m_s", num(p.no_load)},  {"wall_time_s", p.time}};
}

#ifdef USM_HAVE_FEM_PLANAR
/// The FE normal contact as usm-fem writes it (fem::normal_contact_json: one formatting, one name
/// per quantity), with converged and failure; a value that was not computed is absent (null), never
/// a zero that looks like a result.
json fem_normal_json(const Scene &scene, const fem::NormalContactResult &r)
{
  json j = fem::normal_contact_json(scene, r);
  if (!r.converged)
    for (auto &[key, v] : j.items())
      if (key != "iterations" && key != "residual_history" && key != "n_dofs" && key != "n_cells" && key != "settings" &&
          key.find("time_s") == std::string::npos)
        v = nullptr;
  j["converged"] = r.converged;
  j["failure"]   = r.failure;
  return j;
}
#endif

class SceneRun
{
public:
  SceneRun(const Scene &scene, const Options &o) : scene_(scene), fem_scene_(scene), o_(o) {}

  json run()
  {
    const auto t0 = Clock::now();
    json out{{"scene", scene_.name}, {"source", scene_.source_file}, {"inputs", json::parse(scene_.resolved_json)}};
    json models = json::object();
    if (scene_.reduced)
    {
      say("reduced model: all studies of the scene");
      reduced_ = reduced::run_reduced_studies(scene_, o_.out_dir + "/reduced", o_.show_progress);
      reduced_["inputs"] = out["inputs"];
      write_json(o_.out_dir + "/reduced/summary.json", reduced_);
      models["reduced"] = reduced_;
    }
    if (scene_.fem)
    {
#ifdef USM_HAVE_FEM_MODAL
      // models.fem.modulus_calibration = free_frequency: every FE study runs with the calibrated
      // factor (as in usm-fem); the modal study reports the calibration itself
      if (scene_.fem->modulus_calibration == "free_frequency")
      {
        say("FE: calibrating the stator modulus factor to the beam's free frequency");
        fem::ModulusCalibration c;
        fem_scene_ = fem::with_calibrated_modulus(scene_, fem::beam_free_frequency_hz(scene_), &c);
        fem_scene_.fem->modulus_calibration = "none";
        calibration_ = {{"calibrated_modulus_factor", c.factor}, {"scene_modulus_factor", scene_.motor.stator.modulus_factor},
                        {"target_hz", c.target_hz}, {"achieved_hz", c.achieved_hz}};
      }
#endif
      fem_ = run_fem();
      if (!calibration_.is_null())
        fem_["modulus_calibration"] = calibration_;
    }
    if (scene_.studies.error_estimates)
    {
      // error bars of every compared value (issue 11): written beside the values as
      // "<key>_error_estimate", the families in error_estimates
      json est;
      if (scene_.reduced && !reduced_.is_null())
      {
        say("error estimates: reduced model, N, 2N, 4N");
        est["reduced"] = reduced_error_estimates(scene_, reduced_, [&](const std::string &m) { say(m); });
        attach_error_estimates(reduced_, est["reduced"]);
        models["reduced"] = reduced_;
      }
      if (scene_.fem && !fem_.is_null())
      {
        say("error estimates: FE, the scene's mesh coarsened and refined by 2 in every direction");
        try
        {
          est["fem"] = fem_error_estimates(fem_scene_, fem_, [&](const std::string &m) { say(m); }
#ifdef USM_HAVE_FEM_PLANAR
                                           ,
                                           fem_options()
#endif
          );
          attach_error_estimates(fem_, est["fem"]);
        }
        catch (const std::exception &e)
        {
          est["fem"] = {{"error", e.what()}};
        }
      }
      out["error_estimates"] = est;
    }
    if (scene_.fem)
    {
      // contracts.md: `dispersion: [{harmonic, dynamic_over_static_stiffness,
      // nearest_branch_distance}]` per model, from the modal study's diagnostics (beam: the
      // reduced model's stator; strip: the FE's)
      const json::json_pointer h("/modal/dispersion/harmonics");
      if (fem_.contains(h))
      {
        json beam = json::array(), strip = json::array();
        for (const auto &x : fem_[h])
        {
          beam.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("beam_dynamic_stiffness_ratio", json(nullptr))},
                          {"nearest_branch_distance", x.value("beam_distance", json(nullptr))}});
          strip.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("strip_dynamic_stiffness_ratio", json(nullptr))},
                           {"nearest_branch_distance", x.value("strip_distance", json(nullptr))}});
        }
        fem_["dispersion"] = strip;
        if (models.contains("reduced"))
          models["reduced"]["dispersion"] = beam;
      }
      models["fem"] = fem_;
    }
    out["models"] = models;
    out["comparison"] = comparison_rows();
    if (scene_.studies.annular) // the annular model and assumption 7 measured (radial_variation.cpp)
      run_annular(out);
    if (scene_.studies.decomposition) // FE rows only where this build has the FE models (decomposition.cpp)
    {
      // contracts.md: `decomposition` is the array of rows; the study's other facts beside it.
      // Before the audit: its assumption 1 is split by these rows.
      json d                   = run_decomposition(scene_, [this](const std::string &m) { say(m); });
      out["decomposition"]     = d["rows"];
      decomposition_rows_      = d["rows"];
      d.erase("rows");
      out["decomposition_study"] = d;
    }
    if (scene_.studies.assumption_audit)
      out["assumption_audit"] = audit();
    if (scene_.studies.fem_convergence)
      out["convergence_and_cost"] = convergence_and_cost();
    if (scene_.studies.stability)
      out["stability"] = stability();
    out["wall_time_s"] = seconds_since(t0);
    out["peak_memory_mib"] = usm::peak_memory_mib();
    bool ok = true;
    for (auto &[name, m] : models.items())
      ok = ok && m.value("converged", false);
    out["converged"] = ok;
    return out;
  }

private:
  void run_annular(json &out)
  {
#ifdef USM_HAVE_FEM_ANNULAR
    say("annular model (stator annulus by circumferential harmonics)");
    try
    {
      json a = fem::run_annular_study(scene_, o_.out_dir + "/fem_annular", o_.show_progress);
      a["converged"] = true;
      out["models"]["fem"]["annular"] = a;
      annular_ = a;
    }
    catch (const std::exception &e)
    {
      out["models"]["fem"]["annular"] = {{"converged", false}, {"failure", e.what()}};
      return;
    }
    out["radial_variation"] = run_radial_variation(scene_, annular_, [this](const std::string &m) { say(m); });
    radial_variation_       = out["radial_variation"];
#else
    out["not_run"].push_back("annular: usm-compare was built without fem/annular");
#endif
  }

#ifdef USM_HAVE_FEM_PLANAR
  /// The settings of the harness's FE solves: the program's (communicator, solver settings), quiet
  fem::SolveOptions fem_options() const
  {
    fem::SolveOptions o = o_.fem;
    o.verbose           = false;
    o.vtu_file.clear();
    return o;
  }
#endif

  void say(const std::string &m) const
  {
    if (o_.show_progress)
      progress(fmt::format("compare [{}]: {}", scene_.name, m));
  }

  json run_fem()
  {
    json f{{"model", "fem"}, {"converged", true}};
#ifdef USM_HAVE_FEM_PLANAR
    f["solver_settings"] = fem::solver_settings_json(o_.fem.solver); // the constants the FE results were computed with
#endif
    std::filesystem::create_directories(o_.out_dir + "/fem");
    if (fem_scene_.studies.normal_contact)
    {
#ifdef USM_HAVE_FEM_PLANAR
      say("FE planar model: normal contact");
      fem::SolveOptions o = fem_options();
      o.vtu_file          = o_.out_dir + "/fem/normal_contact.vtu";
      const auto r        = fem::normal_contact_study(fem_scene_, o);
      f["normal_contact"] = fem_normal_json(fem_scene_, r);
      f["converged"] = r.converged;
      if (r.converged)
      {
        Table t({"x_m", "normal_force_n_m", "compression_m", "stator_top_m"});
        for (const auto &s : r.samples)
          t.add({s[0], s[1], s[2], s[3]});
        write_csv(o_.out_dir + "/fem/normal_force.csv", t);
        fem_samples_ = t;
      }
#else
      f["normal_contact"] = {{"converged", false}, {"error", "this build has no FE planar model"}};
#endif
    }
    if (fem_scene_.studies.modal)
    {
#ifdef USM_HAVE_FEM_MODAL
      say("FE modal analyses (periodic cell, axisymmetric)");
      try
      {
        f["modal"] = fem::run_modal_study(scene_, o_.out_dir + "/fem_modal", o_.show_progress, o_.fem.communicator);
      }
      catch (const std::exception &e)
      {
        f["modal"] = {{"converged", false}, {"error", e.what()}};
        f["converged"] = false;
      }
#else
      f["modal"] = {{"converged", false}, {"error", "this build has no FE modal model"}};
#endif
    }
    if (fem_scene_.studies.reference_state)
    {
#ifdef USM_HAVE_FEM_PLANAR
      // App. B reference state (one definition for every model): rigid rotor, elastic layer, f_ref
      say("FE planar model: reference state (App. B)");
      const auto r = fem::reference_state_study(fem_scene_, fem_options());
      f["reference_state"] = {{"converged", r.converged}, {"c_star_m", num(r.converged ? r.c_m : NAN)},
                              {"b_m", num(r.converged ? r.b_m : NAN)},
                              {"w_s_at_c_star_m", num(r.converged ? r.w_s_at_c_m : NAN)}};
#endif
    }
    if (fem_scene_.studies.speed_force)
    {
#ifdef USM_HAVE_FEM_PLANAR
      // stick/slip on the interface nodes, F_T fed back to the stator; continuation in v_r
      say(fmt::format("FE planar model: speed-force curve ({} points, stick/slip)", fem_scene_.fem->speed_force_points));
      const fem::SolveOptions o  = fem_options();
      const auto              sf = fem::speed_force_study(fem_scene_, o);
      json s{{"converged", sf.converged}, {"solves", sf.solves}, {"wall_time_s", sf.wall_time_s},
             {"tangential_coupling", fem_scene_.fem->tangential_coupling}};
      if (sf.converged)
      {
        s["stall_force_n"]     = sf.stall_force_n;
        s["no_load_speed_m_s"] = num(sf.drives_at_stall ? sf.no_load_speed_m_s : NAN);
        s["drives_at_stall"]   = sf.drives_at_stall;
        json pts               = json::array();
        for (const auto &p : sf.points)
        {
          pts.push_back({{"rotor_speed_m_s", p.tangential.rotor_speed_m_s}, {"motor_force_n", p.tangential.motor_force_n}});
          fem_speed_force_.add({p.tangential.rotor_speed_m_s, p.tangential.motor_force_n, double(p.tangential.subzones.size())});
        }
        s["points"] = pts;
        if (sf.drives_at_stall)
          s["no_load_subzones"] = sf.no_load.tangential.subzones.size();
        s["stator_surface_speed_peak_m_s"] = sf.points.front().tangential.stator_surface_speed_peak_m_s;
        s["beam_surface_speed_peak_m_s"]   = sf.points.front().tangential.beam_surface_speed_peak_m_s;
        write_csv(o_.out_dir + "/fem/speed_force.csv", fem_speed_force_);
        // the paper's decoupling (F_T not fed back to the stator), measured by the FE itself
        if (fem_scene_.studies.coupling)
        {
          Scene dec = fem_scene_;
          dec.fem->tangential_coupling = false;
          const auto d = fem::speed_force_study(dec, o, 2, 1.0);
          s["decoupled"] = {{"converged", d.converged}, {"stall_force_n", num(d.converged ? d.stall_force_n : NAN)},
                            {"no_load_speed_m_s", num(d.converged && d.drives_at_stall ? d.no_load_speed_m_s : NAN)}};
        }
        // the rotor model switched (rigid <-> flexible strip), measured by the FE itself (assumption 11)
        {
          Scene sw             = fem_scene_;
          sw.motor.rotor.rigid = !sw.motor.rotor.rigid;
          say(fmt::format("FE planar model: stall and no-load speed with a {} rotor", sw.motor.rotor.rigid ? "rigid" : "flexible"));
          json w{{"rigid", sw.motor.rotor.rigid}};
          try
          {
            const auto d    = fem::speed_force_study(sw, o, 2, 1.0);
            w["converged"] = d.converged;
            if (d.converged)
            {
              const auto &st           = d.points.front(); // v_r = 0
              w["stall_force_n"]       = d.stall_force_n;
              w["no_load_speed_m_s"]   = num(d.drives_at_stall ? d.no_load_speed_m_s : NAN);
              w["alpha"]               = st.alpha;
              w["rotor_amplitude_m"]   = st.rotor_amplitude_m;
              w["base_alpha"]          = sf.points.front().alpha;
              w["base_rotor_amplitude_m"] = sf.points.front().rotor_amplitude_m;
              w["rotor_surface_speed_peak_m_s"]      = st.tangential.rotor_surface_speed_peak_m_s;
              w["rotor_beam_surface_speed_peak_m_s"] = st.tangential.rotor_beam_surface_speed_peak_m_s;
            }
            else
              w["error"] = d.failure;
          }
          catch (const std::exception &e)
          {
            w["converged"] = false;
            w["error"]     = e.what();
          }
          s["rotor_switched"] = w;
        }
      }
      else
      {
        s["error"]     = sf.failure;
        f["converged"] = false;
      }
      f["speed_force"] = s;
#endif
    }
    if (fem_scene_.studies.resonance)
    {
#ifdef USM_HAVE_FEM_PLANAR
      say("FE planar model: resonance at fixed M^ by pseudo-arclength");
      const auto rr = fem::resonance_study(fem_scene_, fem_options());
      json s{{"converged", rr.converged}, {"steps", rr.steps}, {"wall_time_s", rr.wall_time_s},
             {"cells_per_wavelength", rr.cells_per_wavelength}, {"frequency_min_hz", rr.frequency_min_hz},
             {"frequency_max_hz", rr.frequency_max_hz}};
      if (rr.converged)
      {
        s["sweep_up_jump_hz"]   = num(rr.sweep_up_jump_hz);
        s["sweep_down_jump_hz"] = num(rr.sweep_down_jump_hz);
        s["moment_amplitude_n"] = rr.moment_amplitude_n;
        json folds = json::array(), traces = json::array();
        for (const auto &x : rr.folds)
          folds.push_back({{"frequency_hz", x[0]}, {"stator_amplitude_m", x[1]}});
        s["folds"] = folds;
        for (const auto &t : rr.traces)
        {
          traces.push_back({{"name", t.name}, {"ended", t.end}, {"points", t.points.size()}});
          fem_resonance_.emplace_back(Table({"frequency_hz", "stator_amplitude_m", "alpha"}));
          for (const auto &p : t.points)
            fem_resonance_.back().add({p[0], p[1], p[2]});
        }
        s["traces"] = traces;
        std::size_t i = 0;
        for (const auto &t : fem_resonance_)
          write_csv(o_.out_dir + fmt::format("/fem/resonance_trace{}.csv", i++), t);
      }
      else
      {
        s["error"]     = rr.failure;
        f["converged"] = false;
      }
      f["resonance"] = s;
#endif
    }
    return f;
  }

  static std::string trace_ends(const json &traces)
  {
    std::string s;
    for (const auto &t : traces)
      s += (s.empty() ? "" : "; ") + t.value("name", std::string()) + ": " + t.value("ended", std::string());
    return s;
  }

  json comparison_rows()
  {
    json rows = json::array();
    const json &r = reduced_;
    const json &f = fem_;
    const double lambda = scene_.motor.wavelength_m;
    rows.push_back(row("c* (App. B reference state)", "mm", 3.25, value(r, "/reference_state/c_star_m", 1e3),
                       value(f, "/reference_state/c_star_m", 1e3), "rigid rotor, d = 0, 2 um"));
    rows.push_back(row("w_s(c*)", "um", 1.75, value(r, "/reference_state/w_s_at_c_star_m", 1e6),
                       value(f, "/reference_state/w_s_at_c_star_m", 1e6), "FE: stator mid-plane, as the beam's neutral axis"));
    rows.push_back(row("[v_r] by eq. (B1)", "m/s", 0.47, value(r, "/reference_state/v_r_ref_m_s"), NAN));
    rows.push_back(row("pure-stick no-load speed (derived)", "m/s", 0.47, value(r, "/reference_state/v_r_pure_stick_m_s"), NAN,
                       "eq. (B1) re-derived: h_s v_w |w_s'(c)| / (2c)"));
    rows.push_back(row("stall force (reference state)", "N", 0.1 * scene_.motor.axial_force_n,
                       value(r, "/reference_state/stall_force_n"), NAN));
    rows.push_back(row("f(alpha = 0), free stator", "kHz", 42.0, value(r, "/reference_state/f_free_hz", 1e-3),
                       value(f, "/modal/f_free_hz", 1e-3), "reduced: beam; FE: periodic cell, 2D continuum"));
    rows.push_back(row("f(alpha = 1), full contact, rigid rotor", "kHz", 48.0,
                       value(r, "/reference_state/f_full_contact_rigid_hz", 1e-3), value(f, "/modal/f_full_contact_hz", 1e-3)));
    rows.push_back(row("f(alpha = 1), full contact, flexible rotor", "kHz", 48.0,
                       value(r, "/reference_state/f_full_contact_flexible_hz/0", 1e-3),
                       value(f, "/modal/f_full_contact_flexible_hz", 1e-3)));
    rows.push_back(row("f axisymmetric stator, n = n_w", "kHz", 42.0, NAN, value(f, "/modal/f_axisymmetric_hz", 1e-3),
                       "real radii, clamped at r_i"));
    rows.push_back(row("contact fraction alpha (operating point)", "-", NAN, value(r, "/normal_contact/alpha"),
                       value(f, "/normal_contact/alpha")));
    rows.push_back(row("contact end b", "mm", NAN, value(r, "/normal_contact/b_m", 1e3), value(f, "/normal_contact/b_m", 1e3)));
    rows.push_back(row("contact begin c", "mm", NAN, value(r, "/normal_contact/c_m", 1e3), value(f, "/normal_contact/c_m", 1e3)));
    rows.push_back(row("stator peak deflection / first-harmonic amplitude", "-", NAN,
                       get(r, "/normal_contact/stator_peak_m") / get(r, "/normal_contact/stator_amplitude_m"),
                       value(f, "/normal_contact/stator_peak_m", 1.0 / get(f, "/normal_contact/stator_amplitude_m")),
                       "higher harmonics of the stator shape (contact-force harmonics near a dispersion branch)"));
    rows.push_back(row("moment amplitude for the target amplitude", "N m", NAN, value(r, "/normal_contact/moment_amplitude_n"),
                       value(f, "/normal_contact/moment_amplitude_n"), "distance from the stator resonance"));
    rows.push_back(row("stall force (operating point)", "N", 0.1 * scene_.motor.axial_force_n, value(r, "/speed_force/stall_force_n"),
                       value(f, "/speed_force/stall_force_n"), "FE: stick/slip with F_T fed back to the stator"));
    rows.push_back(row("no-load speed (operating point)", "m/s", -0.47, value(r, "/speed_force/no_load_speed_m_s"),
                       value(f, "/speed_force/no_load_speed_m_s"),
                       "paper: v_r/[v_r] ~ -1 at no load; FE: 2D stator surface speed"));
    rows.push_back(row("peak stator surface speed", "m/s", NAN, value(f, "/speed_force/beam_surface_speed_peak_m_s"),
                       value(f, "/speed_force/stator_surface_speed_peak_m_s"),
                       "reduced column: beam (h_s/2) v_w k^2 w^ at the FE's amplitude; FE: -v_w du_x/dx on the 2D stator top"));
    rows.push_back(row("no-load speed, F_T not fed back (paper's decoupling)", "m/s", NAN, NAN,
                       scene_.studies.coupling ? value(f, "/speed_force/decoupled/no_load_speed_m_s") : Value{},
                       "FE with tangential_coupling = false"));
    rows.push_back(row("sweep-down jump frequency", "kHz", 42.0, value(r, "/resonance/sweep_down_jump_hz", 1e-3),
                       value(f, "/resonance/sweep_down_jump_hz", 1e-3),
                       (r.contains("resonance") ? "reduced branch end: " + r["resonance"].value("sweep_down_end", std::string()) : std::string()) +
                         (f.contains("resonance") && f["resonance"].contains("traces")
                            ? "; FE traces end: " + trace_ends(f["resonance"]["traces"]) + " (FE range from models.fem)"
                            : std::string())));
    rows.push_back(row("sweep-up jump frequency", "kHz", NAN, value(r, "/resonance/sweep_up_jump_hz", 1e-3),
                       value(f, "/resonance/sweep_up_jump_hz", 1e-3),
                       r.contains("resonance") ? "reduced branch end: " + r["resonance"].value("sweep_up_end", std::string()) : ""));
    // drop rows that no model filled
    json kept = json::array();
    for (const auto &x : rows)
      if (!x["reduced"].is_null() || !x["fem"].is_null())
        kept.push_back(x);
    // F_N overlay
    if (scene_.reduced && !fem_samples_.rows.empty())
    {
      reduced::NormalContactModel   m(scene_, scene_.reduced->harmonics);
      const reduced::NormalSolution s = m.solve();
      Table t({"x_m", "normal_force_n_m"});
      for (int i = 0; i <= 800; ++i)
      {
        const double x = lambda * (i / 800.0 - 0.5);
        t.add({x, m.normal_force(s, x)});
      }
      const double ps = derive(scene_).pressure_scale;
      write_plot(o_.out_dir + "/normal_force_overlay.png",
                 {"Normal contact force: reduced vs FE", "x / lambda", "F_N / [p]",
                  {{&t, "x_m", "normal_force_n_m", "reduced (beam + point layer)", 1 / lambda, 1 / ps},
                   {&fem_samples_, "x_m", "normal_force_n_m", "FE (2D stator)", 1 / lambda, 1 / ps}},
                  ""});
    }
    if (!fem_resonance_.empty())
    {
      Table red({"frequency_hz", "stator_amplitude_m"});
      if (r.contains("resonance") && r["resonance"].contains("points"))
        for (const auto &p : r["resonance"]["points"])
          red.add({p["frequency_hz"].get<double>(), p["stator_amplitude_m"].get<double>()});
      Plot pl{"Resonance at fixed M^: reduced vs FE", "f [kHz]", "first-harmonic stator amplitude [um]", {},
              fmt::format("set yrange [0:{:g}]", 5e6 * scene_.operating_point.stator_amplitude_m.value_or(2e-6))};
      if (!red.rows.empty())
        pl.curves.push_back({&red, "frequency_hz", "stator_amplitude_m", "reduced (all traces)", 1e-3, 1e6, "points"});
      const char *names[] = {"FE, from the operating point (down)", "FE, from the operating point (up)",
                             "FE, sweep up from f_min", "FE, sweep down from f_max"};
      for (std::size_t i = 0; i < fem_resonance_.size() && i < 4; ++i)
        pl.curves.push_back({&fem_resonance_[i], "frequency_hz", "stator_amplitude_m", names[i], 1e-3, 1e6});
      write_plot(o_.out_dir + "/resonance_overlay.png", pl);
    }
    if (!fem_speed_force_.rows.empty() && r.contains("speed_force") && r["speed_force"].contains("points"))
    {
      Table red({"rotor_speed_m_s", "motor_force_n"}); // the reduced model's curve of this run
      for (const auto &p : r["speed_force"]["points"])
        red.add({p["rotor_speed_m_s"].get<double>(), p["motor_force_n"].get<double>()});
      write_plot(o_.out_dir + "/speed_force_overlay.png",
                 {"Speed-force curve: reduced vs FE", "rotor speed v_r [m/s]", "motor force [N]",
                  {{&red, "rotor_speed_m_s", "motor_force_n", "reduced (beam, decoupled)"},
                   {&fem_speed_force_, "rotor_speed_m_s", "motor_force_n", "FE (2D stator, F_T fed back)", 1.0, 1.0,
                    "linespoints"}},
                  ""});
    }
    return kept;
  }

  json audit()
  {
    say("assumption audit (formulation 7)");
    const int   n = scene_.reduced ? scene_.reduced->harmonics : 16;
    const auto  base = reduced_point(scene_, true, n);
    json        items = json::array();
    const double f_beam = reduced::linearised_frequency_hz(scene_, 0.0);
    auto effect = [&](const std::string &name, const std::string &how, const ReducedPoint &v, double d_freq,
                      const std::string &note) {
      items.push_back({{"assumption", name},
                       {"test", how},
                       {"contact_length", num(rel(v.alpha, base.alpha))},
                       {"resonance_frequency", num(d_freq)},
                       {"stall_force", num(rel(v.stall, base.stall))},
                       {"no_load_speed", num(rel(v.no_load, base.no_load))},
                       {"note", note}});
    };
    const json f = fem_;
    // 1. Bernoulli-Euler beams
    {
      ReducedPoint v;
      v.alpha = get(f, "/normal_contact/alpha");
      effect("1. Bernoulli-Euler stator and rotor (k h_s = " + fmt::format("{:.2f}", derive(scene_).k * scene_.motor.stator.height_m) + ")",
             "FE 2D stator (same layer model) vs reduced beam; FE periodic-cell frequency vs beam", v,
             rel(get(f, "/modal/f_free_hz"), f_beam),
             std::isfinite(v.alpha)
               ? (decomposition_rows_.empty()
                    ? "confounded: this difference contains the dispersion mismatch of the modulus factor and the "
                      "excitation's harmonics besides the kinematics; the causal decomposition (studies.decomposition) "
                      "separates them"
                    : "confounded: split into 1a-1c below from the decomposition's rows")
               : "FE normal contact not run");
    }
    for (const auto &part : assumption_1_parts(decomposition_rows_))
      items.push_back(part);
    // 2. point foundation vs continuum layer
    {
      ReducedPoint v;
      std::string  note = "FE continuum-layer run not available";
#ifdef USM_HAVE_FEM_PLANAR
      if (scene_.fem)
      {
        // both layer models elastic: the layer's geometry and Poisson effect alone
        Scene pt = scene_, ct = scene_;
        pt.motor.layer.loss_tangent = ct.motor.layer.loss_tangent = 0.0;
        pt.fem->layer_model = "foundation";
        ct.fem->layer_model = "continuum";
        try
        {
          const auto a = fem::normal_contact_study(pt, fem_options()), b = fem::normal_contact_study(ct, fem_options());
          if (a.converged && b.converged)
          {
            v.alpha = base.alpha * (1 + rel(a.alpha, b.alpha));
            note = fmt::format("FE, elastic layer (tan delta = 0): alpha {:.4f} with the point layer, {:.4f} with the continuum",
                               a.alpha, b.alpha);
            if (scene_.studies.speed_force)
            { // the whole curves with F_T not fed back (the paper's decoupling)
              pt.fem->tangential_coupling = ct.fem->tangential_coupling = false;
              const fem::SolveOptions o = fem_options();
              say("FE planar model: decoupled speed-force, point layer vs continuum layer (elastic)");
              const auto sa = fem::speed_force_study(pt, o, 2, 1.0), sb = fem::speed_force_study(ct, o, 2, 1.0);
              if (sa.converged && sb.converged && sa.drives_at_stall && sb.drives_at_stall)
              {
                v.stall   = base.stall * (1 + rel(sa.stall_force_n, sb.stall_force_n));
                v.no_load = base.no_load * (1 + rel(sa.no_load_speed_m_s, sb.no_load_speed_m_s));
                note += fmt::format("; stick/slip, F_T not fed back: stall {:.3f} / {:.3f} N, no-load speed {:.4f} / {:.4f} m/s "
                                    "(point / continuum)",
                                    sa.stall_force_n, sb.stall_force_n, sa.no_load_speed_m_s, sb.no_load_speed_m_s);
                // one operating point with F_T fed back (the coupled continuum's whole curve costs
                // ~100 s at 64 cells, README): half the point layer's decoupled no-load speed
                const double v_op = 0.5 * sa.no_load_speed_m_s;
                for (Scene *sc : {&pt, &ct})
                  sc->fem->tangential_coupling = true, sc->operating_point.rotor_speed_m_s = v_op;
                say(fmt::format("FE planar model: stick/slip with F_T fed back at v_r = {:.4f} m/s, point vs continuum layer", v_op));
                const auto ca = fem::operating_point_study(pt, o), cb = fem::operating_point_study(ct, o);
                if (ca.converged && cb.converged)
                  note += fmt::format("; F_T fed back, v_r = {:.4f} m/s: F_motor {:.3f} / {:.3f} N (point / continuum)", v_op,
                                      ca.tangential.motor_force_n, cb.tangential.motor_force_n);
                else
                  note += fmt::format("; F_T fed back, v_r = {:.4f} m/s: did not converge ({} / {})", v_op,
                                      ca.converged ? "point converged" : ca.failure, cb.converged ? "continuum converged" : cb.failure);
              }
              else
                note += "; decoupled speed-force did not converge: " + sa.failure + " " + sb.failure;
            }
          }
          else
            note = "FE solve did not converge: " + a.failure + " " + b.failure;
        }
        catch (const std::exception &e)
        {
          note = std::string("FE solve failed: ") + e.what();
        }
      }
#endif
      effect("2. point (decoupled) layer instead of a continuum", "FE with layer_model foundation vs continuum", v, NAN, note);
    }
    effect("3. massless layer (T_c = 0)", "not measured: no model here carries layer inertia in contact", ReducedPoint{}, NAN,
           "with inertia |v_d| ~ 990 m/s exceeds the layer's shear wave speed (~" +
             fmt::format("{:.0f}", std::sqrt(derive(scene_).shear_modulus_c / scene_.motor.layer.density_kg_m3)) +
             " m/s): the steady problem is hyperbolic");
    {
      const auto v = reduced_point(with(scene_, [](Scene &s) { s.reduced->coupled = true; }), true, n);
      effect("4. normal and tangential problems decoupled", "reduced, coupled fixed point vs decoupled", v, NAN,
             v.converged ? fmt::format("coupled zone at 3/4 no-load: [-{:.4f}, {:.4f}] mm against [-{:.4f}, {:.4f}] mm decoupled",
                                       v.b * 1e3, v.c * 1e3, base.b * 1e3, base.c * 1e3)
                         : v.error);
    }
    {
      reduced::NormalContactModel m(scene_, n);
      std::string d;
      for (int h = 2; h <= 5; ++h)
        d += fmt::format("{}n={}: {:.3f}", h > 2 ? ", " : "", h, m.stator_resonance_distance(h));
      effect("5. steady state, higher harmonics of the excitation neglected",
             "dynamic/static stiffness of the stator for the contact-force harmonics (0 = resonance)", ReducedPoint{}, NAN,
             "beam: " + d);
    }
    effect("6. layer relaxes before the next crest (eq. 41)", "residual compression at re-entry, exp(-free time / tau)",
           ReducedPoint{}, NAN, fmt::format("residual fraction {:.2e}", base.relaxation));
    effect("7. no radial variation across the contact strip", "FE axisymmetric mode: max/min |U_z| over [r_a - s, r_a]",
           ReducedPoint{}, NAN,
           std::isfinite(get(f, "/modal/radial_profile_ratio")) ? fmt::format("ratio {:.4f}", get(f, "/modal/radial_profile_ratio"))
                                                                : "FE modal not run");
    for (const auto &part : assumption_7_items(radial_variation_)) // measured on contact values when the annular study ran
      items.push_back(part);
    {
      const auto v = reduced_point(with(scene_, [](Scene &s) { s.reduced->normal_at_rotor_speed = true; }), true, n);
      effect("8. normal state computed at v_r = 0", "reduced, normal problem re-solved at each v_r", v, NAN, v.converged ? "" : v.error);
    }
    effect("9. mu_stick = mu_slip", "not measured: the models have one friction coefficient", ReducedPoint{}, NAN, "");
    {
      const auto v = reduced_point(with(scene_, [](Scene &s) { s.motor.stator.width_m = s.motor.contact_width_m; }), true, n);
      const double f1 = reduced::reference_state(scene_, n).f_full_rigid_hz;
      const double f2 = reduced::reference_state(with(scene_, [](Scene &s) { s.motor.stator.width_m = s.motor.contact_width_m; }), n).f_full_rigid_hz;
      effect("10. modulus factor 0.3 and unstated cross sections",
             "reduced with stator width = contact width s instead of the annulus width; FE equivalent modulus factor", v,
             rel(f2, f1),
             fmt::format("f(alpha=1): {:.2f} kHz (width {:.1f} mm) vs {:.2f} kHz (width {:.1f} mm); FE equivalent modulus factor {}",
                         f1 * 1e-3, scene_.motor.stator.width_m * 1e3, f2 * 1e-3, scene_.motor.contact_width_m * 1e3,
                         std::isfinite(get(f, "/modal/modulus_factor_equivalent")) ? fmt::format("{:.3f}", get(f, "/modal/modulus_factor_equivalent")) : "n/a"));
    }
    {
      const auto v = reduced_point(with(scene_, [](Scene &s) { s.motor.rotor.rigid = !s.motor.rotor.rigid; }), true, n);
      effect(std::string("11. ") + (scene_.motor.rotor.rigid ? "rigid rotor (flexible instead)" : "flexible rotor (rigid instead)"),
             "reduced, rotor model switched", v, NAN, v.converged ? "" : v.error);
      // the same switch in the FE (2D rotor strip), effects relative to the FE's own base state
      ReducedPoint fv;
      std::string  note = "FE speed-force with the rotor switched not run";
      if (f.contains("speed_force") && f["speed_force"].contains("rotor_switched"))
      {
        const json &w = f["speed_force"]["rotor_switched"];
        if (w.value("converged", false))
        {
          fv.alpha   = base.alpha * (1 + rel(get(w, "/alpha"), get(w, "/base_alpha")));
          fv.stall   = base.stall * (1 + rel(get(w, "/stall_force_n"), get(f, "/speed_force/stall_force_n")));
          fv.no_load = base.no_load * (1 + rel(get(w, "/no_load_speed_m_s"), get(f, "/speed_force/no_load_speed_m_s")));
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
      effect(std::string("11. ") + (scene_.motor.rotor.rigid ? "rigid rotor (flexible instead), FE" : "flexible rotor (rigid instead), FE"),
             "FE, rotor model switched (2D rotor strip of height h_r, point layer)", fv, NAN, note);
    }
    return json{{"base", point_json(base)}, {"items", items}};
  }

  json convergence_and_cost()
  {
    json out;
    const auto &q = *scene_.studies.fem_convergence;
    // reduced: from its own convergence study (error of c against N = reference)
    if (reduced_.contains("convergence") && reduced_["convergence"].contains("c_m"))
      out["reduced"] = reduced_["convergence"];
#ifdef USM_HAVE_FEM_PLANAR
    if (scene_.fem)
    {
      say("FE convergence in h and p, every direction refined together");
      // F_motor is probed at half the FE no-load speed (at stall it is mu F_axial on every mesh)
      const double nl    = get(fem_, "/speed_force/no_load_speed_m_s");
      const double probe = !scene_.studies.speed_force ? NAN : std::isfinite(nl) ? 0.5 * nl : -0.2;
      out["fem"] = fem_convergence_study(fem_scene_, q, probe, o_.out_dir, [&](const std::string &m) { say(m); }, fem_options());

      // penalty study (continuum layer: the penalty enforces contact; foundation: no penalty)
      say("FE penalty study (continuum layer, elastic)");
      json pen = json::array();
      for (double pf : q.penalty_factors)
      {
        Scene s = fem_scene_;
        s.fem->layer_model = "continuum";
        s.motor.layer.loss_tangent = 0.0; // no Kelvin-Voigt damping in the FE continuum layer yet
        s.fem->normal_penalty_factor = pf;
        s.fem->cells_per_wavelength = std::min(128, s.fem->cells_per_wavelength);
        try
        {
          const auto t0 = Clock::now();
          const auto r  = fem::normal_contact_study(s, fem_options());
          pen.push_back({{"penalty_factor", pf}, {"converged", r.converged}, {"alpha", num(r.converged ? r.alpha : NAN)},
                         {"iterations", r.iterations}, {"wall_time_s", seconds_since(t0)}, {"failure", r.failure}});
        }
        catch (const std::exception &e)
        {
          pen.push_back({{"penalty_factor", pf}, {"converged", false}, {"failure", e.what()}});
        }
      }
      out["fem_penalty"] = pen;
    }
#endif
    (void)q;
    return out;
  }

  json stability()
  {
    say("stability suite (stiff and extreme cases)");
    const int n = scene_.reduced ? scene_.reduced->harmonics : 16;
    json sweeps = json::array();
    auto sweep = [&](const std::string &name, const std::vector<double> &values, const std::function<void(Scene &, double)> &apply,
                     const bool speed_force, const std::string &quantity) {
      json cases = json::array();
      std::vector<double> q;
      for (double v : values)
      {
        const auto p = reduced_point(with(scene_, [&](Scene &s) { apply(s, v); }), speed_force, n);
        json c = point_json(p);
        c["value"] = v;
        cases.push_back(c);
        q.push_back(quantity == "alpha" ? p.alpha : quantity == "stall" ? p.stall : p.no_load);
      }
      // smoothness: the results should vary monotonically with these parameters; the excess
      // total variation over the net change, relative to the range, measures reversals (0 for a
      // monotone sequence); > 0.1 or a failed case flags the sweep
      double lo = INFINITY, hi = -INFINITY, variation = 0;
      bool   all = true;
      for (std::size_t i = 0; i < q.size(); ++i)
      {
        all = all && std::isfinite(q[i]);
        lo = std::min(lo, q[i]);
        hi = std::max(hi, q[i]);
        if (i > 0)
          variation += std::abs(q[i] - q[i - 1]);
      }
      const double roughness = all && hi > lo ? (variation - std::abs(q.back() - q.front())) / (hi - lo) : all ? 0.0 : NAN;
      sweeps.push_back({{"parameter", name}, {"quantity", quantity}, {"cases", cases}, {"roughness", num(roughness)},
                        {"smooth", all && roughness < 0.1}, {"all_converged", all}});
    };
    sweep("motor.layer.tangential_stiffness_factor", {1, 10, 100, 1000},
          [](Scene &s, double v) { s.motor.layer.tangential_stiffness_factor = v; }, true, "no_load");
    sweep("motor.layer.youngs_modulus_pa (x 1/100 .. 100)", {1e7, 1e8, 1e9, 1e10, 1e11},
          [](Scene &s, double v) { s.motor.layer.youngs_modulus_pa = v; }, true, "alpha");
    sweep("motor.layer.loss_tangent", {0.0, 0.1, 0.25, 0.5}, [](Scene &s, double v) { s.motor.layer.loss_tangent = v; }, true,
          "no_load");
    sweep("motor.axial_force_n (alpha -> 0 .. 1)", {1, 10, 100, 900, 3000, 10000, 30000},
          [](Scene &s, double v) { s.motor.axial_force_n = v; }, false, "alpha");
    sweep("motor.rotor.height_m (flexible rotor)", {0.001, 0.002, 0.0035, 0.007},
          [](Scene &s, double v) { s.motor.rotor.height_m = v; s.motor.rotor.rigid = false; }, true, "alpha");
    sweep("models.reduced.harmonics", {8, 16, 32, 64}, [](Scene &s, double v) { s.reduced->harmonics = int(v); }, true, "alpha");
    // rotor speed at stall and beyond no-load
    json speeds = json::array();
    try
    {
      reduced::NormalContactModel   m(scene_, n);
      const reduced::NormalSolution s = m.solve();
      const reduced::SpeedForceCurve c = reduced::speed_force_curve(scene_, n, 3, 1.0);
      for (double f : {0.0, 0.5, 1.0, 1.5, 2.0, 4.0})
      {
        const double v = f * c.no_load_speed_m_s;
        const auto   t = reduced::TangentialContactModel(m, s, v).solve();
        speeds.push_back({{"rotor_speed_m_s", v}, {"multiple_of_no_load", f}, {"motor_force_n", t.motor_force}, {"subzones", t.zones.size()}});
      }
    }
    catch (const std::exception &e)
    {
      speeds.push_back({{"error", e.what()}});
    }
    return json{{"reduced_sweeps", sweeps}, {"rotor_speed", speeds}};
  }

  Scene   scene_;
  Scene   fem_scene_; ///< the scene as the FE runs it (modulus calibrated if the scene asks)
  json    calibration_;
  Options o_;
  json    reduced_;
  json    fem_;
  json    decomposition_rows_ = json::array(); ///< the decomposition study's rows, when it ran
  json    annular_;          ///< the annular study's summary, when it ran
  json    radial_variation_; ///< assumption 7 measured (radial_variation.hpp), when the annular study ran
  Table   fem_samples_{{"x_m", "normal_force_n_m", "compression_m", "stator_top_m"}};
  Table   fem_speed_force_{{"rotor_speed_m_s", "motor_force_n", "subzones"}};
  std::vector<Table> fem_resonance_;
};
} // namespace

std::string verdict(const double d)
{
  const double a = std::abs(d);
  return a < 0.02 ? "agrees" : a < 0.10 ? "close" : "differs";
}

Capabilities capabilities()
{
  Capabilities c;
#ifdef USM_HAVE_FEM_PLANAR
  c.fem_planar = true;
#endif
#ifdef USM_HAVE_FEM_MODAL
  c.fem_modal = true;
#endif
#ifdef USM_HAVE_FEM_ANNULAR
  c.fem_annular = true;
#endif
  return c;
}

nlohmann::json compare_scene(const Scene &scene, const Options &options)
{
  SceneRun r(scene, options);
  return r.run();
}
} // namespace usm::compare

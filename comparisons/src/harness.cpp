// The comparison harness (harness.hpp): one scene's run in order — the models, their error bars,
// the dispersion diagnostics, the summary rows and plots, then the harness studies the scene names
// (decomposition, assumption audit, convergence and cost, stability). The rooms it calls are
// declared in harness_rooms.h.
#include "harness_rooms.h"
#include <usm/compare/decomposition.hpp>
#include <usm/compare/error_estimates.hpp>
#include <usm/compare/harness.hpp>
#include <usm/reduced/studies.hpp>
#include <usm/results.hpp>

#include <usm/compare/radial_variation.hpp>
#ifdef USM_HAVE_FEM_ANNULAR
#include <usm/fem/annular.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <string>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::seconds_since;

namespace
{
class SceneRun
{
public:
  SceneRun(const Scene &scene, const Options &o) : st_(scene, o) {}

  json run()
  {
    const auto t0 = Clock::now();
    json out{{"scene", st_.scene.name}, {"source", st_.scene.source_file}, {"inputs", json::parse(st_.scene.resolved_json)}};
    json models = json::object();
    run_models(out["inputs"], models);
    if (st_.scene.studies.error_estimates)
      out["error_estimates"] = error_estimates(models);
    if (st_.scene.fem)
    {
      add_dispersion(models);
      models["fem"] = st_.fem;
    }
    out["models"]     = models;
    out["comparison"] = rooms::comparison_rows(st_);
    rooms::write_overlay_plots(st_);
    if (st_.scene.studies.annular) // the annular model and assumption 7 measured (radial_variation.cpp)
      run_annular(out);
    if (st_.scene.studies.decomposition) // FE rows only where this build has the FE models (decomposition.cpp)
    {
      // contracts.md: `decomposition` is the array of rows; the study's other facts beside it.
      // Before the audit: its assumption 1 is split by these rows.
      json d                 = run_decomposition(st_.scene, [this](const std::string &m) { st_.say(m); });
      out["decomposition"]   = d["rows"];
      st_.decomposition_rows = d["rows"];
      d.erase("rows");
      out["decomposition_study"] = d;
    }
    if (st_.scene.studies.assumption_audit)
      out["assumption_audit"] = rooms::audit(st_);
    if (st_.scene.studies.fem_convergence)
      out["convergence_and_cost"] = rooms::convergence_and_cost(st_);
    if (st_.scene.studies.stability)
      out["stability"] = rooms::stability(st_);
    out["wall_time_s"] = seconds_since(t0);
    out["peak_memory_mib"] = usm::peak_memory_mib();
    bool ok = true;
    for (auto &[name, m] : models.items())
      ok = ok && m.value("converged", false);
    out["converged"] = ok;
    return out;
  }

private:
  /// The annular study (models.fem.annular, as usm-fem computes it) and, from it, the chains of
  /// assumption 7 (radial_variation).
  void run_annular(json &out)
  {
#ifdef USM_HAVE_FEM_ANNULAR
    st_.say("annular model (stator annulus by circumferential harmonics)");
    json a;
    try
    {
      a              = fem::run_annular_study(st_.scene, st_.o.out_dir + "/fem_annular", st_.o.show_progress);
      a["converged"] = true;
      out["models"]["fem"]["annular"] = a;
    }
    catch (const std::exception &e)
    {
      out["models"]["fem"]["annular"] = {{"converged", false}, {"failure", e.what()}};
      return;
    }
    out["radial_variation"] = run_radial_variation(st_.scene, a, [this](const std::string &m) { st_.say(m); });
    st_.radial_variation    = out["radial_variation"];
#else
    out["not_run"].push_back("annular: usm-compare was built without fem/annular");
#endif
  }

  /// The reduced model's studies (reduced/summary.json) and the FE model's (modulus calibrated
  /// first where the scene asks).
  void run_models(const json &inputs, json &models)
  {
    if (st_.scene.reduced)
    {
      st_.say("reduced model: all studies of the scene");
      st_.reduced = reduced::run_reduced_studies(st_.scene, st_.o.out_dir + "/reduced", st_.o.show_progress);
      st_.reduced["inputs"] = inputs;
      write_json(st_.o.out_dir + "/reduced/summary.json", st_.reduced);
      models["reduced"] = st_.reduced;
    }
    if (st_.scene.fem)
    {
#ifdef USM_HAVE_FEM_MODAL
      // models.fem.modulus_calibration = free_frequency: every FE study runs with the calibrated
      // factor (as in usm-fem); the modal study reports the calibration itself
      if (st_.scene.fem->modulus_calibration == "free_frequency")
      {
        st_.say("FE: calibrating the stator modulus factor to the beam's free frequency");
        fem::ModulusCalibration c;
        st_.fem_scene = fem::with_calibrated_modulus(st_.scene, fem::beam_free_frequency_hz(st_.scene), &c);
        st_.fem_scene.fem->modulus_calibration = "none";
        st_.calibration = {{"calibrated_modulus_factor", c.factor}, {"scene_modulus_factor", st_.scene.motor.stator.modulus_factor},
                           {"target_hz", c.target_hz}, {"achieved_hz", c.achieved_hz}};
      }
#endif
      st_.fem = rooms::run_fem(st_);
      if (!st_.calibration.is_null())
        st_.fem["modulus_calibration"] = st_.calibration;
    }
  }

  /// Error bars of every compared value (issue 11): written beside the values as
  /// "<key>_error_estimate", the families returned (the summary's error_estimates).
  json error_estimates(json &models)
  {
    json est;
    if (st_.scene.reduced && !st_.reduced.is_null())
    {
      st_.say("error estimates: reduced model, N, 2N, 4N");
      est["reduced"] = reduced_error_estimates(st_.scene, st_.reduced, [&](const std::string &m) { st_.say(m); });
      attach_error_estimates(st_.reduced, est["reduced"]);
      models["reduced"] = st_.reduced;
    }
    if (st_.scene.fem && !st_.fem.is_null())
    {
      st_.say("error estimates: FE, the scene's mesh coarsened and refined by 2 in every direction");
      try
      {
        est["fem"] = fem_error_estimates(st_.fem_scene, st_.fem, [&](const std::string &m) { st_.say(m); }
#ifdef USM_HAVE_FEM_PLANAR
                                         ,
                                         st_.fem_options()
#endif
        );
        attach_error_estimates(st_.fem, est["fem"]);
      }
      catch (const std::exception &e)
      {
        est["fem"] = {{"error", e.what()}};
      }
    }
    return est;
  }

  /// contracts.md: `dispersion: [{harmonic, dynamic_over_static_stiffness,
  /// nearest_branch_distance}]` per model, from the modal study's diagnostics (beam: the
  /// reduced model's stator; strip: the FE's)
  void add_dispersion(json &models)
  {
    const json::json_pointer h("/modal/dispersion/harmonics");
    if (!st_.fem.contains(h))
      return;
    json beam = json::array(), strip = json::array();
    for (const auto &x : st_.fem[h])
    {
      beam.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("beam_dynamic_stiffness_ratio", json(nullptr))},
                      {"nearest_branch_distance", x.value("beam_distance", json(nullptr))}});
      strip.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("strip_dynamic_stiffness_ratio", json(nullptr))},
                       {"nearest_branch_distance", x.value("strip_distance", json(nullptr))}});
    }
    st_.fem["dispersion"] = strip;
    if (models.contains("reduced"))
      models["reduced"]["dispersion"] = beam;
  }

  rooms::SceneRunState st_;
};
} // namespace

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

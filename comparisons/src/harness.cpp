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
#include <usm/compare/slenderness.hpp>
#ifdef USM_HAVE_FEM_ANNULAR
#include <usm/fem/annular.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif
#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/independent_solves.hpp>
#endif

#include <string>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::seconds_since;

namespace
{
/// The annular study (models.fem.annular, as usm-fem computes it) and, from it, the chains of
/// assumption 7 (radial_variation).
void run_annular(rooms::SceneRunState &st, json &out)
{
#ifdef USM_HAVE_FEM_ANNULAR
  st.say("annular model (stator annulus by circumferential harmonics)");
  json a;
  try
  {
    a              = fem::run_annular_study(st.scene, st.o.out_dir + "/fem_annular", st.o.show_progress
#ifdef USM_HAVE_FEM_PLANAR
                                                         ,
                                                         st.o.fem.communicator
#endif
      );
    a["converged"] = true;
    out["models"]["fem"]["annular"] = a;
  }
  catch (const std::exception &e)
  {
    out["models"]["fem"]["annular"] = {{"converged", false}, {"failure", e.what()}};
    return;
  }
  out["radial_variation"] = run_radial_variation(st.scene, a, [&st](const std::string &m) { st.say(m); });
  st.radial_variation    = out["radial_variation"];
#else
  out["not_run"].push_back("annular: usm-compare was built without fem/annular");
#endif
}

/// The reduced model's studies (reduced/summary.json) and the FE model's (modulus calibrated
/// first where the scene asks).
void run_models(rooms::SceneRunState &st, const json &inputs, json &models)
{
  if (st.scene.reduced)
  {
    st.say("reduced model: all studies of the scene");
    st.reduced = reduced::run_reduced_studies(st.scene, st.o.out_dir + "/reduced", st.o.show_progress);
    st.reduced["inputs"] = inputs;
    write_json(st.o.out_dir + "/reduced/summary.json", st.reduced);
    models["reduced"] = st.reduced;
  }
  if (st.scene.fem)
  {
#ifdef USM_HAVE_FEM_MODAL
    // models.fem.modulus_calibration = free_frequency: every FE study runs with the calibrated
    // factor (as in usm-fem); the modal study reports the calibration itself
    if (st.scene.fem->modulus_calibration == "free_frequency")
    {
      st.say("FE: calibrating the stator modulus factor to the beam's free frequency");
      fem::ModulusCalibration c;
      st.fem_scene = fem::with_calibrated_modulus(st.scene, fem::beam_free_frequency_hz(st.scene), &c);
      st.fem_scene.fem->modulus_calibration = "none";
      st.calibration = {{"calibrated_modulus_factor", c.factor}, {"scene_modulus_factor", st.scene.motor.stator.modulus_factor},
                         {"target_hz", c.target_hz}, {"achieved_hz", c.achieved_hz}};
    }
#endif
    st.fem = rooms::run_fem(st);
    if (!st.calibration.is_null())
      st.fem["modulus_calibration"] = st.calibration;
  }
}

/// Error bars of every compared value (issue 11): written beside the values as
/// "<key>_error_estimate", the families returned (the summary's error_estimates).
json error_estimates(rooms::SceneRunState &st, json &models)
{
  json est;
  if (st.scene.reduced && !st.reduced.is_null())
  {
    st.say("error estimates: reduced model, N, 2N, 4N");
    est["reduced"] = reduced_error_estimates(st.scene, st.reduced, [&](const std::string &m) { st.say(m); });
    attach_error_estimates(st.reduced, est["reduced"]);
    models["reduced"] = st.reduced;
  }
  if (st.scene.fem && !st.fem.is_null())
  {
    st.say("error estimates: FE, the scene's mesh coarsened and refined by 2 in every direction");
    try
    {
      est["fem"] = fem_error_estimates(st.scene, st.fem, [&](const std::string &m) { st.say(m); }
#ifdef USM_HAVE_FEM_PLANAR
                                       ,
                                       st.fem_options()
#endif
      );
      attach_error_estimates(st.fem, est["fem"]);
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
void add_dispersion(rooms::SceneRunState &st, json &models)
{
  const json::json_pointer h("/modal/dispersion/harmonics");
  if (!st.fem.contains(h))
    return;
  json beam = json::array(), strip = json::array();
  for (const auto &x : st.fem[h])
  {
    beam.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("beam_dynamic_stiffness_ratio", json(nullptr))},
                    {"nearest_branch_distance", x.value("beam_distance", json(nullptr))}});
    strip.push_back({{"harmonic", x.value("n", 0)}, {"dynamic_over_static_stiffness", x.value("strip_dynamic_stiffness_ratio", json(nullptr))},
                     {"nearest_branch_distance", x.value("strip_distance", json(nullptr))}});
  }
  st.fem["dispersion"] = strip;
  if (models.contains("reduced"))
    models["reduced"]["dispersion"] = beam;
}

/// Every model and study the scene names, in the order their results feed each other: models,
/// error bars, comparison, annular, decomposition (before the audit, which reads it), audit,
/// convergence and cost, stability.
json run_scene(rooms::SceneRunState &st)
{
  const auto t0 = Clock::now();
  json out{{"scene", st.scene.name}, {"source", st.scene.source_file}, {"inputs", json::parse(st.scene.resolved_json)}};
  json models = json::object();
  run_models(st, out["inputs"], models);
  if (st.scene.studies.error_estimates)
    out["error_estimates"] = error_estimates(st, models);
  if (st.scene.fem)
  {
    add_dispersion(st, models);
    models["fem"] = st.fem;
  }
  out["models"]     = models;
  out["comparison"] = rooms::comparison_rows(st);
  rooms::write_overlay_plots(st);
  if (st.scene.studies.annular) // the annular model and assumption 7 measured (radial_variation.cpp)
    run_annular(st, out);
  if (st.scene.studies.decomposition) // FE rows only where this build has the FE models (decomposition.cpp)
  {
    // contracts.md: `decomposition` is the array of rows; the study's other facts beside it.
    // Before the audit: its assumption 1 is split by these rows.
#ifdef USM_HAVE_FEM_PLANAR
    const bool concurrent = fem::solves_may_run_concurrently(st.fem_options());
#else
    const bool concurrent = true;
#endif
    json d                 = run_decomposition(st.scene, [&st](const std::string &m) { st.say(m); }, concurrent);
    out["decomposition"]   = d["rows"];
    st.decomposition_rows = d["rows"];
    d.erase("rows");
    out["decomposition_study"] = d;
  }
  if (st.scene.studies.slenderness) // the slender limit at a fixed beam (slenderness.cpp)
    out["slenderness"] = run_slenderness(st.scene, *st.scene.studies.slenderness,
                                         [&st](const std::string &m) { st.say(m); }
#ifdef USM_HAVE_FEM_PLANAR
                                         ,
                                         st.fem_options()
#endif
    );
  if (st.scene.studies.assumption_audit)
    out["assumption_audit"] = rooms::audit(st);
  if (st.scene.studies.fem_convergence)
    out["convergence_and_cost"] = rooms::convergence_and_cost(st);
  if (st.scene.studies.stability)
    out["stability"] = rooms::stability(st);
  out["wall_time_s"] = seconds_since(t0);
  out["peak_memory_mib"] = usm::peak_memory_mib();
  bool ok = true;
  for (auto &[name, m] : models.items())
    ok = ok && m.value("converged", false);
  out["converged"] = ok;
  return out;
}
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
  rooms::SceneRunState state(scene, options);
  return run_scene(state);
}
} // namespace usm::compare

// run_reduced_studies: every study a scene names, with its CSV, PNG and summary section.
#include "study_sections.h"

#include <fmt/format.h>

#include <cmath>

namespace usm::reduced
{
namespace study
{
json reference_section(Run &run, const bool wanted)
{
  try
  {
    const ReferenceState r = reference_state(run.scene, run.harmonics);
    run.speed_scale  = r.v_r_ref_eq_b1;
    run.speed_source = "eq. (B1) with the computed reference state";
    if (!wanted)
      return json::object();
    const double f_paper_free = 42000, f_paper_full = 48000;
    json paper{{"c_star_m", 3.25e-3}, {"w_s_at_c_star_m", 1.75e-6}, {"v_r_ref_m_s", 0.47},
               {"stall_force_n", 0.1 * run.scene.motor.axial_force_n}, {"f_free_hz", f_paper_free},
               {"f_full_contact_hz", f_paper_full}};
    Table falpha({"alpha", "frequency_hz"});
    for (int i = 0; i <= 50; ++i)
      falpha.add({i / 50.0, linearised_frequency_hz(run.scene, i / 50.0)});
    write_csv(run.path("frequency_vs_alpha.csv"), falpha);
    write_plot(run.path("frequency_vs_alpha.png"),
               {"Linearised first-harmonic frequency vs contact fraction (rigid rotor)", "alpha", "f [kHz]",
                {{&falpha, "alpha", "frequency_hz", "reduced (beam + k_z over alpha)", 1.0, 1e-3}}, ""});
    return json{{"c_star_m", r.c_star_m},
                {"w_s_at_c_star_m", r.w_s_at_c_star_m},
                {"v_r_ref_m_s", r.v_r_ref_eq_b1},
                {"v_r_pure_stick_m_s", r.v_r_pure_stick},
                {"no_load_speed_m_s", r.no_load_speed_m_s},
                {"stall_force_n", r.stall_force_n},
                {"f_free_hz", r.f_free_hz},
                {"f_full_contact_rigid_hz", r.f_full_rigid_hz},
                {"f_full_contact_flexible_hz", {r.f_full_flexible_low_hz, r.f_full_flexible_high_hz}},
                {"cross_sections",
                 {{"stator_width_m", run.scene.motor.stator.width_m}, {"rotor_width_m", run.scene.motor.rotor.width_m},
                  {"stator_EI_n_m2", run.derived.EI_s}, {"stator_rhoA_kg_m", run.derived.rhoA_s}}},
                {"paper", paper}};
  }
  catch (...)
  {
    run.speed_scale  = 0.47;
    run.speed_source = "paper's value (the reference state could not be computed)";
    if (wanted)
      throw;
    return json::object();
  }
}

json run_studies(Run &run)
{
  const auto t0 = Clock::now();
  json       summary{{"scene", run.scene.name}, {"model", "reduced"}, {"harmonics", run.harmonics}};
  const StudySettings &st = run.scene.studies;
  bool ok = true;
  auto guarded = [&](const std::string &name, auto &&body) {
    if (run.show)
      progress("reduced: " + name);
    const auto ts = Clock::now();
    const std::size_t mark = output_mark();
    try
    {
      json section = body();
      section["wall_time_s"] = seconds_since(ts);
      summary[name] = section;
    }
    catch (const std::exception &e)
    {
      discard_outputs_since(mark); // a failed study leaves no CSV or PNG that looks like a result
      if (ends_the_run(e))          // bad input, I/O, memory: not a convergence failure (exit 1 or 3)
        throw;
      ok = false;
      summary[name] = {{"converged", false}, {"error", e.what()}};
      if (const auto *nc = dynamic_cast<const NotConverged *>(&e))
        summary[name]["residual_history"] = nc->residual_history;
      progress(fmt::format("reduced: {} FAILED: {}", name, e.what()));
    }
  };
  // [v_r] of App. B scales the speed plots: the reference state (with its friction problem) is
  // solved only for the studies that need it
  const bool need_speed_scale = st.speed_force || st.distributions || st.speed_force_families || st.convergence;
  if (st.reference_state || need_speed_scale)
    guarded("reference_state", [&] { return reference_section(run, st.reference_state); });
  if (!st.reference_state)
    summary.erase("reference_state");
  else if (summary["reference_state"].contains("f_free_hz"))
    // contracts.md names modal.f_free_hz: the beam's linear frequencies, also under the contract's key
    summary["modal"] = {{"f_free_hz", summary["reference_state"]["f_free_hz"]},
                        {"f_full_contact_hz", summary["reference_state"]["f_full_contact_rigid_hz"]},
                        {"source", "Bernoulli-Euler beam on its foundation (reference_state)"}};
  if (st.normal_contact)
    guarded("normal_contact", [&] { return normal_contact_section(run); });
  if (st.speed_force)
    guarded("speed_force", [&] { return speed_force_section(run); });
  if (st.resonance)
    guarded("resonance", [&] { return resonance_section(run); });
  if (st.alpha_vs_amplitude)
    guarded("alpha_vs_amplitude", [&] { return alpha_vs_amplitude_section(run); });
  if (st.rotor_deformation)
    guarded("rotor_deformation", [&] { return rotor_deformation_section(run); });
  if (st.distributions)
    guarded("distributions", [&] { return distributions_section(run); });
  if (st.speed_force_families)
    guarded("speed_force_families", [&] { return families_section(run); });
  if (st.convergence)
    guarded("convergence", [&] { return convergence_section(run); });
  if (st.coupling)
    guarded("coupling", [&] { return coupling_section(run); });
  summary["converged"]   = ok;
  summary["checks"]      = json::parse(admissibility_limits_json(run.scene.checks)); // what "converged" was judged by
  summary["wall_time_s"] = seconds_since(t0);
  summary["peak_memory_mib"] = peak_memory_mib();
  summary["nondimensional_scales"] = {{"force_n", run.derived.force_scale}, {"pressure_n_m", run.derived.pressure_scale},
                                      {"speed_m_s", run.speed_scale}, {"speed_scale_source", run.speed_source}};
  return summary;
}
} // namespace study

std::vector<std::string> studies_run()
{
  return {"normal_contact", "reference_state", "speed_force", "resonance", "alpha_vs_amplitude",
          "rotor_deformation", "distributions", "speed_force_families", "convergence", "coupling"};
}

using nlohmann::json;

json run_reduced_studies(const Scene &scene, const std::string &out_dir, const bool show_progress)
{
  if (!scene.reduced)
    throw SceneError(scene.source_file + ": the scene does not name models.reduced");
  study::Run run{scene, out_dir, show_progress, scene.reduced->harmonics, derive(scene)};
  return study::run_studies(run);
}
} // namespace usm::reduced

// run_reduced_studies: every study a scene names, with its CSV, PNG and summary section.
#include <usm/reduced/studies.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace usm::reduced
{
namespace
{
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(const Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<double> to_vector(const Eigen::VectorXd &v) { return {v.data(), v.data() + v.size()}; }

json normal_section(const NormalContactModel &m, const NormalSolution &s)
{
  const int n = s.harmonics();
  double    peak = 0.0;
  for (int i = 0; i < 8 * n + 64; ++i)
    peak = std::max(peak, std::abs(m.stator(s, m.wavelength() * (i / (8.0 * n + 64) - 0.5))));
  json distance_s = json::array(), distance_r = json::array();
  for (int h = 1; h <= std::min(n, 5); ++h)
  {
    distance_s.push_back(m.stator_resonance_distance(h));
    distance_r.push_back(m.rotor_resonance_distance(h));
  }
  return json{{"b_m", s.b},
              {"c_m", s.c},
              {"alpha", s.alpha(m.wavelength())},
              {"full_contact", s.full_contact},
              {"stator_amplitude_m", s.stator_amplitude()},
              {"stator_peak_m", peak},
              {"rotor_mean_m", s.w_r0},
              {"moment_amplitude_n", s.moment_amplitude},
              {"harmonics", n},
              {"newton_iterations", s.iterations},
              {"residual_history", s.residual_history},
              {"consistency_violation", m.consistency_violation(s)},
              {"layer_relaxation_residual", m.relaxation_residual(s)},
              {"dynamic_stiffness_ratio_stator", distance_s},
              {"dynamic_stiffness_ratio_rotor", distance_r},
              {"fourier", {{"A_m", to_vector(s.A)}, {"B_m", to_vector(s.B)}, {"C_m", to_vector(s.C)}, {"D_m", to_vector(s.D)}}}};
}

Table normal_profile(const NormalContactModel &m, const NormalSolution &s, const int samples = 801)
{
  Table t({"x_m", "normal_force_n_m", "stator_m", "rotor_m", "gap_m"});
  const double lambda = m.wavelength();
  for (int i = 0; i < samples; ++i)
  {
    const double x = lambda * (i / double(samples - 1) - 0.5);
    t.add({x, m.normal_force(s, x), m.stator(s, x), m.rotor(s, x), m.stator(s, x) - m.rotor(s, x)});
  }
  return t;
}

Table tangential_profile(const TangentialContactModel &tm, const TangentialSolution &t, const NormalSolution &s,
                         const int samples = 801)
{
  Table out({"x_m", "normal_force_n_m", "tangential_force_n_m", "layer_displacement_m", "relative_velocity_m_s",
             "stator_velocity_m_s", "layer_velocity_m_s", "state"});
  for (int i = 0; i < samples; ++i)
  {
    const double x = s.c - (s.b + s.c) * i / double(samples - 1);
    const Zone  *z = tm.zone_at(t, x);
    out.add({x, tm.normal_force(x), tm.tangential_force(t, x), tm.layer_displacement(t, x),
             tm.relative_velocity(t, x), tm.stator_surface_velocity(x), tm.layer_surface_velocity(t, x),
             z ? (z->stick ? 0.0 : double(z->sign)) : NAN});
  }
  return out;
}

json zones_json(const TangentialSolution &t)
{
  json zones = json::array();
  for (const Zone &z : t.zones)
    zones.push_back({{"state", z.stick ? "stick" : "slip"}, {"sign", z.sign}, {"from_m", z.upstream}, {"to_m", z.downstream}});
  return zones;
}

class Runner
{
public:
  Runner(const Scene &scene, std::string out, const bool progress_on)
    : scene_(scene), out_(std::move(out)), show_(progress_on), n_(scene.reduced->harmonics)
  {
    d_ = derive(scene_);
  }

  json run()
  {
    const auto t0 = Clock::now();
    json       summary{{"scene", scene_.name}, {"model", "reduced"}, {"harmonics", n_}};
    const StudySettings &st = scene_.studies;
    bool ok = true;
    auto guarded = [&](const std::string &name, auto &&body) {
      if (show_)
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
      guarded("reference_state", [&] { return reference_section(st.reference_state); });
    if (!st.reference_state)
      summary.erase("reference_state");
    else if (summary["reference_state"].contains("f_free_hz"))
      // contracts.md names modal.f_free_hz: the beam's linear frequencies, also under the contract's key
      summary["modal"] = {{"f_free_hz", summary["reference_state"]["f_free_hz"]},
                          {"f_full_contact_hz", summary["reference_state"]["f_full_contact_rigid_hz"]},
                          {"source", "Bernoulli-Euler beam on its foundation (reference_state)"}};
    if (st.normal_contact)
      guarded("normal_contact", [&] { return normal_contact(); });
    if (st.speed_force)
      guarded("speed_force", [&] { return speed_force(); });
    if (st.resonance)
      guarded("resonance", [&] { return resonance(); });
    if (st.alpha_vs_amplitude)
      guarded("alpha_vs_amplitude", [&] { return alpha_vs_amplitude(); });
    if (st.rotor_deformation)
      guarded("rotor_deformation", [&] { return rotor_deformation(); });
    if (st.distributions)
      guarded("distributions", [&] { return distributions(); });
    if (st.speed_force_families)
      guarded("speed_force_families", [&] { return families(); });
    if (st.convergence)
      guarded("convergence", [&] { return convergence(); });
    if (st.coupling)
      guarded("coupling", [&] { return coupling(); });
    summary["converged"]   = ok;
    summary["checks"]      = json::parse(admissibility_limits_json(scene_.checks)); // what "converged" was judged by
    summary["wall_time_s"] = seconds_since(t0);
    summary["peak_memory_mib"] = peak_memory_mib();
    summary["nondimensional_scales"] = {{"force_n", d_.force_scale}, {"pressure_n_m", d_.pressure_scale},
                                        {"speed_m_s", speed_scale_}, {"speed_scale_source", speed_source_}};
    return summary;
  }

private:
  std::string path(const std::string &file) const { return out_ + "/" + file; }

  json reference_section(const bool wanted)
  {
    try
    {
      const ReferenceState r = reference_state(scene_, n_);
      speed_scale_  = r.v_r_ref_eq_b1;
      speed_source_ = "eq. (B1) with the computed reference state";
      if (!wanted)
        return json::object();
      const double f_paper_free = 42000, f_paper_full = 48000;
      json paper{{"c_star_m", 3.25e-3}, {"w_s_at_c_star_m", 1.75e-6}, {"v_r_ref_m_s", 0.47},
                 {"stall_force_n", 0.1 * scene_.motor.axial_force_n}, {"f_free_hz", f_paper_free},
                 {"f_full_contact_hz", f_paper_full}};
      Table falpha({"alpha", "frequency_hz"});
      for (int i = 0; i <= 50; ++i)
        falpha.add({i / 50.0, linearised_frequency_hz(scene_, i / 50.0)});
      write_csv(path("frequency_vs_alpha.csv"), falpha);
      write_plot(path("frequency_vs_alpha.png"),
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
                   {{"stator_width_m", scene_.motor.stator.width_m}, {"rotor_width_m", scene_.motor.rotor.width_m},
                    {"stator_EI_n_m2", d_.EI_s}, {"stator_rhoA_kg_m", d_.rhoA_s}}},
                  {"paper", paper}};
    }
    catch (...)
    {
      speed_scale_  = 0.47;
      speed_source_ = "paper's value (the reference state could not be computed)";
      if (wanted)
        throw;
      return json::object();
    }
  }

  json normal_contact()
  {
    NormalContactModel   m(scene_, n_);
    const NormalSolution s = m.solve();
    const Table          t = normal_profile(m, s);
    write_csv(path("normal_contact.csv"), t);
    write_plot(path("normal_force.png"),
               {"Normal contact force", "x / lambda", "F_N / [p]",
                {{&t, "x_m", "normal_force_n_m", "reduced", 1 / m.wavelength(), 1 / d_.pressure_scale}}, ""});
    json j = normal_section(m, s);
    if (!s.full_contact)
    {
      TangentialContactModel   tm(m, s, scene_.operating_point.rotor_speed_m_s);
      const TangentialSolution ts = tm.solve();
      const Table              tt = tangential_profile(tm, ts, s);
      write_csv(path("tangential_contact.csv"), tt);
      j["tangential"] = {{"rotor_speed_m_s", scene_.operating_point.rotor_speed_m_s},
                         {"motor_force_n", ts.motor_force},
                         {"transition_points_m", ts.transition_points},
                         {"zones", zones_json(ts)}};
    }
    return j;
  }

  json speed_force()
  {
    const auto &q = *scene_.studies.speed_force;
    const SpeedForceCurve c = speed_force_curve(scene_, n_, q.points, q.beyond_no_load);
    write_csv(path("speed_force.csv"), c.points);
    write_plot(path("speed_force.png"),
               {"Speed-force characteristic", "F_motor / F_axial", "v_r / [v_r]",
                {{&c.points, "motor_force_n", "rotor_speed_m_s", "reduced", 1 / d_.force_scale, 1 / speed_scale_}}, ""});
    json pts = json::array();
    for (const auto &r : c.points.rows)
      pts.push_back({{"rotor_speed_m_s", r[0]}, {"motor_force_n", r[1]}});
    return json{{"stall_force_n", c.stall_force_n}, {"no_load_speed_m_s", c.no_load_speed_m_s}, {"points", pts}};
  }

  json resonance()
  {
    const auto &q = *scene_.studies.resonance;
    const ResonanceCurve c = resonance_curve(scene_, n_, q.frequency_min_hz, q.frequency_max_hz, q.max_steps, q.step, show_);
    write_csv(path("resonance.csv"), c.partial);
    write_csv(path("resonance_full_contact.csv"), c.full);
    std::vector<Table> traces(c.trace_names.size(), Table(c.partial.columns));
    for (const auto &r : c.partial.rows)
      traces[static_cast<std::size_t>(r[0])].add(r);
    const double ymax = 4e6 * scene_.operating_point.stator_amplitude_m.value_or(2e-6);
    Plot pa{"Nonlinear resonance at fixed M_hat (Fig. 5)", "f [kHz]", "stator amplitude [um]", {},
            fmt::format("set yrange [0:{:g}]", ymax)};
    Plot pb{"Contact fraction along the resonance curve", "f [kHz]", "alpha", {}, "set yrange [0:1]"};
    for (std::size_t i = 0; i < traces.size(); ++i)
    {
      pa.curves.push_back({&traces[i], "frequency_hz", "stator_amplitude_m", c.trace_names[i], 1e-3, 1e6});
      pb.curves.push_back({&traces[i], "frequency_hz", "alpha", c.trace_names[i], 1e-3, 1.0});
    }
    pa.curves.push_back({&c.full, "frequency_hz", "stator_amplitude_m", "full contact (alpha = 1)", 1e-3, 1e6});
    write_plot(path("resonance.png"), pa);
    write_plot(path("resonance_alpha.png"), pb);
    json pts = json::array(), traces_j = json::array();
    for (const auto &r : c.partial.rows)
      pts.push_back({{"trace", int(r[0])}, {"frequency_hz", r[1]}, {"stator_amplitude_m", r[2]}, {"alpha", r[3]}});
    for (std::size_t i = 0; i < c.trace_names.size(); ++i)
      traces_j.push_back({{"name", c.trace_names[i]}, {"points", traces[i].rows.size()}, {"ended", c.trace_ends[i]}});
    json j{{"moment_amplitude_n", c.moment_amplitude}, {"turning_points_hz", c.folds_hz}, {"steps", c.steps},
           {"traces", traces_j}, {"points", pts}};
    j["sweep_down_jump_hz"] = c.sweep_down_jump_hz ? json(*c.sweep_down_jump_hz) : json(nullptr);
    j["sweep_up_jump_hz"]   = c.sweep_up_jump_hz ? json(*c.sweep_up_jump_hz) : json(nullptr);
    j["sweep_down_end"]     = c.sweep_down_end;
    j["sweep_up_end"]       = c.sweep_up_end;
    return j;
  }

  json alpha_vs_amplitude()
  {
    const auto &q = *scene_.studies.alpha_vs_amplitude;
    std::vector<std::string> cols{"stator_amplitude_m"};
    for (double f : q.damping_factors)
      cols.push_back(fmt::format("alpha_dz_{:g}", f));
    Table t(cols);
    std::vector<std::optional<NormalSolution>> last(q.damping_factors.size());
    for (int i = 0; i < q.points; ++i)
    {
      const double w = q.amplitude_min_m + (q.amplitude_max_m - q.amplitude_min_m) * i / (q.points - 1);
      std::vector<double> row{w};
      for (std::size_t j = 0; j < q.damping_factors.size(); ++j)
      {
        Scene sc = scene_;
        sc.motor.layer.normal_damping_factor = q.damping_factors[j];
        NormalContactModel m(sc, n_);
        try
        {
          const NormalSolution s = m.solve_for_amplitude(w, last[j] ? &*last[j] : nullptr);
          last[j] = s;
          row.push_back(s.alpha(m.wavelength()));
        }
        catch (const NotConverged &)
        {
          last[j].reset();
          row.push_back(NAN);
        }
      }
      t.add(row);
    }
    write_csv(path("alpha_vs_amplitude.csv"), t);
    Plot p{"Contact fraction vs stator amplitude (Fig. 6)", "stator amplitude [um]", "alpha", {}, "set yrange [0:1]"};
    for (std::size_t j = 0; j < q.damping_factors.size(); ++j)
      p.curves.push_back({&t, "stator_amplitude_m", cols[j + 1], fmt::format("d_z/d_z0 = {:g}", q.damping_factors[j]), 1e6, 1.0});
    write_plot(path("alpha_vs_amplitude.png"), p);
    return json{{"file", "alpha_vs_amplitude.csv"}, {"damping_factors", q.damping_factors}};
  }

  json rotor_deformation()
  {
    const auto &q = *scene_.studies.rotor_deformation;
    std::vector<std::string> cols{"x_m", "stator_m"};
    for (double h : q.rotor_heights_m)
      cols.push_back(fmt::format("rotor_hr_{:g}mm", h * 1e3));
    Table t(cols);
    json  cases = json::array();
    std::vector<NormalSolution> sols;
    std::vector<NormalContactModel> models;
    for (double h : q.rotor_heights_m)
    {
      Scene sc = scene_;
      sc.motor.rotor.rigid    = false;
      sc.motor.rotor.height_m = h;
      models.emplace_back(sc, n_);
      sols.push_back(models.back().solve());
      cases.push_back({{"rotor_height_m", h}, {"b_m", sols.back().b}, {"c_m", sols.back().c},
                       {"alpha", sols.back().alpha(scene_.motor.wavelength_m)}, {"rotor_mean_m", sols.back().w_r0}});
    }
    const double lambda = scene_.motor.wavelength_m;
    for (int i = 0; i < 401; ++i)
    {
      const double x = lambda * (i / 400.0 - 0.5);
      std::vector<double> row{x, models[0].stator(sols[0], x)};
      for (std::size_t j = 0; j < sols.size(); ++j)
        row.push_back(models[j].rotor(sols[j], x));
      t.add(row);
    }
    write_csv(path("rotor_deformation.csv"), t);
    Plot p{"Rotor deformation for several rotor heights (Fig. 7)", "x / lambda", "w [um]", {}, ""};
    for (std::size_t j = 0; j < sols.size(); ++j)
      p.curves.push_back({&t, "x_m", cols[j + 2], cols[j + 2], 1 / lambda, 1e6});
    write_plot(path("rotor_deformation.png"), p);
    return json{{"cases", cases}};
  }

  json distributions()
  {
    const auto &q = *scene_.studies.distributions;
    NormalContactModel   m(scene_, n_);
    const NormalSolution s = m.solve();
    json speeds = json::array();
    for (double vbar : q.rotor_speeds_nondim)
    {
      const double v = vbar * speed_scale_;
      TangentialContactModel   tm(m, s, v);
      const TangentialSolution ts = tm.solve();
      const Table t = tangential_profile(tm, ts, s);
      const std::string stem = fmt::format("distribution_v{:g}", vbar);
      write_csv(path(stem + ".csv"), t);
      write_plot(path(stem + "_forces.png"),
                 {fmt::format("Contact forces at v_r/[v_r] = {:g} (Figs. 8, 11)", vbar), "x / lambda", "F / [p]",
                  {{&t, "x_m", "normal_force_n_m", "F_N", 1 / m.wavelength(), 1 / d_.pressure_scale},
                   {&t, "x_m", "tangential_force_n_m", "F_T", 1 / m.wavelength(), 1 / d_.pressure_scale}},
                  ""});
      write_plot(path(stem + "_velocities.png"),
                 {fmt::format("Surface velocities at v_r/[v_r] = {:g} (Fig. 9)", vbar), "x / lambda", "v / [v_r]",
                  {{&t, "x_m", "stator_velocity_m_s", "stator surface", 1 / m.wavelength(), 1 / speed_scale_},
                   {&t, "x_m", "layer_velocity_m_s", "layer surface", 1 / m.wavelength(), 1 / speed_scale_}},
                  ""});
      speeds.push_back({{"rotor_speed_nondim", vbar}, {"rotor_speed_m_s", v}, {"motor_force_n", ts.motor_force},
                        {"transition_points_m", ts.transition_points}, {"zones", zones_json(ts)}});
    }
    // Fig. 10: F_T for several tangential stiffnesses at the first rotor speed
    std::vector<std::string> cols{"x_m"};
    for (double f : q.tangential_stiffness_factors)
      cols.push_back(fmt::format("tangential_force_kx_{:g}", f));
    Table t(cols);
    std::vector<NormalContactModel> models;
    std::vector<TangentialSolution> sols;
    std::vector<TangentialContactModel> tms;
    json kx = json::array();
    const double v = q.rotor_speeds_nondim.front() * speed_scale_;
    for (double f : q.tangential_stiffness_factors)
    {
      Scene sc = scene_;
      sc.motor.layer.tangential_stiffness_factor = f;
      models.emplace_back(sc, n_);
    }
    for (auto &mm : models)
    {
      tms.emplace_back(mm, s, v);
      sols.push_back(tms.back().solve());
      kx.push_back({{"factor", mm.scene().motor.layer.tangential_stiffness_factor},
                    {"motor_force_n", sols.back().motor_force},
                    {"zones", zones_json(sols.back())}});
    }
    for (int i = 0; i < 801; ++i)
    {
      const double x = s.c - (s.b + s.c) * i / 800.0;
      std::vector<double> row{x};
      for (std::size_t j = 0; j < sols.size(); ++j)
        row.push_back(tms[j].tangential_force(sols[j], x));
      t.add(row);
    }
    write_csv(path("tangential_stiffness.csv"), t);
    Plot p{"Tangential force for several k_x/k_x0 (Fig. 10)", "x / lambda", "F_T / [p]", {}, ""};
    for (std::size_t j = 0; j < sols.size(); ++j)
      p.curves.push_back({&t, "x_m", cols[j + 1], cols[j + 1], 1 / m.wavelength(), 1 / d_.pressure_scale});
    write_plot(path("tangential_stiffness.png"), p);
    return json{{"speeds", speeds}, {"tangential_stiffness", kx}};
  }

  json families()
  {
    const auto &q = *scene_.studies.speed_force_families;
    json out;
    auto family = [&](const std::string &name, const std::string &title, const std::vector<double> &values,
                      const std::function<void(Scene &, double)> &apply, const std::string &unit, double unit_scale) {
      std::vector<Table> tables;
      json cases = json::array();
      for (double v : values)
      {
        Scene sc = scene_;
        apply(sc, v);
        const SpeedForceCurve c = speed_force_curve(sc, n_, 60, 1.05);
        tables.push_back(c.points);
        cases.push_back({{"value", v}, {"stall_force_n", c.stall_force_n}, {"drives_at_stall", c.drives_at_stall},
                         {"no_load_speed_m_s", c.drives_at_stall ? json(c.no_load_speed_m_s) : json(nullptr)}});
      }
      std::vector<std::string> cols;
      for (double v : values)
      {
        cols.push_back(fmt::format("rotor_speed_m_s_{:g}", v));
        cols.push_back(fmt::format("motor_force_n_{:g}", v));
      }
      Table t(cols);
      for (std::size_t i = 0; i < tables.front().rows.size(); ++i)
      {
        std::vector<double> row;
        for (const auto &tb : tables)
        {
          row.push_back(tb.rows[i][0]);
          row.push_back(tb.rows[i][1]);
        }
        t.add(row);
      }
      write_csv(path("speed_force_" + name + ".csv"), t);
      Plot p{title, "F_motor / F_axial", "v_r / [v_r]", {}, ""};
      for (std::size_t j = 0; j < values.size(); ++j)
        p.curves.push_back({&tables[j], "motor_force_n", "rotor_speed_m_s",
                            fmt::format("{:g} {}", values[j] * unit_scale, unit), 1 / d_.force_scale, 1 / speed_scale_});
      write_plot(path("speed_force_" + name + ".png"), p);
      out[name] = cases;
    };
    family("stator_amplitude", "Speed-force for several stator amplitudes (Fig. 12)", q.stator_amplitudes_m,
           [](Scene &s, double v) { s.operating_point.stator_amplitude_m = v; s.operating_point.moment_amplitude_n.reset(); },
           "um", 1e6);
    family("axial_force", "Speed-force for several axial forces (Fig. 13)", q.axial_forces_n,
           [](Scene &s, double v) { s.motor.axial_force_n = v; }, "N", 1.0);
    family("layer_height", "Speed-force for several layer heights (Fig. 14)", q.layer_heights_m,
           [](Scene &s, double v) { s.motor.layer.height_m = v; }, "mm", 1e3);
    family("rotor_height", "Speed-force for several rotor heights, flexible rotor (Fig. 15)", q.rotor_heights_m,
           [](Scene &s, double v) { s.motor.rotor.height_m = v; s.motor.rotor.rigid = false; }, "mm", 1e3);
    return out;
  }

  json convergence()
  {
    const auto &q = *scene_.studies.convergence;
    // quantities: contact boundaries, stator peak, no-load speed and the motor force at
    // 3/4 of the no-load speed, each against a run with reference_harmonics
    auto measure = [&](int n) {
      const auto t0 = Clock::now();
      NormalContactModel   m(scene_, n);
      const NormalSolution s = m.solve();
      auto force = [&](double v) { return TangentialContactModel(m, s, v).solve().motor_force; };
      const double v_nl = no_load_speed(force, -speed_scale_);
      const double f34  = force(0.75 * v_nl);
      double peak = 0.0;
      for (int i = 0; i < 2001; ++i)
        peak = std::max(peak, m.stator(s, m.wavelength() * (i / 2000.0 - 0.5)));
      return std::make_pair(std::vector<double>{s.b, s.c, peak, v_nl, f34}, seconds_since(t0));
    };
    const std::vector<std::string> names{"b_m", "c_m", "stator_peak_m", "no_load_speed_m_s", "motor_force_at_3_4_no_load_n"};
    const auto reference = measure(q.reference_harmonics).first;
    json out;
    Table t({"harmonics", "error_b", "error_c", "error_peak", "error_no_load_speed", "error_motor_force", "wall_time_s"});
    std::vector<std::vector<double>> errors(names.size());
    std::vector<double> ns;
    for (int n : q.harmonics)
    {
      auto [vals, time] = measure(n);
      std::vector<double> row{double(n)};
      for (std::size_t i = 0; i < names.size(); ++i)
      {
        const double e = std::abs(vals[i] - reference[i]) / std::abs(reference[i]);
        row.push_back(e);
        errors[i].push_back(e);
        out[names[i]].push_back({{"resolution", n}, {"error", e}, {"wall_time_s", time}, {"value", vals[i]}});
      }
      row.push_back(time);
      ns.push_back(n);
      t.add(row);
    }
    // observed order: least-squares slope of log(error) over log(N), where the error is above round-off
    json rates;
    for (std::size_t i = 0; i < names.size(); ++i)
    {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      int    cnt = 0;
      for (std::size_t j = 0; j < ns.size(); ++j)
        if (errors[i][j] > 1e-12)
        {
          const double x = std::log(ns[j]), y = std::log(errors[i][j]);
          sx += x; sy += y; sxx += x * x; sxy += x * y; ++cnt;
        }
      rates[names[i]] = cnt >= 2 ? json(-(cnt * sxy - sx * sy) / (cnt * sxx - sx * sx)) : json(nullptr);
    }
    write_csv(path("convergence_harmonics.csv"), t);
    write_plot(path("convergence_harmonics.png"),
               {"Reduced model: relative error vs number of harmonics N", "N", "relative error",
                {{&t, "harmonics", "error_b", "b", 1, 1, "linespoints"},
                 {&t, "harmonics", "error_c", "c", 1, 1, "linespoints"},
                 {&t, "harmonics", "error_no_load_speed", "no-load speed", 1, 1, "linespoints"},
                 {&t, "harmonics", "error_motor_force", "F_motor at 3/4 no-load", 1, 1, "linespoints"}},
                "set logscale xy"});
    write_plot(path("work_precision_reduced.png"),
               {"Reduced model: error vs wall time", "wall time [s]", "relative error",
                {{&t, "wall_time_s", "error_c", "c", 1, 1, "linespoints"},
                 {&t, "wall_time_s", "error_no_load_speed", "no-load speed", 1, 1, "linespoints"}},
                "set logscale xy"});
    out["observed_order"]      = rates;
    out["reference_harmonics"] = q.reference_harmonics;
    return out;
  }

  json coupling()
  {
    // The paper's decoupling assumption (Sec. 3.2): compare with the coupled fixed point at 3/4
    // of the decoupled no-load speed.
    Scene dec = scene_, cpl = scene_;
    dec.reduced->coupled = false;
    cpl.reduced->coupled = true;
    const SpeedForceCurve a = speed_force_curve(dec, n_, 11, 1.0);
    const SpeedForceCurve b = speed_force_curve(cpl, n_, 11, 1.0);
    const double v = 0.75 * a.no_load_speed_m_s;
    const OperatingPointResult ra = solve_operating_point(dec, n_, v);
    const OperatingPointResult rb = solve_operating_point(cpl, n_, v);
    return json{{"rotor_speed_m_s", v},
                {"decoupled", {{"b_m", ra.normal.b}, {"c_m", ra.normal.c}, {"motor_force_n", ra.tangential.motor_force},
                               {"stall_force_n", a.stall_force_n}, {"no_load_speed_m_s", a.no_load_speed_m_s}}},
                {"coupled", {{"b_m", rb.normal.b}, {"c_m", rb.normal.c}, {"motor_force_n", rb.tangential.motor_force},
                             {"stall_force_n", b.stall_force_n}, {"no_load_speed_m_s", b.no_load_speed_m_s},
                             {"fixed_point_iterations", rb.coupling_iterations}}}};
  }

  Scene       scene_;
  std::string out_;
  bool        show_;
  int         n_;
  Derived     d_;
  double      speed_scale_ = 0.47;
  std::string speed_source_ = "paper";
};
} // namespace

std::vector<std::string> studies_run()
{
  return {"normal_contact", "reference_state", "speed_force", "resonance", "alpha_vs_amplitude",
          "rotor_deformation", "distributions", "speed_force_families", "convergence", "coupling"};
}

json run_reduced_studies(const Scene &scene, const std::string &out_dir, const bool show_progress)
{
  if (!scene.reduced)
    throw SceneError(scene.source_file + ": the scene does not name models.reduced");
  Runner r(scene, out_dir, show_progress);
  return r.run();
}
} // namespace usm::reduced

// The reduced model's studies of the contact zone's state: the operating point (Sec. 3.3), the
// contact fraction against the amplitude (Fig. 6), the rotor's deformation (Fig. 7) and the force
// and velocity distributions (Figs. 8-11).
#include "study_sections.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace usm::reduced::study
{
namespace
{
std::vector<double> to_vector(const Eigen::VectorXd &v) { return {v.data(), v.data() + v.size()}; }

json normal_section(const NormalContactModel &m, const NormalSolution &s)
{
  const int    n    = s.harmonics();
  const double peak = m.stator_peak(s);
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
} // namespace

json normal_contact_section(const Run &run)
{
  NormalContactModel   m(run.scene, run.harmonics);
  const NormalSolution s = m.solve();
  const Table          t = normal_profile(m, s);
  write_csv(run.path("normal_contact.csv"), t);
  write_plot(run.path("normal_force.png"),
             {"Normal contact force", "x / lambda", "F_N / [p]",
              {{&t, "x_m", "normal_force_n_m", "reduced", 1 / m.wavelength(), 1 / run.derived.pressure_scale}}, ""});
  json j = normal_section(m, s);
  if (!s.full_contact)
  {
    TangentialContactModel   tm(m, s, run.scene.operating_point.rotor_speed_m_s);
    const TangentialSolution ts = tm.solve();
    const Table              tt = tangential_profile(tm, ts, s);
    write_csv(run.path("tangential_contact.csv"), tt);
    j["tangential"] = {{"rotor_speed_m_s", run.scene.operating_point.rotor_speed_m_s},
                       {"motor_force_n", ts.motor_force},
                       {"transition_points_m", ts.transition_points},
                       {"zones", zones_json(ts)}};
  }
  return j;
}

json alpha_vs_amplitude_section(const Run &run)
{
  const auto &q = *run.scene.studies.alpha_vs_amplitude;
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
      Scene sc = run.scene;
      sc.motor.layer.normal_damping_factor = q.damping_factors[j];
      NormalContactModel m(sc, run.harmonics);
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
  write_csv(run.path("alpha_vs_amplitude.csv"), t);
  Plot p{"Contact fraction vs stator amplitude (Fig. 6)", "stator amplitude [um]", "alpha", {}, "set yrange [0:1]"};
  for (std::size_t j = 0; j < q.damping_factors.size(); ++j)
    p.curves.push_back({&t, "stator_amplitude_m", cols[j + 1], fmt::format("d_z/d_z0 = {:g}", q.damping_factors[j]), 1e6, 1.0});
  write_plot(run.path("alpha_vs_amplitude.png"), p);
  return json{{"file", "alpha_vs_amplitude.csv"}, {"damping_factors", q.damping_factors}};
}

json rotor_deformation_section(const Run &run)
{
  const auto &q = *run.scene.studies.rotor_deformation;
  std::vector<std::string> cols{"x_m", "stator_m"};
  for (double h : q.rotor_heights_m)
    cols.push_back(fmt::format("rotor_hr_{:g}mm", h * 1e3));
  Table t(cols);
  json  cases = json::array();
  std::vector<NormalSolution> sols;
  std::vector<NormalContactModel> models;
  for (double h : q.rotor_heights_m)
  {
    Scene sc = run.scene;
    sc.motor.rotor.rigid    = false;
    sc.motor.rotor.height_m = h;
    models.emplace_back(sc, run.harmonics);
    sols.push_back(models.back().solve());
    cases.push_back({{"rotor_height_m", h}, {"b_m", sols.back().b}, {"c_m", sols.back().c},
                     {"alpha", sols.back().alpha(run.scene.motor.wavelength_m)}, {"rotor_mean_m", sols.back().w_r0}});
  }
  const double lambda = run.scene.motor.wavelength_m;
  for (int i = 0; i < 401; ++i)
  {
    const double x = lambda * (i / 400.0 - 0.5);
    std::vector<double> row{x, models[0].stator(sols[0], x)};
    for (std::size_t j = 0; j < sols.size(); ++j)
      row.push_back(models[j].rotor(sols[j], x));
    t.add(row);
  }
  write_csv(run.path("rotor_deformation.csv"), t);
  Plot p{"Rotor deformation for several rotor heights (Fig. 7)", "x / lambda", "w [um]", {}, ""};
  for (std::size_t j = 0; j < sols.size(); ++j)
    p.curves.push_back({&t, "x_m", cols[j + 2], cols[j + 2], 1 / lambda, 1e6});
  write_plot(run.path("rotor_deformation.png"), p);
  return json{{"cases", cases}};
}

json distributions_section(const Run &run)
{
  const auto &q = *run.scene.studies.distributions;
  NormalContactModel   m(run.scene, run.harmonics);
  const NormalSolution s = m.solve();
  json speeds = json::array();
  for (double vbar : q.rotor_speeds_nondim)
  {
    const double v = vbar * run.speed_scale;
    TangentialContactModel   tm(m, s, v);
    const TangentialSolution ts = tm.solve();
    const Table t = tangential_profile(tm, ts, s);
    const std::string stem = fmt::format("distribution_v{:g}", vbar);
    write_csv(run.path(stem + ".csv"), t);
    write_plot(run.path(stem + "_forces.png"),
               {fmt::format("Contact forces at v_r/[v_r] = {:g} (Figs. 8, 11)", vbar), "x / lambda", "F / [p]",
                {{&t, "x_m", "normal_force_n_m", "F_N", 1 / m.wavelength(), 1 / run.derived.pressure_scale},
                 {&t, "x_m", "tangential_force_n_m", "F_T", 1 / m.wavelength(), 1 / run.derived.pressure_scale}},
                ""});
    write_plot(run.path(stem + "_velocities.png"),
               {fmt::format("Surface velocities at v_r/[v_r] = {:g} (Fig. 9)", vbar), "x / lambda", "v / [v_r]",
                {{&t, "x_m", "stator_velocity_m_s", "stator surface", 1 / m.wavelength(), 1 / run.speed_scale},
                 {&t, "x_m", "layer_velocity_m_s", "layer surface", 1 / m.wavelength(), 1 / run.speed_scale}},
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
  const double v = q.rotor_speeds_nondim.front() * run.speed_scale;
  for (double f : q.tangential_stiffness_factors)
  {
    Scene sc = run.scene;
    sc.motor.layer.tangential_stiffness_factor = f;
    models.emplace_back(sc, run.harmonics);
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
  write_csv(run.path("tangential_stiffness.csv"), t);
  Plot p{"Tangential force for several k_x/k_x0 (Fig. 10)", "x / lambda", "F_T / [p]", {}, ""};
  for (std::size_t j = 0; j < sols.size(); ++j)
    p.curves.push_back({&t, "x_m", cols[j + 1], cols[j + 1], 1 / m.wavelength(), 1 / run.derived.pressure_scale});
  write_plot(run.path("tangential_stiffness.png"), p);
  return json{{"speeds", speeds}, {"tangential_stiffness", kx}};
}
} // namespace usm::reduced::study

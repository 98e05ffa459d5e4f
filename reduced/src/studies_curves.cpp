// The reduced model's curves and families: the speed-force characteristic, the nonlinear resonance
// (Fig. 5), the speed-force families of Figs. 12-15, the convergence in N and the decoupling check.
#include "study_sections.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>

namespace usm::reduced::study
{
json speed_force_section(const Run &run)
{
  const auto &q = *run.scene.studies.speed_force;
  const SpeedForceCurve c = speed_force_curve(run.scene, run.harmonics, q.points, q.beyond_no_load);
  write_csv(run.path("speed_force.csv"), c.points);
  write_plot(run.path("speed_force.png"),
             {"Speed-force characteristic", "F_motor / F_axial", "v_r / [v_r]",
              {{&c.points, "motor_force_n", "rotor_speed_m_s", "reduced", 1 / run.derived.force_scale, 1 / run.speed_scale}}, ""});
  json pts = json::array();
  for (const auto &r : c.points.rows)
    pts.push_back({{"rotor_speed_m_s", r[0]}, {"motor_force_n", r[1]}});
  return json{{"stall_force_n", c.stall_force_n}, {"no_load_speed_m_s", c.no_load_speed_m_s}, {"points", pts}};
}

json resonance_section(const Run &run)
{
  const auto &q = *run.scene.studies.resonance;
  const ResonanceCurve c = resonance_curve(run.scene, run.harmonics, q.frequency_min_hz, q.frequency_max_hz, q.max_steps, q.step, run.show);
  write_csv(run.path("resonance.csv"), c.partial);
  write_csv(run.path("resonance_full_contact.csv"), c.full);
  std::vector<Table> traces(c.trace_names.size(), Table(c.partial.columns));
  for (const auto &r : c.partial.rows)
    traces[static_cast<std::size_t>(r[0])].add(r);
  const double ymax = 4e6 * run.scene.operating_point.stator_amplitude_m.value_or(2e-6);
  Plot pa{"Nonlinear resonance at fixed M_hat (Fig. 5)", "f [kHz]", "stator amplitude [um]", {},
          fmt::format("set yrange [0:{:g}]", ymax)};
  Plot pb{"Contact fraction along the resonance curve", "f [kHz]", "alpha", {}, "set yrange [0:1]"};
  for (std::size_t i = 0; i < traces.size(); ++i)
  {
    pa.curves.push_back({&traces[i], "frequency_hz", "stator_amplitude_m", c.trace_names[i], 1e-3, 1e6});
    pb.curves.push_back({&traces[i], "frequency_hz", "alpha", c.trace_names[i], 1e-3, 1.0});
  }
  pa.curves.push_back({&c.full, "frequency_hz", "stator_amplitude_m", "full contact (alpha = 1)", 1e-3, 1e6});
  write_plot(run.path("resonance.png"), pa);
  write_plot(run.path("resonance_alpha.png"), pb);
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

json families_section(const Run &run)
{
  const auto &q = *run.scene.studies.speed_force_families;
  json out;
  auto family = [&](const std::string &name, const std::string &title, const std::vector<double> &values,
                    const std::function<void(Scene &, double)> &apply, const std::string &unit, double unit_scale) {
    std::vector<Table> tables;
    json cases = json::array();
    for (double v : values)
    {
      Scene sc = run.scene;
      apply(sc, v);
      const SpeedForceCurve c = speed_force_curve(sc, run.harmonics, 60, 1.05);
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
    write_csv(run.path("speed_force_" + name + ".csv"), t);
    Plot p{title, "F_motor / F_axial", "v_r / [v_r]", {}, ""};
    for (std::size_t j = 0; j < values.size(); ++j)
      p.curves.push_back({&tables[j], "motor_force_n", "rotor_speed_m_s",
                          fmt::format("{:g} {}", values[j] * unit_scale, unit), 1 / run.derived.force_scale, 1 / run.speed_scale});
    write_plot(run.path("speed_force_" + name + ".png"), p);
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

json convergence_section(const Run &run)
{
  const auto &q = *run.scene.studies.convergence;
  // quantities: contact boundaries, stator peak, no-load speed and the motor force at
  // 3/4 of the no-load speed, each against a run with reference_harmonics
  auto measure = [&](int n) {
    const auto t0 = Clock::now();
    NormalContactModel   m(run.scene, n);
    const NormalSolution s = m.solve();
    auto force = [&](double v) { return TangentialContactModel(m, s, v).solve().motor_force; };
    const double v_nl = no_load_speed(force, -run.speed_scale);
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
  write_csv(run.path("convergence_harmonics.csv"), t);
  write_plot(run.path("convergence_harmonics.png"),
             {"Reduced model: relative error vs number of harmonics N", "N", "relative error",
              {{&t, "harmonics", "error_b", "b", 1, 1, "linespoints"},
               {&t, "harmonics", "error_c", "c", 1, 1, "linespoints"},
               {&t, "harmonics", "error_no_load_speed", "no-load speed", 1, 1, "linespoints"},
               {&t, "harmonics", "error_motor_force", "F_motor at 3/4 no-load", 1, 1, "linespoints"}},
              "set logscale xy"});
  write_plot(run.path("work_precision_reduced.png"),
             {"Reduced model: error vs wall time", "wall time [s]", "relative error",
              {{&t, "wall_time_s", "error_c", "c", 1, 1, "linespoints"},
               {&t, "wall_time_s", "error_no_load_speed", "no-load speed", 1, 1, "linespoints"}},
              "set logscale xy"});
  out["observed_order"]      = rates;
  out["reference_harmonics"] = q.reference_harmonics;
  return out;
}

json coupling_section(const Run &run)
{
  // The paper's decoupling assumption (Sec. 3.2): compare with the coupled fixed point at 3/4
  // of the decoupled no-load speed.
  Scene dec = run.scene, cpl = run.scene;
  dec.reduced->coupled = false;
  cpl.reduced->coupled = true;
  const SpeedForceCurve a = speed_force_curve(dec, run.harmonics, 11, 1.0);
  const SpeedForceCurve b = speed_force_curve(cpl, run.harmonics, 11, 1.0);
  const double v = 0.75 * a.no_load_speed_m_s;
  const OperatingPointResult ra = solve_operating_point(dec, run.harmonics, v);
  const OperatingPointResult rb = solve_operating_point(cpl, run.harmonics, v);
  return json{{"rotor_speed_m_s", v},
              {"decoupled", {{"b_m", ra.normal.b}, {"c_m", ra.normal.c}, {"motor_force_n", ra.tangential.motor_force},
                             {"stall_force_n", a.stall_force_n}, {"no_load_speed_m_s", a.no_load_speed_m_s}}},
              {"coupled", {{"b_m", rb.normal.b}, {"c_m", rb.normal.c}, {"motor_force_n", rb.tangential.motor_force},
                           {"stall_force_n", b.stall_force_n}, {"no_load_speed_m_s", b.no_load_speed_m_s},
                           {"fixed_point_iterations", rb.coupling_iterations}}}};
}
} // namespace usm::reduced::study

// The decomposition's rows: the reduced and FE rows as the programs' own studies compute them,
// each row's error bars from its own family (truncation or mesh), and the deltas between rows.
#include "decomposition_rows.h"
#include <usm/compare/error_estimates.hpp>
#include "harness_support.h"
#include <usm/exit_status.hpp>
#include <usm/reduced/studies.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <new>

namespace usm::compare
{
using nlohmann::json;
using support::Clock;
using support::seconds_since;

namespace decomposition_rows
{
const std::vector<std::string> &quantities()
{
  static const std::vector<std::string> q{"alpha",         "b_m",          "c_m", "moment_amplitude_n",
                                          "stall_force_n", "no_load_speed_m_s", "stator_surface_speed_peak_m_s"};
  return q;
}

json blank_row()
{
  json r{{"converged", false}, {"failure", ""}};
  for (const auto &q : quantities())
    r[q] = nullptr;
  return r;
}

RowFamily row_family(const DecompositionStep &st, const std::string &kind)
{
  RowFamily f;
  const Scene &s = st.scene;
  if (st.model == "reduced")
  {
    // Fourier truncation, as reduced_error_estimates: N, 2N, 4N, the row being N
    const int n = s.reduced->harmonics;
    for (int level = 0; level < 3; ++level)
    {
      f.members.push_back(s);
      f.members.back().reduced->harmonics = n << level;
    }
    f.description = fmt::format("N = {}, {}, {}", n, 2 * n, 4 * n);
    return f;
  }
  // The coarsened family is trusted only where its coarsest member is no coarser than the FE
  // convergence study's coarsest level (16 cells per wavelength, 4 through the stator), where
  // the estimates were checked against much finer meshes. Below that it was seen to fail: on 32 x
  // 16 its c bar (observed order 8.4 from a pre-asymptotic 8 x 4 member) was half the difference
  // to 64 x 32. Such a row takes the bracketing family instead.
  const bool coarse_enough = s.fem->cells_per_wavelength >= 4 * 16 && s.fem->stator_cells_through_height >= 4 * 4;
  try
  {
    if (kind == "bracketing" || !coarse_enough)
      f.members = {coarsened_fem_mesh(s, 1), s, refined_fem_mesh(s, 1)}, f.reported = 1;
    else
      f.members = {coarsened_fem_mesh(s, 2), coarsened_fem_mesh(s, 1), s}, f.reported = 2;
  }
  catch (const SceneError &e)
  {
    f.unavailable = e.what();
    f.members.clear();
    return f;
  }
  for (std::size_t i = 0; i < f.members.size(); ++i)
    f.description += fmt::format("{}{}x{}{}", i ? ", " : "", f.members[i].fem->cells_per_wavelength,
                                 f.members[i].fem->stator_cells_through_height, i == f.reported ? " (the row)" : "");
  f.description = fmt::format("p{} ", s.fem->degree) + f.description +
                  (kind != "bracketing" && !coarse_enough ? " (bracketing: coarsened by 4 would leave fewer than 16 x 4 cells)" : "");
  return f;
}

#ifdef USM_HAVE_FEM_MODAL
Scene recorded_calibration(const Scene &s, const double target_hz, json entry, json &records)
{
  const auto              t0 = Clock::now();
  fem::ModulusCalibration c{};
  entry["mesh"] = fem_mesh_name(s);
  try
  {
    Scene calibrated = fem::with_calibrated_modulus(s, target_hz, &c);
    entry.update({{"modulus_factor", c.factor}, {"target_hz", c.target_hz}, {"achieved_hz", c.achieved_hz},
                  {"cell_solves", c.iterations}, {"wall_time_s", seconds_since(t0)}});
    records.push_back(entry);
    return calibrated;
  }
  catch (const std::exception &e)
  {
    entry["failure"] = e.what();
    records.push_back(entry);
    throw;
  }
}
#endif

void calibrate_row_family(DecompositionStep &step, const std::string &kind, const std::function<double(const Scene &)> &factor_on_mesh)
{
  step.family_modulus_factors.clear();
  if (step.model != "fem" || !step.calibrated_modulus || kind == "none" || !std::isfinite(step.scene.motor.stator.modulus_factor))
    return;
  const RowFamily f = row_family(step, kind);
  if (!f.unavailable.empty())
    return; // no family, no bar (add_error_bars says why)
  for (std::size_t i = 0; i < f.members.size(); ++i)
  {
    double factor = step.scene.motor.stator.modulus_factor;
    if (i != f.reported)
      try
      {
        factor = factor_on_mesh(f.members[i]);
      }
      catch (const std::exception &e)
      {
        if (support::ends_the_harness_run(e))
          throw;
        factor = NAN;
      }
    step.family_modulus_factors.push_back(factor);
  }
}
} // namespace decomposition_rows

namespace
{
using support::num;
using namespace decomposition_rows;

/// A row's frame: blank, timed (wall and processor time), and a failure inside `body` recorded as
/// the row's with the part that was being solved (`part`, set by the body as it goes).
template <class Body>
json timed_row(json r, Body &&body)
{
  const auto  t0   = Clock::now();
  const double c0  = thread_cpu_seconds();
  std::string part = "normal contact";
  try
  {
    body(r, part);
  }
  catch (const std::exception &e)
  {
    if (support::ends_the_harness_run(e))
      throw;
    r["failure"] = part + ": " + e.what();
  }
  r["wall_time_s"] = seconds_since(t0);
  r["cpu_time_s"]  = thread_cpu_seconds() - c0;
  return r;
}

/// As the reduced model's normal_contact and speed_force studies compute them (run_reduced_studies).
json reduced_row(const Scene &s)
{
  const int n    = s.reduced->harmonics;
  json      row  = blank_row();
  row["harmonics"] = n;
  return timed_row(row, [&](json &r, std::string &part) {
    const reduced::NormalContactModel m(s, n);
    const reduced::NormalSolution     sol = m.solve();
    r["alpha"]              = sol.alpha(m.wavelength());
    r["b_m"]                = sol.b;
    r["c_m"]                = sol.c;
    r["moment_amplitude_n"] = sol.moment_amplitude;
    if (!sol.full_contact)
    {
      // the beam's surface speed (h_s/2) v_w w_s'' (eq. 12) with all its harmonics; its largest
      // value over the wavelength, as the FE takes the largest -v_w du_x/dx on the stator top
      const reduced::TangentialContactModel t(m, sol, 0.0);
      double peak = -INFINITY;
      const int samples = 64 * n + 64;
      for (int i = 0; i < samples; ++i)
        peak = std::max(peak, t.stator_surface_velocity(m.wavelength() * (double(i) / samples - 0.5)));
      r["stator_surface_speed_peak_m_s"] = peak;
    }
    part = "speed-force";
    // stall force and no-load root do not depend on the number of curve points (speed_force_curve)
    const reduced::SpeedForceCurve c = reduced::speed_force_curve(s, n, 2, 1.0);
    r["stall_force_n"]     = c.stall_force_n;
    r["no_load_speed_m_s"] = num(c.drives_at_stall ? c.no_load_speed_m_s : NAN);
    r["drives_at_stall"]   = c.drives_at_stall;
    r["converged"]         = true;
  });
}

#ifdef USM_HAVE_FEM_PLANAR
/// As the harness's FE normal_contact and speed_force studies compute them (SceneRun::run_fem):
/// normal contact at the scene's rotor speed, then stall and no-load speed by continuation in v_r.
json fem_row(const Scene &s)
{
  json row                    = blank_row();
  row["cells_per_wavelength"] = s.fem->cells_per_wavelength;
  row["degree"]               = s.fem->degree;
  return timed_row(row, [&](json &r, std::string &part) {
    fem::SolveOptions o;
    o.verbose = false;
    const fem::NormalContactResult n = fem::normal_contact_study(s, o);
    r["n_dofs"] = n.n_dofs;
    if (!n.converged)
      r["failure"] = part + ": " + n.failure;
    else
    {
      r["alpha"]              = n.alpha;
      r["b_m"]                = n.b_m;
      r["c_m"]                = n.c_m;
      r["moment_amplitude_n"] = n.moment_amplitude_n;
      part                    = "speed-force";
      // stall and no-load speed do not depend on the number of curve points (solve_speed_force);
      // two points as the harness's rotor_switched block
      const fem::SpeedForceResult sf = fem::speed_force_study(s, o, 2, 1.0);
      r["solves"] = 1 + sf.solves;
      if (!sf.converged)
        r["failure"] = part + ": " + sf.failure;
      else
      {
        const auto &stall = sf.points.front(); // v_r = 0
        r["stall_force_n"]                 = sf.stall_force_n;
        r["no_load_speed_m_s"]             = num(sf.drives_at_stall ? sf.no_load_speed_m_s : NAN);
        r["drives_at_stall"]               = sf.drives_at_stall;
        r["stator_surface_speed_peak_m_s"] = stall.tangential.stator_surface_speed_peak_m_s;
        r["beam_surface_speed_peak_m_s"]   = stall.tangential.beam_surface_speed_peak_m_s;
        // with F_T fed back the zone at stall moves off the normal-contact zone above
        r["alpha_at_stall"] = stall.alpha;
        r["converged"]      = true;
      }
    }
  });
}
#endif


#ifdef USM_HAVE_FEM_PLANAR
/// A calibrated row's FE model is "the strip whose free k-mode lies on the target" on every mesh,
/// so its error has two parts: the strip's at the row's factor (the family holding that factor, in
/// `estimates`) and the calibration's own mesh error carried by the row's sensitivity to the
/// factor, |dq/df| e_f. e_f is the bar of the factor family calibrated on the members' meshes
/// (calibrate_row_family), estimated at the eigenvalue's formal order 2p (the factor matches a
/// frequency; observed 3.7-4.1 on the reference stator); dq/df a one-sided difference of the row
/// solved again at f (1 + 1e-4). A family calibrated on every member and estimated as one (stop
/// 30's first version) gave bars 25-270 times the error against 256 x 64: its coarse member mixes
/// the calibration's order 4 with the strip's lower one. Where a part is unknown (a member's
/// calibration failed, the sensitivity solve failed) the bars are absent.
void add_calibration_error(json &row, json &estimates, const DecompositionStep &st, const RowFamily &f)
{
  const double factor = st.scene.motor.stator.modulus_factor, step = 1e-4 * factor;
  const json   e      = estimate_json(st.family_modulus_factors, f.description, f.reported,
                                      fe_estimate_settings(FeQuantity::eigenvalue, st.scene.fem->degree));
  const double e_f    = e["error_estimate"].is_number() ? e["error_estimate"].get<double>() : NAN;
  json calibration{{"factor_estimate", e}, {"factor_step", step}};
  json moved = blank_row();
  if (std::isfinite(e_f))
  {
    Scene s = st.scene;
    s.motor.stator.modulus_factor = factor * (1 + 1e-4);
    moved = fem_row(s);
  }
  else
    calibration["failure"] = "the modulus calibration failed on a member's mesh";
  if (std::isfinite(e_f) && !moved.value("converged", false))
    calibration["failure"] = "the row at the moved factor: " + moved.value("failure", std::string());
  calibration["sensitivity"] = json::object();
  for (const auto &q : quantities())
  {
    if (!row[q].is_number())
      continue;
    const double at_moved = moved.value(q, json()).is_number() ? moved[q].get<double>() : NAN;
    calibration["sensitivity"][q] = num(add_calibration_part(estimates[q], row[q].get<double>(), at_moved, step, e_f));
    row[q + "_error_estimate"]    = estimates[q]["error_estimate"];
  }
  row["member_modulus_factors"] = e["values"];
  row["calibration_error"]      = calibration;
}
#endif

/// Solves the other members of the row's family and writes "<q>_error_estimate" (absolute, as
/// studies.error_estimates) beside every value of the row, with the family in `error_estimates`.
void add_error_bars(json &row, const DecompositionStep &st, const std::string &kind)
{
  if (kind == "none" || !row.value("converged", false))
    return;
  const auto   t0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  const RowFamily f = row_family(st, kind);
  if (!f.unavailable.empty())
  {
    row["error_estimates_failure"] = f.unavailable;
    return;
  }
  // The members hold the row's factor: their family gives the bar of the strip at that factor.
  std::vector<json> members;
  for (std::size_t i = 0; i < f.members.size(); ++i)
  {
    if (i == f.reported)
      members.push_back(row);
    else if (st.model == "reduced")
      members.push_back(reduced_row(f.members[i]));
#ifdef USM_HAVE_FEM_PLANAR
    else
      members.push_back(fem_row(f.members[i]));
#endif
  }
  json estimates = json::object();
  for (const auto &q : quantities())
  {
    if (!row[q].is_number())
      continue;
    std::vector<double> values;
    for (const auto &m : members)
      values.push_back(m.value(q, json()).is_number() ? m[q].get<double>() : NAN);
    estimates[q]                = estimate_json(values, f.description, f.reported);
    row[q + "_error_estimate"]  = estimates[q]["error_estimate"];
  }
#ifdef USM_HAVE_FEM_PLANAR
  if (st.family_modulus_factors.size() == f.members.size())
    add_calibration_error(row, estimates, st, f);
#endif
  row["error_estimates"]            = estimates;
  row["error_estimates_wall_time_s"] = seconds_since(t0);
  row["error_estimates_cpu_time_s"]  = thread_cpu_seconds() - c0;
}
} // namespace

void add_row_deltas(json &row, const json &previous, const std::vector<std::string> &names)
{
  json d = json::object(), dr = json::object(), de = json::object(), resolved = json::object();
  for (const auto &q : names)
  {
    const json &a = row[q], &b = previous[q];
    d[q] = dr[q] = de[q] = resolved[q] = nullptr;
    if (!a.is_number() || !b.is_number())
      continue;
    const double x = a.get<double>(), y = b.get<double>();
    d[q]  = x - y;
    dr[q] = num(support::relative_change(x, y)); // for a negative no-load speed, + is faster
    const json &ea = row.value(q + "_error_estimate", json()), &eb = previous.value(q + "_error_estimate", json());
    if (ea.is_number() && eb.is_number())
    {
      const double bar = ea.get<double>() + eb.get<double>();
      de[q]            = bar;
      resolved[q]      = std::abs(x - y) > bar;
    }
  }
  row["delta"]                = d;
  row["delta_relative"]       = dr;
  row["delta_error_estimate"] = de;
  row["delta_resolved"]       = resolved;
}

json solve_decomposition_row(const DecompositionStep &st, const std::string &error_bars)
{
  json r;
  if (st.model == "reduced")
    r = reduced_row(st.scene);
#ifdef USM_HAVE_FEM_PLANAR
  else
    r = fem_row(st.scene);
#else
  else
  {
    r = blank_row();
    r["failure"] = "this build has no FE planar model";
  }
#endif
  if (r.value("converged", false) && error_bars != "none")
    add_error_bars(r, st, error_bars);
  return r;
}
} // namespace usm::compare

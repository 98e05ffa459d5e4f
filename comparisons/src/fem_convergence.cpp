// FE convergence study with every direction refined together (see fem_convergence.hpp).
#include <usm/compare/fem_convergence.hpp>
#include "harness_support.h"
#include <usm/convergence.hpp>
#include <usm/results.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace usm::compare
{
using nlohmann::json;
namespace
{
using support::Clock;
using support::num;
using support::seconds_since;

/// The quantities of the study and the order the method should show for each: the contact
/// quantities are limited by the kink of F_N at the zone ends (2 for every degree), eigenvalues
/// converge like h^2p.
struct QuantitySpec
{
  const char *key;
  bool        frequency;
};
const std::vector<QuantitySpec> quantities{{"alpha", false},          {"b_m", false},           {"c_m", false},
                                           {"moment_amplitude_n", false}, {"stator_peak_m", false}, {"motor_force_n", false},
                                           {"f_free_hz", true},       {"f_full_contact_hz", true}};

struct Run
{
  int                           degree = 0, level = 0, cells = 0, stator_cells = 0;
  double                        dofs = NAN, time = NAN, time_tangential = NAN, time_modal = NAN;
  bool                          converged = false;
  std::string                   failure;
  std::map<std::string, double> v;
};
#ifdef USM_HAVE_FEM_PLANAR
/// One member of the study: the normal-contact study, the stick/slip probe at probe_speed and the
/// periodic cell's two frequencies on the scene's mesh s.
Run run_level(const Scene &s, const int p, const int level, const double probe_speed, const fem::SolveOptions &options,
              const bool frequencies = true)
{
  Run r;
  r.degree = p, r.level = level, r.cells = s.fem->cells_per_wavelength, r.stator_cells = s.fem->stator_cells_through_height;
  fem::SolveOptions o = options;
  o.verbose           = false;
  o.vtu_file.clear();
  const auto t0 = Clock::now();
  const auto n  = fem::normal_contact_study(s, o);
  r.time      = seconds_since(t0);
  r.dofs      = n.n_dofs;
  r.converged = n.converged;
  r.failure   = n.failure;
  if (n.converged)
    r.v = {{"alpha", n.alpha}, {"b_m", n.b_m}, {"c_m", n.c_m}, {"moment_amplitude_n", n.moment_amplitude_n},
           {"stator_peak_m", n.stator_peak_m}};
  if (n.converged && std::isfinite(probe_speed))
  {
    Scene st                           = s;
    st.operating_point.rotor_speed_m_s = probe_speed;
    const auto t1                      = Clock::now();
    const auto t                       = fem::operating_point_study(st, o);
    if (t.converged)
      r.v["motor_force_n"] = t.tangential.motor_force_n, r.time_tangential = seconds_since(t1);
  }
#ifdef USM_HAVE_FEM_MODAL
  try
  {
    if (!frequencies)
      return r;
    using Partner = fem::PeriodicCellProblem::Partner;
    const auto t2 = Clock::now();
    r.v["f_free_hz"] = fem::solve_periodic_cell(fem::periodic_cell_problem(s, Partner::none)).frequency_symmetric_hz();
    r.v["f_full_contact_hz"] =
      fem::solve_periodic_cell(fem::periodic_cell_problem(s, s.motor.rotor.rigid ? Partner::rigid : Partner::flexible))
        .frequency_symmetric_hz();
    r.time_modal = seconds_since(t2);
  }
  catch (const std::exception &)
  {
  }
#endif
  return r;
}
#endif

double value(const Run &r, const std::string &k) { return r.v.count(k) ? r.v.at(k) : NAN; }

/// Per degree and quantity: Richardson / GCI from the finest three levels of that degree.
struct Estimates
{
  json                                                       by_degree = json::object();
  std::map<std::pair<int, std::string>, ConvergenceEstimate> est;
  std::map<std::pair<int, std::string>, std::size_t>         first_of_family; ///< run index of the family's first member
};

Estimates estimate_by_degree(const std::vector<Run> &runs, const std::vector<int> &degrees)
{
  Estimates out;
  // per degree and quantity: Richardson / GCI from the finest three levels
  for (int p : degrees)
  {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (runs[i].degree == p)
        members.push_back(i);
    json d = json::object();
    for (const auto &spec : quantities)
    {
      std::vector<double> v;
      for (std::size_t i : members)
        v.push_back(value(runs[i], spec.key));
      if (v.empty() || std::all_of(v.begin(), v.end(), [](double x) { return std::isnan(x); }))
        continue;
      const ConvergenceEstimateSettings s = fe_estimate_settings(spec.frequency ? FeQuantity::eigenvalue : FeQuantity::contact, p);
      const std::size_t k  = v.size() >= 3 ? v.size() - 3 : 0;
      const ConvergenceEstimate e = estimate_discretisation_error({v.begin() + k, v.end()}, 2.0, s);
      out.est[{p, spec.key}]           = e;
      out.first_of_family[{p, spec.key}] = members[k];
      d[spec.key] = {{"behaviour", e.behaviour},        {"observed_order", num(e.observed_order)}, {"formal_order", s.formal_order},
                     {"order_used", num(e.order_used)}, {"safety_factor", num(e.safety_factor)},   {"extrapolated", num(e.extrapolated)},
                     {"finest_error_estimate", num(e.error.empty() ? NAN : e.error.back())}};
    }
    out.by_degree[fmt::format("p{}", p)] = d;
  }
  return out;
}

/// One change against the finest three levels of the study's highest degree: the layer undamped
/// (motor.layer.loss_tangent = 0), the same meshes, normal contact only. With damping the
/// Kelvin-Voigt force F_N = k_z c + d_z dc/dt (eq. 40) jumps to d_z dc/dt > 0 where the layer
/// enters (x = c, compression zero) and falls to zero where it leaves (x = -b) at positive
/// compression; undamped both ends are zeros of c. The rows say whether the damping is what holds
/// b's observed order near 1. `estimates`: the study's own (its damped family, the same three runs).
json undamped_layer_family(const Scene &scene, const StudySettings::FemConvergence &q, const std::vector<Run> &runs,
                           const Estimates &estimates, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                           ,
                           const fem::SolveOptions &options
#endif
)
{
  const int p = q.degrees.empty() ? 0 : q.degrees.back();
  std::vector<const Run *> damped;
  for (const auto &r : runs)
    if (r.degree == p && r.converged)
      damped.push_back(&r);
  if (damped.size() < 3 || !(scene.motor.layer.loss_tangent > 0))
    return nullptr; // no family of three to change, or the scene's layer is undamped already
  damped.erase(damped.begin(), damped.end() - 3);
  const auto t0 = Clock::now();
  std::vector<Run> undamped;
#ifdef USM_HAVE_FEM_PLANAR
  for (const Run *d : damped)
  {
    Scene s                    = convergence_level_scene(scene, q, p, d->level);
    s.motor.layer.loss_tangent = 0;
    undamped.push_back(run_level(s, p, d->level, NAN, options, false));
    if (progress)
      progress(fmt::format("  FE p = {}, {} x {} cells, layer undamped: b = {:.6f} mm", p, undamped.back().cells,
                           undamped.back().stator_cells, 1e3 * value(undamped.back(), "b_m")));
  }
#else
  (void)progress;
#endif
  // the undamped family estimated as the study estimates each degree (its finest three: all three)
  const Estimates undamped_estimates = estimate_by_degree(undamped, {p});
  auto family = [&](const Estimates &e, auto &&run, const char *key) {
    json v = json::array();
    for (std::size_t i = 0; i < damped.size(); ++i)
      v.push_back(num(value(run(i), key)));
    if (!e.est.count({p, key}))
      return json{{"values", v}};
    const ConvergenceEstimate &ce = e.est.at({p, key});
    return json{{"values", v},
                {"behaviour", ce.behaviour},
                {"observed_order", num(ce.observed_order)},
                {"relative_error_estimate", num(ce.error.empty() ? NAN : ce.error.back() / std::abs(value(run(damped.size() - 1), key)))}};
  };
  json quantities_json = json::object(), cells = json::array();
  for (const Run *d : damped)
    cells.push_back({{"cells_per_wavelength", d->cells}, {"stator_cells_through_height", d->stator_cells}});
  for (const char *key : {"alpha", "b_m", "c_m"})
    quantities_json[key] = {
      {"with_damping", family(estimates, [&](std::size_t i) -> const Run & { return *damped[i]; }, key)},
      {"without_damping", family(undamped_estimates, [&](std::size_t i) -> const Run & { return undamped[i]; }, key)}};
  return {{"change", fmt::format("the layer undamped: motor.layer.loss_tangent {:g} -> 0, the same meshes, normal contact only",
                                 scene.motor.layer.loss_tangent)},
          {"degree", p},
          {"meshes", cells},
          {"quantities", quantities_json},
          {"wall_time_s", seconds_since(t0)}};
}

/// The study's table as CSV and its two plots: work-precision from true errors, and c's true error
/// beside its estimate, one curve per degree.
void write_outputs(const std::string &out_dir, const Table &t, const std::vector<int> &degrees, const double probe_speed)
{
  write_csv(out_dir + "/fem_convergence.csv", t);
  // work-precision from true errors: one table per degree
  std::vector<Table> per_degree;
  for (int p : degrees)
  {
    Table d(t.columns);
    for (const auto &row : t.rows)
      if (int(row[0]) == p)
        d.add(row);
    per_degree.push_back(d);
  }
  Plot wp{"Work-precision (every direction refined): error against the extrapolated value", "wall time [s]", "relative error",
          {}, "set logscale xy"};
  Plot dp{"FE convergence of c (every direction refined): true error and its estimate", "unknowns", "relative error", {},
          "set logscale xy"};
  for (std::size_t i = 0; i < degrees.size(); ++i)
  {
    const int p = degrees[i];
    wp.curves.push_back({&per_degree[i], "wall_time_s", "error_alpha", fmt::format("p = {}: alpha", p), 1, 1, "linespoints"});
    if (std::isfinite(probe_speed))
      wp.curves.push_back({&per_degree[i], "wall_time_tangential_s", "error_motor_force",
                           fmt::format("p = {}: F_motor (stick/slip)", p), 1, 1, "linespoints"});
    dp.curves.push_back({&per_degree[i], "dofs", "error_c", fmt::format("p = {}: error of c", p), 1, 1, "linespoints"});
    dp.curves.push_back({&per_degree[i], "dofs", "estimate_c", fmt::format("p = {}: estimate (GCI)", p), 1, 1, "points"});
  }
  write_plot(out_dir + "/work_precision.png", wp);
  write_plot(out_dir + "/fem_convergence.png", dp);
}
} // namespace

Scene convergence_level_scene(const Scene &scene, const StudySettings::FemConvergence &q, const int degree, const int level)
{
  Scene s = scene;
  s.fem->degree                      = degree;
  s.fem->cells_per_wavelength        = q.coarsest_cells_per_wavelength;
  s.fem->stator_cells_through_height = q.coarsest_stator_cells;
  return refined_fem_mesh(s, level);
}

json fem_convergence_study(const Scene &scene, const StudySettings::FemConvergence &q, const double probe_speed,
                           const std::string &out_dir, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                           ,
                           const fem::SolveOptions &options
#endif
)
{
  const auto       t_start = Clock::now();
  std::vector<Run> runs;
#ifdef USM_HAVE_FEM_PLANAR
  for (int p : q.degrees)
    for (int level = 0; level < q.levels; ++level)
    {
      const Scene s = convergence_level_scene(scene, q, p, level);
      // unknowns of the stator alone (2 components, Q_p on the cell grid): a level above the
      // budget, and every finer one, is not run
      const double stator_dofs = 2.0 * (p * s.fem->cells_per_wavelength) * (p * s.fem->stator_cells_through_height + 1);
      if (stator_dofs > q.max_dofs)
        break;
      const Run r = run_level(s, p, level, probe_speed, options);
      if (progress)
        progress(fmt::format("  FE p = {}, {} x {} cells: alpha = {:.7f}, c = {:.6f} mm ({:.2f} s), F_motor = {:.6f} N ({:.2f} s)", p,
                             r.cells, r.stator_cells, value(r, "alpha"), 1e3 * value(r, "c_m"), r.time,
                             value(r, "motor_force_n"), r.time_tangential));
      runs.push_back(r);
    }
#else
  (void)probe_speed;
  (void)progress;
#endif

  Estimates   estimates       = estimate_by_degree(runs, q.degrees);
  const json &by_degree       = estimates.by_degree;
  auto       &est             = estimates.est;
  auto       &first_of_family = estimates.first_of_family;
  // reference per quantity: the extrapolated value of the degree whose finest member has the
  // smallest error estimate; the reference carries that estimate
  json                          reference = json::object();
  std::map<std::string, double> ref, ref_error;
  for (const auto &spec : quantities)
  {
    int    best = -1;
    double best_error = INFINITY;
    for (int p : q.degrees)
      if (est.count({p, spec.key}) && !est[{p, spec.key}].error.empty() && est[{p, spec.key}].error.back() < best_error)
        best = p, best_error = est[{p, spec.key}].error.back();
    if (best < 0)
      continue;
    ref[spec.key]       = est[{best, spec.key}].extrapolated;
    ref_error[spec.key] = best_error;
    reference[spec.key] = {{"value", ref[spec.key]}, {"error_estimate", best_error}, {"from", fmt::format("p{}", best)}};
  }
  // every run: true error against the reference, and its own estimate where its family has one
  json    points = json::array();
  Table   t({"degree", "cells_per_wavelength", "stator_cells", "dofs", "wall_time_s", "wall_time_tangential_s", "error_alpha",
             "error_c", "error_motor_force", "estimate_alpha", "estimate_c", "estimate_motor_force"});
  int     bracketed = 0, checked = 0;
  json    cheapest = nullptr;
  for (std::size_t i = 0; i < runs.size(); ++i)
  {
    const Run &r = runs[i];
    json       errors = json::object(), estimates = json::object(), values = json::object();
    double     worst_estimate = 0;
    bool       all_estimated  = true;
    for (const auto &spec : quantities)
    {
      const double v = value(r, spec.key);
      values[spec.key] = num(v);
      if (!ref.count(spec.key))
        continue;
      const double true_error = std::abs(v - ref[spec.key]) / std::abs(ref[spec.key]);
      errors[spec.key]        = num(true_error);
      double estimate         = NAN;
      if (est.count({r.degree, spec.key}) && i >= first_of_family[{r.degree, spec.key}])
      {
        const auto &e = est[{r.degree, spec.key}];
        const auto  j = i - first_of_family[{r.degree, spec.key}];
        if (j < e.error.size())
          estimate = e.error[j] / std::abs(ref[spec.key]);
      }
      estimates[spec.key] = num(estimate);
      if (std::isfinite(estimate) && std::isfinite(true_error))
      {
        // the estimate holds if it covers the distance to the reference less the reference's own bar
        ++checked;
        if (true_error <= estimate + ref_error[spec.key] / std::abs(ref[spec.key]))
          ++bracketed;
        worst_estimate = std::max(worst_estimate, estimate);
      }
      else
        all_estimated = false;
    }
    if (all_estimated && worst_estimate < 1e-3 && (cheapest.is_null() || r.time < cheapest["wall_time_s"].get<double>()))
      cheapest = {{"degree", r.degree}, {"cells_per_wavelength", r.cells}, {"stator_cells_through_height", r.stator_cells},
                  {"wall_time_s", r.time}, {"largest_relative_error_estimate", worst_estimate}};
    points.push_back({{"degree", r.degree},         {"level", r.level},           {"cells_per_wavelength", r.cells},
                      {"stator_cells_through_height", r.stator_cells}, {"dofs", num(r.dofs)}, {"wall_time_s", num(r.time)},
                      {"wall_time_tangential_s", num(r.time_tangential)}, {"wall_time_modal_s", num(r.time_modal)},
                      {"converged", r.converged},   {"failure", r.failure},       {"values", values},
                      {"relative_error", errors},   {"relative_error_estimate", estimates}});
    auto e = [&](const char *k) { return errors.contains(k) && errors[k].is_number() ? std::max(errors[k].get<double>(), 1e-16) : NAN; };
    auto s = [&](const char *k) { return estimates.contains(k) && estimates[k].is_number() ? estimates[k].get<double>() : NAN; };
    t.add({double(r.degree), double(r.cells), double(r.stator_cells), r.dofs, r.time, r.time_tangential, e("alpha"), e("c_m"),
           e("motor_force_n"), s("alpha"), s("c_m"), s("motor_force_n")});
  }
  if (!out_dir.empty() && !runs.empty())
    write_outputs(out_dir, t, q.degrees, probe_speed);
  return json{{"refinement", fmt::format("every direction by 2 per level from {} cells per wavelength x {} through the stator",
                                         q.coarsest_cells_per_wavelength, q.coarsest_stator_cells)},
              {"probe_rotor_speed_m_s", num(probe_speed)},
              {"points", points},
              {"by_degree", by_degree},
              {"reference", reference},
              {"estimates_checked", checked},
              {"estimates_holding", bracketed},
              {"cheapest_all_below_1e-3", cheapest},
              {"order_cause", undamped_layer_family(scene, q, runs, estimates, progress
#ifdef USM_HAVE_FEM_PLANAR
                                                    ,
                                                    options
#endif
                                                    )},
              {"wall_time_s", seconds_since(t_start)}};
}
} // namespace usm::compare

// FE convergence study with every direction refined together (see fem_convergence.hpp).
#include <usm/compare/fem_convergence.hpp>
#include "harness_support.h"
#include <usm/convergence.hpp>
#include <usm/exit_status.hpp>
#include <usm/results.hpp>

#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/independent_solves.hpp>
#include <usm/fem/planar.hpp>
#endif
#ifdef USM_HAVE_FEM_MODAL
#include <usm/fem/modal.hpp>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <chrono>
#include <cmath>
#include <exception>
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
/// A member to run: its scene (mesh and degree set) and its place in the study.
struct Member
{
  Scene scene;
  int   degree = 0, level = 0;
};

/// The study's members: per member the normal-contact study and the stick/slip probe at
/// probe_speed (unless NaN), then (frequencies) the periodic cell's two frequencies on its mesh.
/// The planar solves are independent (each builds its own model); with `concurrent` they run at
/// once where the program runs as one process (fem::run_independent_solves). A member's values are
/// those of the solves run one after the other (the probe is used only where the normal solve
/// converged); its wall times are not its cost then (two large solves beside each other slow each
/// other: measured 1.5-1.7 x on p3 128 x 32; shared memory bandwidth is the likely cause, not
/// isolated), so the study's own members, whose
/// times are the work-precision plot's axis, run one after the other. The
/// periodic cells (SLEPc) follow in this thread. A member whose solve throws: with
/// keep_failures a failed Run naming the exception (unless it ends the run), else rethrown.
/// `done(i)` is called once member i's planar solves have ended (one call at a time).
std::vector<Run> run_members(const std::vector<Member> &members, const double probe_speed, const fem::SolveOptions &options,
                             const bool concurrent, const bool frequencies, const bool keep_failures,
                             const std::function<void(const Run &)> &done)
{
  const std::size_t n      = members.size();
  const bool        probes = std::isfinite(probe_speed);
  struct Solve
  {
    fem::NormalContactResult result;
    double                   time = NAN;
    std::exception_ptr       failure;
  };
  std::vector<Solve>              normal(n), probe(n);
  std::vector<fem::IndependentSolve> tasks;
  std::vector<std::size_t>        member_of;
  auto quiet = [](fem::SolveOptions o) {
    o.verbose = false;
    o.vtu_file.clear();
    return o;
  };
  auto normal_solve = [&](const std::size_t i) -> fem::IndependentSolve {
    return [&, i](const fem::SolveOptions &o) {
      const auto t0 = Clock::now();
      try
      {
        normal[i].result = fem::normal_contact_study(members[i].scene, quiet(o));
      }
      catch (...)
      {
        normal[i].failure = std::current_exception();
      }
      normal[i].time = seconds_since(t0);
    };
  };
  auto probe_solve = [&](const std::size_t i) -> fem::IndependentSolve {
    return [&, i](const fem::SolveOptions &o) {
      Scene st                           = members[i].scene;
      st.operating_point.rotor_speed_m_s = probe_speed;
      const auto t0                      = Clock::now();
      try
      {
        probe[i].result = fem::operating_point_study(st, quiet(o));
      }
      catch (...)
      {
        probe[i].failure = std::current_exception();
      }
      probe[i].time = seconds_since(t0);
    };
  };
  // one after the other: coarsest first (progress as a convergence study reads); at once: the
  // finest member first and its probe before its normal solve, so that the longest solves start
  // first and the short ones fill the other core (the order changes no value)
  const bool at_once = fem::independent_solve_workers(options, concurrent, 2 * n) > 1;
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::size_t i = at_once ? n - 1 - k : k;
    if (at_once && probes)
      tasks.push_back(probe_solve(i)), member_of.push_back(i);
    tasks.push_back(normal_solve(i)), member_of.push_back(i);
    if (!at_once && probes)
      tasks.push_back(probe_solve(i)), member_of.push_back(i);
  }
  std::vector<Run> runs(n);
  // member i's Run from its solves (the probe's only where the normal solve converged, as a run
  // one after the other would have started it)
  auto assemble = [&](const std::size_t i) {
    Run &r = runs[i];
    const Scene &s = members[i].scene;
    r.degree = members[i].degree, r.level = members[i].level, r.cells = s.fem->cells_per_wavelength;
    r.stator_cells = s.fem->stator_cells_through_height;
    auto failed = [&](const std::exception_ptr &e) {
      try
      {
        std::rethrow_exception(e);
      }
      catch (const std::exception &x)
      {
        if (!keep_failures || ends_the_run(x))
          throw;
        r.converged = false, r.failure = x.what(), r.v.clear();
      }
    };
    if (normal[i].failure)
      return failed(normal[i].failure);
    const auto &nc = normal[i].result;
    r.time      = normal[i].time;
    r.dofs      = nc.n_dofs;
    r.converged = nc.converged;
    r.failure   = nc.failure;
    if (!nc.converged)
      return;
    r.v = {{"alpha", nc.alpha}, {"b_m", nc.b_m}, {"c_m", nc.c_m}, {"moment_amplitude_n", nc.moment_amplitude_n},
           {"stator_peak_m", nc.stator_peak_m}, {"entry_normal_force_n_m", nc.entry_normal_force_n_m}};
    if (!probes)
      return;
    if (probe[i].failure)
      return failed(probe[i].failure);
    if (probe[i].result.converged)
      r.v["motor_force_n"] = probe[i].result.tangential.motor_force_n, r.time_tangential = probe[i].time;
  };
  std::vector<int>  parts_left(n, probes ? 2 : 1);
  std::vector<bool> assembled(n, false); // by the progress callback, once the member's solves ended
  fem::run_independent_solves(tasks, options, concurrent, [&](const std::size_t t) {
    const std::size_t i = member_of[t];
    if (--parts_left[i] > 0 || !done)
      return;
    try
    {
      assemble(i);
    }
    catch (const std::exception &) // rethrown below, in member order
    {
      return;
    }
    assembled[i] = true;
    done(runs[i]);
  });
  for (std::size_t i = 0; i < n; ++i)
    if (!assembled[i])
      assemble(i);
#ifdef USM_HAVE_FEM_MODAL
  if (frequencies)
    for (std::size_t i = 0; i < n; ++i)
      try
      {
        using Partner = fem::PeriodicCellProblem::Partner;
        const Scene &s  = members[i].scene;
        const auto   t2 = Clock::now();
        runs[i].v["f_free_hz"] = fem::solve_periodic_cell(fem::periodic_cell_problem(s, Partner::none)).frequency_symmetric_hz();
        runs[i].v["f_full_contact_hz"] =
          fem::solve_periodic_cell(fem::periodic_cell_problem(s, s.motor.rotor.rigid ? Partner::rigid : Partner::flexible))
            .frequency_symmetric_hz();
        runs[i].time_modal = seconds_since(t2);
      }
      catch (const std::exception &)
      {
      }
#else
  (void)frequencies;
#endif
  return runs;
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

Estimates estimate_by_degree(const std::vector<Run> &runs, const std::vector<int> &degrees,
                             const std::vector<QuantitySpec> &specs = quantities)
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
    for (const auto &spec : specs)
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

/// One change against a family of the study: its finest three runs of degree p, solved again with
/// `change` applied to each member's scene (normal contact, and F_motor at probe_speed unless NaN),
/// estimated as the study estimates each degree. Per quantity, both families: the values, the
/// behaviour, the observed order and every member's relative error estimate (the finest last).
/// Null where the degree has fewer than three converged runs.
json one_change_family(const Scene &scene, const StudySettings::FemConvergence &q, const std::vector<Run> &runs,
                       const int p, const std::function<void(Scene &)> &change,
                       const std::vector<const char *> &keys, const double probe_speed, const char *unchanged_label,
                       const char *changed_label, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                       ,
                       const fem::SolveOptions &options
#endif
)
{
  std::vector<const Run *> unchanged;
  for (const auto &r : runs)
    if (r.degree == p && r.converged)
      unchanged.push_back(&r);
  if (unchanged.size() < 3)
    return nullptr;
  unchanged.erase(unchanged.begin(), unchanged.end() - 3);
  const auto t0 = Clock::now();
  std::vector<Run> changed;
#ifdef USM_HAVE_FEM_PLANAR
  std::vector<Member> members;
  for (const Run *d : unchanged)
  {
    Scene s = convergence_level_scene(scene, q, p, d->level);
    change(s);
    members.push_back({s, p, d->level});
  }
  // a member the change makes impossible (a mesh too coarse to grade) is kept as a failed run
  // at once: the family's wall time is reported, not its members' (they are not the plot's)
  changed = run_members(members, probe_speed, options, true, false, true, [&](const Run &r) {
    if (progress)
      progress(fmt::format("  FE p = {}, {} x {} cells, {}: b = {:.6f} mm, F_motor = {:.6f} N", p, r.cells, r.stator_cells,
                           changed_label, 1e3 * value(r, "b_m"), value(r, "motor_force_n")));
  });
#else
  (void)q, (void)change, (void)probe_speed, (void)progress;
#endif
  // both families estimated as the study estimates each degree (their finest three: all three; on
  // the unchanged side these equal the study's own estimates where it has them: the same three runs)
  std::vector<QuantitySpec> specs;
  for (const char *key : keys)
    specs.push_back({key, false});
  std::vector<Run> unchanged_runs;
  for (const Run *d : unchanged)
    unchanged_runs.push_back(*d);
  const Estimates unchanged_estimates = estimate_by_degree(unchanged_runs, {p}, specs);
  const Estimates changed_estimates   = estimate_by_degree(changed, {p}, specs);
  auto family = [&](const Estimates &e, auto &&run, const char *key) {
    json v = json::array();
    for (std::size_t i = 0; i < unchanged.size(); ++i)
      v.push_back(num(value(run(i), key)));
    if (!e.est.count({p, key}))
      return json{{"values", v}};
    const ConvergenceEstimate &ce = e.est.at({p, key});
    json each = json::array();
    for (std::size_t i = 0; i < unchanged.size(); ++i)
      each.push_back(num(i < ce.error.size() ? ce.error[i] / std::abs(value(run(unchanged.size() - 1), key)) : NAN));
    return json{{"values", v},
                {"behaviour", ce.behaviour},
                {"observed_order", num(ce.observed_order)},
                {"relative_error_estimate", each.back()},
                {"relative_error_estimates", each}};
  };
  json quantities_json = json::object(), cells = json::array();
  for (const Run *d : unchanged)
    cells.push_back({{"cells_per_wavelength", d->cells}, {"stator_cells_through_height", d->stator_cells}});
  for (const char *key : keys)
    quantities_json[key] = {
      {unchanged_label, family(unchanged_estimates, [&](std::size_t i) -> const Run & { return *unchanged[i]; }, key)},
      {changed_label, family(changed_estimates, [&](std::size_t i) -> const Run & { return changed[i]; }, key)}};
  return {{"degree", p}, {"meshes", cells}, {"quantities", quantities_json}, {"wall_time_s", seconds_since(t0)}};
}

/// The study's one-change families.
struct OneChanges
{
  json order_cause = nullptr, grading = nullptr;
};

/// One change at a time, against the study's own families. Order cause: the finest three of the
/// highest degree without the layer's normal damping (motor.layer.normal_damping_factor = 0: d_z = 0,
/// the tangential d_x kept, so that F_motor's change names one of the two dashpots). With d_z the
/// Kelvin-Voigt force F_N = k_z c + d_z dc/dt (eq. 40) jumps to d_z dc/dt > 0 where the layer
/// enters (x = c, compression zero; the jump is recorded) and falls to zero where it leaves (x = -b)
/// at positive compression; without it both ends are zeros of c. Grading: the finest three of the
/// scene's own degree with models.fem.contact_half_cell_fraction = q.graded_contact_half_cell_fraction.
OneChanges one_change_families(const Scene &scene, const StudySettings::FemConvergence &q, const std::vector<Run> &runs,
                               const double probe_speed, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                               ,
                               const fem::SolveOptions &options
#endif
)
{
  const int p_top = q.degrees.empty() ? 0 : q.degrees.back();
  json      order_cause = nullptr, grading = nullptr;
  // the point layer's d_z (the continuum layer's loss is in its bulk: no d_z to remove)
  if (scene.fem->layer_model != "continuum" && scene.motor.layer.loss_tangent > 0 && scene.motor.layer.normal_damping_factor > 0)
  {
    order_cause = one_change_family(scene, q, runs, p_top, [](Scene &s) { s.motor.layer.normal_damping_factor = 0; },
                                    {"alpha", "b_m", "c_m", "entry_normal_force_n_m", "motor_force_n"}, probe_speed,
                                    "with_normal_damping", "without_normal_damping", progress
#ifdef USM_HAVE_FEM_PLANAR
                                    ,
                                    options
#endif
    );
    if (order_cause.is_object())
      order_cause["change"] = fmt::format("the layer's normal dashpot removed: motor.layer.normal_damping_factor {:g} -> 0 "
                                          "(d_z = 0; the tangential d_x of loss tangent {:g} kept), the same meshes",
                                          scene.motor.layer.normal_damping_factor, scene.motor.layer.loss_tangent);
  }
  const int  p_scene = scene.fem->degree;
  const bool graded  = std::abs(q.graded_contact_half_cell_fraction - scene.fem->contact_half_cell_fraction) > 1e-12;
  if (graded && std::find(q.degrees.begin(), q.degrees.end(), p_scene) != q.degrees.end())
  {
    const double f = q.graded_contact_half_cell_fraction;
    grading = one_change_family(scene, q, runs, p_scene, [f](Scene &s) { s.fem->contact_half_cell_fraction = f; },
                                {"alpha", "b_m", "c_m", "moment_amplitude_n", "stator_peak_m", "motor_force_n"}, probe_speed,
                                "uniform", "graded", progress
#ifdef USM_HAVE_FEM_PLANAR
                                ,
                                options
#endif
    );
    if (grading.is_object())
    {
      grading["change"] = fmt::format("models.fem.contact_half_cell_fraction {:g} -> {:g} (the share of the cells per wavelength "
                                      "in |x| < L/4 around the contact zone), the same cell counts",
                                      scene.fem->contact_half_cell_fraction, f);
      grading["contact_half_cell_fraction"] = f;
      // the member with the scene's own cell counts, if the family has it
      grading["scene_mesh_member"] = nullptr;
      for (std::size_t i = 0; i < grading["meshes"].size(); ++i)
        if (grading["meshes"][i]["cells_per_wavelength"] == scene.fem->cells_per_wavelength &&
            grading["meshes"][i]["stator_cells_through_height"] == scene.fem->stator_cells_through_height)
          grading["scene_mesh_member"] = i;
    }
  }
  return {order_cause, grading};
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
  std::vector<Member> members;
  for (int p : q.degrees)
    for (int level = 0; level < q.levels; ++level)
    {
      const Scene s = convergence_level_scene(scene, q, p, level);
      // unknowns of the stator alone (2 components, Q_p on the cell grid): a level above the
      // budget, and every finer one, is not run
      const double stator_dofs = 2.0 * (p * s.fem->cells_per_wavelength) * (p * s.fem->stator_cells_through_height + 1);
      if (stator_dofs > q.max_dofs)
        break;
      members.push_back({s, p, level});
    }
  // one after the other: each member's wall times are its cost (the work-precision plot)
  runs = run_members(members, probe_speed, options, false, true, false, [&](const Run &r) {
    if (progress)
      progress(fmt::format("  FE p = {}, {} x {} cells: alpha = {:.7f}, c = {:.6f} mm ({:.2f} s), F_motor = {:.6f} N ({:.2f} s)",
                           r.degree, r.cells, r.stator_cells, value(r, "alpha"), 1e3 * value(r, "c_m"), r.time,
                           value(r, "motor_force_n"), r.time_tangential));
  });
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
  const OneChanges changes = one_change_families(scene, q, runs, probe_speed, progress
#ifdef USM_HAVE_FEM_PLANAR
                                                 ,
                                                 options
#endif
  );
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
              {"order_cause", changes.order_cause},
              {"grading", changes.grading},
              {"wall_time_s", seconds_since(t_start)}};
}
} // namespace usm::compare

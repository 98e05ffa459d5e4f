// Newton's method (fem/planar): the semi-smooth Newton iteration with a backtracking line search
// and its per-body convergence measure.
#include "planar_model.h"

#include <fmt/format.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <limits>
#include <cstdlib>
#include <iostream>

namespace usm::fem::planar
{
// Convergence measure: the residual of each body relative to its own force scale, the preload
// over a wavelength plus a round-off floor 1e-3 (E b) |u|_max of that body (so the tolerance
// asks for ~1e-13 of its internal forces; this matters for very stiff stators). The rigid rotor's
// equilibrium, eq. (26), is checked on its own against p lambda.
double PlanarModel::residual_measure() const
{
  double r2[3] = {0, 0, 0}, u_max[3] = {0, 0, 0};
  for (types::global_dof_index i = 0; i < n_total; ++i)
  {
    const int b = i < n_dofs ? body_of_dof[i]
                  : (i == i_wr || i == i_rx) ? (flexible() ? 2 : 1)
                  : (!nodes.empty() && i >= i_g0) ? 1 : 0;
    r2[b] += residual(i) * residual(i);
    if (i < n_dofs)
      u_max[b] = std::max(u_max[b], std::abs(solution(i)));
  }
  const auto  &m  = scene.motor;
  const double es = kappa_A, el = m.layer.youngs_modulus_pa * m.contact_width_m,
               er = m.rotor.youngs_modulus_pa * m.rotor.width_m;
  const double floor = opts.solver.newton.residual_floor;
  const double residual_scale = preload_total + floor * es * u_max[0];
  double rel = std::max({std::sqrt(r2[0]) / residual_scale, std::sqrt(r2[1]) / (preload_total + floor * el * u_max[1]),
                         std::sqrt(r2[2]) / (preload_total + floor * er * u_max[2])});
  if (now.contact && !flexible())
    rel = std::max(rel, std::abs(residual(i_wr)) / preload_total);
  return rel;
}

double PlanarModel::residual_round_off_ratio() const
{
  std::vector<double> terms(n_total, 0.0); // sum_j |J_ij u_j| of this process's part of J
  for (types::global_dof_index i = 0; i < n_total; ++i)
    for (auto e = jacobian_matrix.begin(i); e != jacobian_matrix.end(i); ++e)
      terms[i] += std::abs(e->value() * solution(e->column()));
  if (n_proc > 1)
    Utilities::MPI::sum(ArrayView<const double>(terms), opts.communicator, ArrayView<double>(terms));
  // a row without terms (all its unknowns zero) must hold R_i = 0 up to round-off of the largest
  const double floor = std::numeric_limits<double>::epsilon() * *std::max_element(terms.begin(), terms.end());
  double       ratio = 0;
  for (types::global_dof_index i = 0; i < n_total; ++i)
    ratio = std::max(ratio, std::abs(residual(i)) / (terms[i] + floor + std::numeric_limits<double>::min()));
  return ratio;
}

bool PlanarModel::newton(const std::string &stage)
{
  const int    max_it = scene.fem->max_iterations;
  const double tol    = scene.fem->tolerance;
  const NewtonSettings &ns = opts.solver.newton;
  AssemblyResults at = assemble(true); // the last assembly with the Jacobian
  double r0 = residual.l2_norm();
  auto measure = [&]() { return residual_measure(); };
  // below tol, or the residual at the round-off level of its own terms (on strongly graded meshes
  // the cells' aspect ratios put that floor above tol of the force-scaled measure): no step can
  // lower it. Needs the Jacobian at the current solution.
  auto converged = [&](const double rel) {
    if (rel < tol)
      return true;
    if (rel >= ns.round_off_residual)
      return false;
    const double ratio = residual_round_off_ratio();
    if (ratio >= ns.round_off_row)
      return false;
    if (opts.verbose)
      std::cerr << fmt::format("  [{}] residual at round-off (max_i |R_i| / sum_j |J_ij u_j| = {:.2e}); accepted at "
                               "|R|/R_ref = {:.3e}\n",
                               stage, ratio, rel);
    return true;
  };

  for (int it = 0; it < max_it; ++it)
  {
    const double rel = measure();
    result.residual_history.push_back(rel);
    if (opts.verbose)
      std::cerr << fmt::format("  [{}] Newton {:2d}: |R|/R_ref = {:.3e}\n", stage, it, rel);
    if (ns.state_trace && !nodes.empty()) // debugging aid (usm-fem --state-trace): the node states per iteration
    {
      std::string states;
      for (std::size_t j = 0; j < nodes.size(); ++j)
        if (at.node_states[j].state != 0)
          states += fmt::format("{}{} ", j, ".s+-"[at.node_states[j].state]);
      std::cerr << "    states: " << states << "\n";
    }
    if (converged(rel))
      return true;
    // stagnation with F_T fed back (the states frozen on an ended branch, see restart_decoupled):
    // give up early, the caller restarts
    const auto &h = result.residual_history;
    if (now.tangential && now.coupling_scale > 0 && it >= ns.stagnation_from &&
        rel > ns.stagnation_ratio * h[h.size() - 1 - ns.stagnation_window])
    {
      if (opts.verbose)
        std::cerr << fmt::format("  [{}] stagnates (|R| fell by less than {:g} in {} iterations)\n", stage,
                                 1 / ns.stagnation_ratio, ns.stagnation_window);
      return false;
    }
    ++result.iterations;
    Vector<double> delta(residual);
    delta *= -1.0;
    const auto t0 = std::chrono::steady_clock::now();
    linear_solver.factorize(jacobian_matrix);
    linear_solver.solve(delta);
    t_solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    constraints.distribute(delta);
    // a step at round-off level with a small residual: the floor of double precision
    double du = 0, u_max = 1e-300;
    for (types::global_dof_index i = 0; i < n_dofs; ++i)
      du = std::max(du, std::abs(delta(i))), u_max = std::max(u_max, std::abs(solution(i)));
    if (du <= ns.round_off_step * u_max && rel < ns.round_off_residual)
    {
      if (opts.verbose)
        std::cerr << fmt::format("  [{}] step at round-off level; accepted at |R|/R_ref = {:.3e}\n", stage, rel);
      return true;
    }
    // backtracking line search on |R|
    const Vector<double> u_old = solution;
    double               step = 1.0, r_new = 0;
    for (int ls = 0; ls < ns.line_search_steps; ++ls)
    {
      solution = u_old;
      solution.add(step, delta);
      assemble(false);
      r_new = residual.l2_norm();
      if (r_new < (1 - ns.armijo * step) * r0 || measure() < tol)
        break;
      step *= ns.line_search_factor;
    }
    if (step < 1 && opts.verbose)
      std::cerr << fmt::format("  [{}]   line search: step {:.3g}\n", stage, step);
    at = assemble(true);
    r0 = residual.l2_norm();
  }
  const double rel = measure();
  result.residual_history.push_back(rel);
  return converged(rel);
}

std::string PlanarModel::unknown_kind(const types::global_dof_index i) const
{
  if (i < n_dofs)
    return body_of_dof[i] == 0 ? "stator" : body_of_dof[i] == 1 ? "layer" : "rotor";
  if (!nodes.empty() && i >= i_g0)
    return "g";
  return i == i_wr ? "w_r0" : i == i_lx ? "lambda_x" : i == i_M ? "M" : i == i_rx ? "lambda_xr" : "extra";
}

PlanarModel::JacobianCheck PlanarModel::check_jacobian(Vector<double> direction, const double step,
                                                       const types::global_dof_index watch)
{
  constraints.distribute(direction);
  const Vector<double> u0 = solution;
  assemble(true);
  const Vector<double> R0 = residual;
  Vector<double>       Jd(n_total), D(n_total);
  jacobian_matrix.vmult(Jd, direction);
  constraints.set_zero(Jd); // constrained rows carry only a diagonal
  solution.add(step, direction);
  assemble(false);
  D = residual;
  D -= R0;
  D.add(-step, Jd);
  JacobianCheck c;
  c.step   = step;
  c.defect = D.l2_norm() / (step * Jd.l2_norm());
  for (types::global_dof_index i = 0; i < n_total; ++i)
    if (std::abs(D(i)) > std::abs(D(c.worst_row)))
      c.worst_row = i;
  c.worst_defect = D(c.worst_row) / step;
  c.worst_Jd     = Jd(c.worst_row);
  c.worst_kind   = unknown_kind(c.worst_row);
  if (watch < n_total)
    c.watched_defect = D(watch);
  solution = u0;
  assemble(true);
  return c;
}
} // namespace usm::fem::planar

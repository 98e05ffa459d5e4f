// The periodic cell's receptances (see periodic_cell.h): the strip's response at the harmonics of
// the contact force, for the dispersion diagnostics.
#include "periodic_cell.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>

#include <fmt/format.h>

#include <cmath>

namespace usm::fem::periodic_cell
{
// Direct harmonic solves (K - omega^2 M) u = f for the travelling unit pressure on the stator top,
// split into its cos and sin parts. At omega = 0 the free periodic strip keeps its x-translation
// (no x-support; k_s acts on u_z only): one u_x is pinned there, which takes no reaction because the
// load has no x-component (the translation t has K t = 0 and t . f = 0). Without a foundation the
// z-translation is free as well and one u_z is pinned; the load's mean over the period vanishes, so
// that pin only shifts the (unused) uniform part of u_z.
void PeriodicCell::compute_receptances(PeriodicCellResult &result) const
{
  if (p.receptance_omegas.empty())
    return;
  AssertThrow(p.partner == PeriodicCellProblem::Partner::none,
              ExcMessage("periodic cell: surface receptances are computed for the free stator only"));
  const unsigned int n_q = p.degree + 2;
  const QGauss<1> face_quadrature(n_q);
  FEFaceValues<2> fv(mapping, fe, face_quadrature, update_values | update_quadrature_points | update_JxW_values);
  const FEValuesExtractors::Scalar uz(1);
  const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(dofs_per_cell);
  std::vector<double> w_q(n_q);

  // load vectors: traction -p e_z on the top, weighted by the stator width (forces per unit length)
  std::array<Vector<double>, 2> load{{Vector<double>(dof_handler.n_dofs()), Vector<double>(dof_handler.n_dofs())}};
  Vector<double> local(dofs_per_cell);
  auto on_top = [](const auto &cell, const unsigned int f) {
    return cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == stator_top_id;
  };
  for (const auto &cell : dof_handler.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (on_top(cell, f))
      {
        fv.reinit(cell, f);
        cell->get_dof_indices(dofs);
        for (unsigned int part = 0; part < 2; ++part)
        {
          local = 0;
          for (unsigned int q = 0; q < n_q; ++q)
          {
            const double kx = k * fv.quadrature_point(q)[0];
            const double pressure = part == 0 ? std::cos(kx) : std::sin(kx);
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              local(i) -= p.stator.width_m * pressure * fv[uz].value(i, q) * fv.JxW(q);
          }
          constraints.distribute_local_to_global(local, dofs, load[part]);
        }
      }

  // (2/L) int -u_z {cos, sin}(kx) dx on the top
  auto top_harmonics = [&](const Vector<double> &solution) {
    std::array<double, 2> a{{0.0, 0.0}};
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (on_top(cell, f))
        {
          fv.reinit(cell, f);
          fv[uz].get_function_values(solution, w_q);
          for (unsigned int q = 0; q < n_q; ++q)
          {
            const double kx = k * fv.quadrature_point(q)[0];
            a[0] -= w_q[q] * std::cos(kx) * fv.JxW(q);
            a[1] -= w_q[q] * std::sin(kx) * fv.JxW(q);
          }
        }
    return std::array<double, 2>{{2 * a[0] / p.wavelength_m, 2 * a[1] / p.wavelength_m}};
  };

  // the lowest free u_x and u_z
  std::array<types::global_dof_index, 2> lowest{{numbers::invalid_dof_index, numbers::invalid_dof_index}};
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      if (!constraints.is_constrained(dofs[i]))
      {
        auto &l = lowest[fe.system_to_component_index(i).first];
        l = std::min(l, dofs[i]);
      }
  }
  std::vector<types::global_dof_index> pinned{lowest[0]};
  if (p.stator_foundation_n_m2 == 0)
    pinned.push_back(lowest[1]);
  for (const auto dof : pinned)
    AssertThrow(dof != numbers::invalid_dof_index, ExcInternalError());

  SparseMatrix<double> A(sparsity_pattern);
  for (const double omega : p.receptance_omegas)
  {
    // A = K - omega^2 M; the constrained rows keep the diagonal isolate_constrained_dofs gave them
    A = 0;
    for (unsigned int i = 0; i < A.m(); ++i)
    {
      for (auto it = stiffness_matrix.begin(i); it != stiffness_matrix.end(i); ++it)
        A.add(i, it->column(), it->value());
      for (auto it = mass_matrix.begin(i); it != mass_matrix.end(i); ++it)
        A.add(i, it->column(), -omega * omega * it->value());
    }
    if (omega == 0)
      for (const auto dof : pinned) // row to the identity (scaled); the load is 0 there
      {
        const double d = A.diag_element(dof);
        for (auto it = A.begin(dof); it != A.end(dof); ++it)
          it->value() = 0;
        A.set(dof, dof, d);
      }
    SparseDirectUMFPACK solver;
    solver.initialize(A);
    SurfaceReceptance r{omega, 0, 0, 0};
    std::array<std::array<double, 2>, 2> h{};
    for (unsigned int part = 0; part < 2; ++part)
    {
      Vector<double> u = load[part];
      solver.solve(u);
      constraints.distribute(u);
      h[part] = top_harmonics(u);
    }
    r.cos_load = h[0][0];
    r.sin_load = h[1][1];
    r.cross    = std::max(std::abs(h[0][1]), std::abs(h[1][0])) / std::max(std::abs(h[0][0]), std::abs(h[1][1]));
    result.receptances.push_back(r);
  }
}
} // namespace usm::fem::periodic_cell

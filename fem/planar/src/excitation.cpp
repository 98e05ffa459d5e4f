// Excitation (fem/planar): the travelling moment M~(x) = M^ shape(x) as an eigenstress on the
// stator (eq. 21/22), the amplitude row that finds M^ for a target stator amplitude, and the
// excitation's power.
#include "planar_model.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>

namespace usm::fem::planar
{
double PlanarModel::moment_shape(const double x) const
{
  if (scene.operating_point.excitation == Excitation::first_harmonic)
    return std::cos(d.k * x);
  // eq. (22) on one wavelength: +M^ for |x~| < lambda/4, -M^ elsewhere
  return std::abs(x) < 0.25 * scene.motor.wavelength_m ? 1.0 : -1.0;
}

PlanarModel::HarmonicRows PlanarModel::stator_harmonic_rows() const
{
  // first harmonic of the mid-plane u_z (formulation §2)
  const auto        &m  = scene.motor;
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  const QGauss<1> aq(std::max(8, 2 * degree + 4));
  std::vector<double> a_val, a_d;
  HarmonicRows h;
  double &A1 = h.harmonic.A1, &B1 = h.harmonic.B1;
  auto   &ca = h.ca, &sa = h.sa;
  ca.resize(mid_cells.size()), sa.resize(mid_cells.size());
  for (std::size_t c = 0; c < mid_cells.size(); ++c)
  {
    const auto  &cell = mid_cells[c];
    const double x0 = cell->vertex(0)[0], dx = cell->vertex(1)[0] - x0;
    cell->get_dof_indices(idx);
    ca[c].assign(nd, 0.0), sa[c].assign(nd, 0.0);
    for (unsigned int q = 0; q < aq.size(); ++q)
    {
      const double t = aq.point(q)[0], x = x0 + t * dx, w = aq.weight(q) * dx * 2.0 / m.wavelength_m;
      basis_at(tr_mid, t, a_val, a_d);
      for (unsigned int j = 0; j < nd; ++j)
      {
        ca[c][j] += a_val[j] * std::cos(d.k * x) * w;
        sa[c][j] += a_val[j] * std::sin(d.k * x) * w;
      }
    }
    for (unsigned int j = 0; j < nd; ++j)
      A1 += ca[c][j] * solution(idx[j]), B1 += sa[c][j] * solution(idx[j]);
  }
  return h;
}

StatorHarmonic PlanarModel::assemble_amplitude_row(const bool jacobian_here)
{
  // amplitude row: the target on the first harmonic of the mid-plane u_z, or M^ given
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  const HarmonicRows h  = stator_harmonic_rows();
  const double       A1 = h.harmonic.A1, B1 = h.harmonic.B1;
  const auto        &ca = h.ca, &sa = h.sa;
  const auto &op = scene.operating_point;
  if (op.stator_amplitude_m && !now.fixed_moment)
  {
    const double amp = std::hypot(A1, B1);
    const bool   lin = now.amplitude_linear || amp == 0;
    residual(i_M) += kappa_amp * ((lin ? A1 : amp) - *op.stator_amplitude_m);
    if (jacobian_here)
      for (std::size_t c = 0; c < mid_cells.size(); ++c)
      {
        mid_cells[c]->get_dof_indices(idx);
        auto l = idx;
        l.push_back(i_M);
        FullMatrix<double> A(nd + 1, nd + 1);
        for (unsigned int j = 0; j < nd; ++j)
          A(nd, j) = kappa_amp * (lin ? ca[c][j] : (A1 * ca[c][j] + B1 * sa[c][j]) / amp);
        constraints.distribute_local_to_global(A, l, jacobian_matrix);
      }
  }
  else
  {
    residual(i_M) += kappa_A * (solution(i_M) - (now.fixed_moment ? *now.fixed_moment : *op.moment_amplitude_n));
    if (jacobian_here)
      jacobian_matrix.add(i_M, i_M, kappa_A);
  }
  return h.harmonic;
}

double PlanarModel::excitation_power() const
{
  // F_ext = -int sigma0 eps(phi) b dA does work on the stator material moving with u_dot = -v_w du/dx:
  // P = v_w int sigma0 d/dx eps_xx(u) b dA, with b sigma0 = 12 M~(x) z / h^3 (M~ is the section's
  // moment, eq. 21). By parts in x (periodic): -v_w int d(b sigma0)/dx eps_xx dA, with the square
  // wave's jumps [S] at x = -+lambda/4 as -v_w sum [S] int 12 M^ z / h^3 eps_xx(x_j, z) dz
  // (eps_xx averaged over both sides).
  const auto  &m  = scene.motor;
  const double hs = m.stator.height_m, M = solution(i_M);
  double P = 0;
  if (scene.operating_point.excitation == Excitation::first_harmonic)
  {
    QGauss<2>   quad(degree + 2);
    FEValues<2> fv(fe, quad, update_gradients | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector disp(0);
    std::vector<Tensor<2, 2>> grad(quad.size());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->material_id() == stator_id)
      {
        fv.reinit(cell);
        fv[disp].get_function_gradients(solution, grad);
        for (unsigned int q = 0; q < quad.size(); ++q)
        {
          const double x = fv.quadrature_point(q)[0], z = fv.quadrature_point(q)[1];
          const double dsigma = 12.0 * M * z / (hs * hs * hs) * (-d.k * std::sin(d.k * x));
          P += -now.v_w * dsigma * grad[q][0][0] * fv.JxW(q);
        }
      }
    return P;
  }
  const double    L = m.wavelength_m;
  const QGauss<1> zq(degree + 2);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == stator_id)
      for (const double xj : {-0.25 * L, 0.25 * L})
        for (int side = 0; side < 2; ++side) // side 0: x_j is the cell's right edge, 1: its left edge
        {
          const double xe = side == 0 ? cell->vertex(1)[0] : cell->vertex(0)[0];
          if (std::abs(xe - xj) > 1e-9 * L)
            continue;
          const double jump = xj < 0 ? 2.0 : -2.0; // S = -1 -> +1 at -lambda/4, +1 -> -1 at +lambda/4
          std::vector<Point<2>> pts;
          for (unsigned int q = 0; q < zq.size(); ++q)
            pts.emplace_back(side == 0 ? 1.0 : 0.0, zq.point(q)[0]);
          FEValues<2> fv(fe, Quadrature<2>(pts), update_gradients | update_quadrature_points);
          fv.reinit(cell);
          const FEValuesExtractors::Vector disp(0);
          std::vector<Tensor<2, 2>> grad(pts.size());
          fv[disp].get_function_gradients(solution, grad);
          const double dz = cell->vertex(2)[1] - cell->vertex(0)[1];
          for (unsigned int q = 0; q < pts.size(); ++q)
          {
            const double z = fv.quadrature_point(q)[1];
            P += -now.v_w * jump * 12.0 * M * z / (hs * hs * hs) * 0.5 * grad[q][0][0] * zq.weight(q) * dz;
          }
        }
  return P;
}
} // namespace usm::fem::planar

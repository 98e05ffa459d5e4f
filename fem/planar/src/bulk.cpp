// The bulk operator (fem/planar): elasticity and convected inertia of the stator, the layer and
// the rotor strip, their foundations and multipliers; the assembly driver and the extra rows.
#include "planar_model.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

namespace usm::fem::planar
{
void add_bulk_cell_matrix(const Elastic &e, const FEValues<2> &fv, FullMatrix<double> &A)
{
  const FEValuesExtractors::Vector   disp(0);
  const unsigned int                 nd = fv.get_fe().n_dofs_per_cell();
  std::vector<SymmetricTensor<2, 2>> eps(nd);
  std::vector<Tensor<1, 2>>          dxu(nd);
  for (unsigned int q = 0; q < fv.n_quadrature_points; ++q)
  {
    const double JxW = fv.JxW(q);
    for (unsigned int i = 0; i < nd; ++i)
    {
      eps[i] = fv[disp].symmetric_gradient(i, q);
      const auto g = fv[disp].gradient(i, q);
      dxu[i]       = Tensor<1, 2>({g[0][0], g[1][0]});
    }
    for (unsigned int i = 0; i < nd; ++i)
      for (unsigned int j = 0; j < nd; ++j)
        A(i, j) += (e.stiffness(eps[i], eps[j]) - e.width * e.rho_v2 * (dxu[i] * dxu[j])) *
                   JxW; // convected inertia -rho v^2 (dx u, dx w)
  }
}

AssemblyResults PlanarModel::assemble(const bool with_jacobian)
{
  const auto t0 = std::chrono::steady_clock::now();
  if (with_jacobian)
    jacobian_matrix = 0;
  residual = 0;
  AssemblyResults out;

  // Under mpirun each process assembles a contiguous block of the bulk cells and of the contact
  // pairs (the mesh is replicated: one wavelength is small); the residual is then summed over the
  // processes and the Jacobian parts are summed by the solver. The remaining terms (the viscous
  // operator, the extra rows, the interface nodes, the amplitude row) are cheap and computed by
  // every process (the node states are needed everywhere); only the first adds their Jacobian.
  const bool replicated_jacobian = with_jacobian && rank == 0;

  assemble_bulk(with_jacobian);
  // contact: integrate exactly on the sub-segments between the roots of the compression c(x)
  // and (foundation) of the Kelvin-Voigt force, eq. (40); F_N = H(c) <k_z c + d_z dc/dt>_+
  if (now.contact)
    assemble_normal_contact(with_jacobian);
  if (n_proc > 1)
    Utilities::MPI::sum(ArrayView<const double>(residual.begin(), residual.size()), opts.communicator,
                        ArrayView<double>(residual.begin(), residual.size())); // in place
  assemble_extra_rows(replicated_jacobian);
  if (!nodes.empty()) // without contact the rows hold g = 0
    assemble_tangential(replicated_jacobian, out);
  out.harmonic = assemble_amplitude_row(replicated_jacobian);
  t_assemble += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void PlanarModel::assemble_bulk(const bool with_jacobian)
{
  const auto        &m  = scene.motor;
  const unsigned int nd = fe.n_dofs_per_cell();
  QGauss<2>          quad(degree + 1);
  QGauss<1>          fquad(degree + 1);
  FEValues<2>        fv(fe, quad, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  FEFaceValues<2>    ffv(fe, fquad, update_values | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);

  const Elastic es = elastic(m.stator.effective_modulus_pa(), m.stator.poisson_ratio, m.stator.width_m,
                             m.stator.density_kg_m3, now.v_w, plane_stress);
  // massless layer by default (T_c = 0, Sec. 2.2.1); optional convected inertia with v_d
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m,
                             scene.fem->layer_inertia ? m.layer.density_kg_m3 : 0.0, now.v_d, plane_stress);
  const Elastic er = elastic(m.rotor.youngs_modulus_pa, m.rotor.poisson_ratio, m.rotor.width_m,
                             m.rotor.density_kg_m3, now.v_d, plane_stress);
  const double hs = m.stator.height_m;
  // rotor foundation k_r on the fluctuation u_z - w_r0 of the rotor top (Sec. 3.3: all of the
  // preload goes through the contact); without contact the rotor is held by k_r (or, for k_r = 0,
  // by a weak spring: it carries no load then) and w_r0 = 0
  const double k_rotor = now.contact ? m.rotor.foundation_n_m2
                                    : std::max(m.rotor.foundation_n_m2, 1e-6 * kappa_wr / m.wavelength_m);
  const double p_line = now.contact ? preload_total / m.wavelength_m : 0.0; // preload per unit length

  std::vector<types::global_dof_index> idx(nd);

  // bulk: both bodies
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    if (!mine(cell->active_cell_index(), triangulation.n_active_cells()))
      continue;
    const bool   stator = cell->material_id() == stator_id, rotor = cell->material_id() == rotor_id;
    const auto  &e      = stator ? es : rotor ? er : el;
    fv.reinit(cell);
    cell->get_dof_indices(idx);
    const auto         l = cell_dofs(cell, idx);
    const unsigned int n = l.size();
    FullMatrix<double> A(n, n);
    Vector<double>     r(n);
    add_bulk_cell_matrix(e, fv, A);
    if (stator || rotor)
      for (unsigned int q = 0; q < quad.size(); ++q)
      {
        const double JxW = fv.JxW(q);
        const double x = fv.quadrature_point(q)[0], z = fv.quadrature_point(q)[1];
        for (unsigned int i = 0; i < nd; ++i)
          if (stator)
          {
            A(i, nd) += kappa_x * fv[disp].value(i, q)[0] * JxW; // mean u_x multiplier
            A(nd, i) += kappa_x * fv[disp].value(i, q)[0] * JxW;
            // eigenstress sigma0_xx = M~ z / I_s, zero axial resultant (beam: -int M dw''), eq. (21)
            A(i, nd + 1) += 12.0 * moment_shape(x) * z / (hs * hs * hs) * fv[disp].symmetric_gradient(i, q)[0][0] * JxW;
          }
          else
          {
            A(i, nd) += kappa_xr * fv[disp].value(i, q)[0] * JxW; // rotor mean u_x: its reaction is the load
            A(nd, i) += kappa_xr * fv[disp].value(i, q)[0] * JxW;
          }
      }
    if (rotor && cell->face(3)->at_boundary() && cell->face(3)->boundary_id() == l_top)
    { // foundation k_r (u_z - w_r0) and the preload on the rotor top; w_r0's row: lambda w_r0 = int u_z
      ffv.reinit(cell, 3);
      for (unsigned int q = 0; q < fquad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const double vi = ffv[disp].value(i, q)[1], JxW = ffv.JxW(q);
          for (unsigned int j = 0; j < nd; ++j)
            A(i, j) += k_rotor * vi * ffv[disp].value(j, q)[1] * JxW;
          A(i, nd + 1) -= k_rotor * vi * JxW;
          if (now.contact)
            A(nd + 1, i) -= kappa_wr * vi * JxW;
          r(i) += p_line * vi * JxW; // eq. (26): the preload p as a pressure on the rotor top
        }
    }
    if (stator && cell->face(2)->at_boundary() && cell->face(2)->boundary_id() == s_bottom)
    { // stator foundation k_s (per unit length, vertical)
      ffv.reinit(cell, 2);
      for (unsigned int q = 0; q < fquad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
          for (unsigned int j = 0; j < nd; ++j)
            A(i, j) += m.stator.foundation_n_m2 * ffv[disp].value(i, q)[1] * ffv[disp].value(j, q)[1] *
                       ffv.JxW(q);
    }
    // the operator is linear in (u, lambda_x, M^, lambda_xr, w_r0): r = A U (+ preload)
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        r(i) += A(i, j) * solution(l[j]);
    if (with_jacobian)
      constraints.distribute_local_to_global(A, r, l, jacobian_matrix, residual);
    else
      constraints.distribute_local_to_global(r, l, residual);
  }
}

void PlanarModel::assemble_extra_rows(const bool jacobian_here)
{
  const auto &m = scene.motor;
  if (have_viscous && now.damping_scale > 0) // Kelvin-Voigt layer, linear in U
  {
    Vector<double> r(n_total);
    viscous_matrix.vmult(r, solution);
    const double scale = now.damping_scale * now.v_d;
    residual.add(scale, r);
    if (jacobian_here)
      for (types::global_dof_index i = 0; i < n_total; ++i)
        for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
          jacobian_matrix.add(i, it->column(), scale * it->value());
  }

  if (now.contact)
  {
    if (!flexible())
      residual(i_wr) += preload_total; // eq. (26): the preload p over one wavelength
    if (jacobian_here && !upper_mesh())
      jacobian_matrix.add(i_wr, i_wr, 1e-9 * k_z_eff * m.wavelength_m); // guards an empty contact set
  }
  if (flexible())
  { // w_r0 = mean rotor-top u_z (its coupling to u_z is in the bulk loop); 0 without contact
    residual(i_wr) += kappa_wr * m.wavelength_m * solution(i_wr);
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, kappa_wr * m.wavelength_m);
  }
  else if (!now.contact && !continuum())
  {
    residual(i_wr) += solution(i_wr); // no contact: w_r0 = 0, decoupled
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, 1.0);
  }
  else if (!now.contact)
  {
    // no contact, continuum layer: the layer hangs on the rotor; hold w_r0 = 0
    residual(i_wr) += kappa_A * solution(i_wr);
    if (jacobian_here)
      jacobian_matrix.add(i_wr, i_wr, kappa_A);
  }

  if (!flexible()) // no rotor mesh: lambda_xr = 0
  {
    residual(i_rx) += kappa_A * solution(i_rx);
    if (jacobian_here)
      jacobian_matrix.add(i_rx, i_rx, kappa_A);
  }
}
} // namespace usm::fem::planar

// The layer models (fem/planar). The point Kelvin-Voigt layer, eq. (40), is a force law on the
// contact pairs (normal_contact.cpp, tangential.cpp); the continuum layer is a meshed body whose
// Kelvin-Voigt damping is the viscous operator built here, checked by its dissipation per cycle.
#include "planar_model.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

namespace usm::fem
{
namespace planar
{
void PlanarModel::make_viscous_operator(DynamicSparsityPattern &dsp)
{
  // The strain of C0 elements jumps across faces, so an element-local dx eps is not a consistent
  // strain rate. Instead the nodal material velocity u_dot = v_d M_L^-1 C_x u (lumped mass, FE_Q
  // on Gauss-Lobatto points: positive row sums) is interpolated and sigma_visc = theta C:eps(u_dot).
  const auto &m = scene.motor;
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m, 0.0, 0.0, plane_stress);
  const double theta = d.theta_c * m.layer.normal_damping_factor; // eq. (28)
  const unsigned int nd = fe.n_dofs_per_cell();
  DynamicSparsityPattern dl(n_total);
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      cell->get_dof_indices(idx);
      constraints.add_entries_local_to_global(idx, dl, false);
    }
  layer_sparsity.copy_from(dl);
  SparseMatrix<double> K(layer_sparsity), C(layer_sparsity);
  Vector<double>       lumped(n_total);
  QGauss<2>            quad(degree + 1);
  FEValues<2>          fv(fe, quad, update_values | update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      FullMatrix<double> Kc(nd, nd), Cc(nd, nd);
      Vector<double>     mc(nd);
      fv.reinit(cell);
      add_bulk_cell_matrix(el, fv, Kc); // massless: the elastic part alone
      for (unsigned int q = 0; q < quad.size(); ++q)
        for (unsigned int i = 0; i < nd; ++i)
        {
          const auto vi = fv[disp].value(i, q);
          mc(i) += (vi[0] + vi[1]) * fv.JxW(q);
          for (unsigned int j = 0; j < nd; ++j)
          {
            const auto gj = fv[disp].gradient(j, q);
            Cc(i, j) += (vi[0] * gj[0][0] + vi[1] * gj[1][0]) * fv.JxW(q);
          }
        }
      cell->get_dof_indices(idx);
      constraints.distribute_local_to_global(Kc, idx, K);
      constraints.distribute_local_to_global(Cc, idx, C);
      constraints.distribute_local_to_global(mc, idx, lumped);
    }
  // P = v_d M_L^-1 C_x on the free layer dofs (times v_d at assembly: v_r changes). The rows of
  // constrained dofs and of w_r0 (rigid rotor) are zero and stay out of P's pattern: else K P
  // carries the structural block K(:, w_r0) P(w_r0, :), dense over the layer top and all zeros,
  // which the direct solver factors as such.
  const auto free_row = [&](const types::global_dof_index i) {
    return i < n_dofs && body_of_dof[i] != 0 && !constraints.is_constrained(i) && lumped(i) > 0;
  };
  DynamicSparsityPattern dp(n_total);
  for (types::global_dof_index i = 0; i < n_total; ++i)
    if (free_row(i))
      for (auto it = C.begin(i); it != C.end(i); ++it)
        dp.add(i, it->column());
  derivative_sparsity.copy_from(dp);
  SparseMatrix<double> &P = material_derivative;
  P.reinit(derivative_sparsity);
  for (types::global_dof_index i = 0; i < n_total; ++i)
    if (free_row(i))
      for (auto it = C.begin(i); it != C.end(i); ++it)
        P.set(i, it->column(), it->value() / lumped(i));
  viscous_sparsity.copy_from(dl);
  viscous_matrix.reinit(viscous_sparsity); // mmult rebuilds this pattern to that of K P
  K.mmult(viscous_matrix, P, Vector<double>(), true);
  viscous_matrix *= theta;
  have_viscous = true;
  for (types::global_dof_index i = 0; i < n_total; ++i)
    for (auto it = viscous_matrix.begin(i); it != viscous_matrix.end(i); ++it)
      dsp.add(i, it->column());
}

LayerDissipation PlanarModel::layer_dissipation()
{
  require(continuum() && !flexible(), "layer dissipation check: needs layer_model = continuum and a rigid rotor");
  make_grid();
  setup_system();
  require(have_viscous, "layer dissipation check: the layer has no damping (tan delta = 0)");
  const auto  &m  = scene.motor;
  const double a  = 1e-6, z_top = 0.5 * m.stator.height_m + m.layer.height_m;
  // the traveling field at the layer's support points (top: u = 0, the rigid rotor with w_r0 = 0)
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  solution = 0;
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      cell->get_dof_indices(idx);
      for (unsigned int j = 0; j < nd; ++j)
      {
        const Point<2> x = cell->vertex(0) + Point<2>(fe.unit_support_point(j)[0] * (cell->vertex(1)[0] - cell->vertex(0)[0]),
                                                       fe.unit_support_point(j)[1] * (cell->vertex(2)[1] - cell->vertex(0)[1]));
        const double f = a * (z_top - x[1]) / m.layer.height_m;
        solution(idx[j]) = fe.system_to_component_index(j).first == 0 ? f * std::cos(d.k * x[0]) : f * std::sin(d.k * x[0]);
      }
    }
  constraints.distribute(solution);
  // stored energy 1/2 u^T K_l u by quadrature; viscous power v_d^2 (P u)^T V u = v_d^2 theta (Pu)^T K_l (Pu)
  const Elastic el = elastic(m.layer.youngs_modulus_pa, m.layer.poisson_ratio, m.contact_width_m, 0.0, 0.0, plane_stress);
  QGauss<2>     quad(degree + 1);
  FEValues<2>   fv(fe, quad, update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  std::vector<SymmetricTensor<2, 2>> eps(quad.size());
  double U = 0;
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() == layer_id)
    {
      fv.reinit(cell);
      fv[disp].get_function_symmetric_gradients(solution, eps);
      for (unsigned int q = 0; q < quad.size(); ++q)
        U += 0.5 * el.stiffness(eps[q], eps[q]) * fv.JxW(q);
    }
  Vector<double> Pu(n_total), VU(n_total);
  material_derivative.vmult(Pu, solution);
  viscous_matrix.vmult(VU, solution);
  LayerDissipation r;
  r.power_w         = now.v_d * now.v_d * (Pu * VU);
  r.stored_energy_j = U;
  const double omega = d.k * std::abs(now.v_d), period = m.wavelength_m / std::abs(now.v_d);
  r.loss_factor = r.power_w * period / (4 * M_PI * U);
  r.expected    = d.theta_c * m.layer.normal_damping_factor * omega;
  r.n_dofs      = n_total;
  return r;
}
} // namespace planar

LayerDissipation layer_dissipation_per_cycle(const Scene &scene)
{
  SolveOptions o;
  o.verbose = false;
  planar::PlanarModel model(scene, o);
  return model.layer_dissipation();
}
} // namespace usm::fem

// DoFs and constraints (fem/planar): FE_Q^2 on all bodies, the extra unknowns (w_r0, lambda_x,
// M^, lambda_xr, the slip g per interface node), periodicity, the bond to the rigid rotor and the
// sparsity pattern of the Jacobian.
#include "planar_model.h"

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

namespace usm::fem::planar
{
void PlanarModel::setup_system()
{
  number_dofs();
  make_constraints();
  find_contact_pairs();
  if (opts.tangential)
  {
    make_interface_nodes();
    i_g0 = n_total;
    n_total += nodes.size();
  }
  make_sparsity_pattern();
}

void PlanarModel::number_dofs()
{
  dof_handler.reinit(triangulation);
  dof_handler.distribute_dofs(fe);
  n_dofs  = dof_handler.n_dofs();
  i_wr    = n_dofs;
  i_lx    = n_dofs + 1;
  i_M     = n_dofs + 2;
  i_rx    = n_dofs + 3;
  n_total = n_dofs + 4;

  body_of_dof.assign(n_dofs, 1);
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto &cell : dof_handler.active_cell_iterators())
    if (cell->material_id() != layer_id) // the layer-rotor interface counts as rotor
    {
      cell->get_dof_indices(dofs);
      for (auto i : dofs)
        body_of_dof[i] = cell->material_id() == stator_id ? 0 : 2;
    }
}

void PlanarModel::make_constraints()
{
  constraints.clear();
  {
    std::vector<GridTools::PeriodicFacePair<DoFHandler<2>::cell_iterator>> pairs;
    GridTools::collect_periodic_faces(dof_handler, s_left, s_right, 0, pairs);
    if (upper_mesh())
      GridTools::collect_periodic_faces(dof_handler, l_left, l_right, 0, pairs);
    DoFTools::make_periodicity_constraints<2, 2, double>(pairs, constraints);
  }
  if (continuum() && !flexible()) // layer bonded to the rigid rotor: u_x = 0, u_z = w_r0
  {
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (unsigned int f = 0; f < 4; ++f)
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == l_top)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
          {
            if (constraints.is_constrained(face_dofs[i]))
              continue;
            constraints.add_line(face_dofs[i]);
            if (fe.face_system_to_component_index(i).first == 1)
              constraints.add_entry(face_dofs[i], i_wr, 1.0);
          }
        }
  }
  constraints.close();
}

void PlanarModel::make_sparsity_pattern()
{
  DynamicSparsityPattern dsp(n_total);
  const unsigned int nd = fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> idx(nd);
  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(idx);
    constraints.add_entries_local_to_global(cell_dofs(cell, idx), dsp, false);
  }
  for (std::size_t p = 0; p < contact_pairs.size(); ++p)
    constraints.add_entries_local_to_global(pair_dofs(p), dsp, false);
  for (std::size_t j = 0; j < nodes.size(); ++j)
  {
    auto l = pair_dofs(nodes[j].pair);
    l.push_back(i_g0 + j);
    l.push_back(i_g0 + (j + 1) % nodes.size());
    constraints.add_entries_local_to_global(l, dsp, false);
  }
  for (auto i : {i_wr, i_lx, i_M, i_rx})
    dsp.add(i, i);
  if (continuum() && d.theta_c * scene.motor.layer.normal_damping_factor > 0)
    make_viscous_operator(dsp);
  sparsity.copy_from(dsp);
  jacobian_matrix.reinit(sparsity);
  solution.reinit(n_total);
  residual.reinit(n_total);
}

std::vector<types::global_dof_index> PlanarModel::cell_dofs(const DoFHandler<2>::active_cell_iterator &cell,
                                                            const std::vector<types::global_dof_index> &idx) const
{
  auto l = idx;
  if (cell->material_id() == stator_id)
    l.insert(l.end(), {i_lx, i_M});
  else if (cell->material_id() == rotor_id)
  {
    l.push_back(i_rx);
    if (cell->face(3)->at_boundary()) // the top row: foundation about w_r0 and w_r0's own row
      l.push_back(i_wr);
  }
  return l;
}

std::vector<types::global_dof_index> PlanarModel::pair_dofs(const std::size_t p) const
{
  const auto &[sc, uc] = contact_pairs[p];
  std::vector<types::global_dof_index> l(fe.n_dofs_per_cell()), idx(fe.n_dofs_per_cell());
  sc->get_dof_indices(l);
  if (upper_mesh())
  {
    uc->get_dof_indices(idx);
    l.insert(l.end(), idx.begin(), idx.end());
  }
  else
    l.push_back(i_wr);
  return l;
}
} // namespace usm::fem::planar

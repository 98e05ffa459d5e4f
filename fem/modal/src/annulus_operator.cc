// Harmonic operator of the stator annulus (formulation.md §6): mesh, FE space, clamp and the cell
// matrices of K(n), M for circumferential order n. Engineering strains of one harmonic:
//   eps_rr = U_r,r   eps_tt = (U_r + n U_t) / r   eps_zz = U_z,z   gamma_rz = U_r,z + U_z,r
//   gamma_rt = U_t,r - (U_t + n U_r) / r          gamma_tz = U_t,z - n U_z / r
// with r dr dz integration. n = 0 leaves U_t as the torsional field (u_theta = U_t).
#include <usm/fem/annulus_operator.h>
#include <usm/fem/mesh_cache.hpp>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <cmath>

#include <fstream>

namespace usm::fem
{
using namespace dealii;

AnnulusHarmonicOperator::AnnulusHarmonicOperator(const AxisymmetricProblem &problem)
  : p(problem), fe_(FE_Q<2>(problem.degree), 3), dofs_(tria), D_solid(6, 6), D_tooth(6, 6)
{
  AssertThrow(p.outer_radius_m > p.inner_radius_m && p.inner_radius_m > 0 && p.height_m > 0,
              ExcMessage("axisymmetric stator: need 0 < r_i < r_a and h > 0"));
  const double width = p.outer_radius_m - p.inner_radius_m;
  // the annulus may be the contact strip itself (the slender limit against the planar strip)
  strip_only_ = p.contact_width_m > 0 && std::abs(p.contact_width_m - width) <= 1e-12 * width;
  AssertThrow(p.contact_width_m < width || strip_only_,
              ExcMessage("axisymmetric stator: the contact strip is wider than the annulus"));
  AssertThrow(!strip_only_ || p.tooth_height_m == 0,
              ExcMessage("axisymmetric stator: an annulus that is the contact strip has no tooth ring"));
  AssertThrow(p.foundation_n_m3 >= 0, ExcMessage("axisymmetric stator: negative foundation"));
  AssertThrow(p.tooth_height_m == 0 || (p.contact_width_m > 0 && p.tooth_height_m < p.height_m &&
                                        p.tooth_fill > 0 && p.tooth_fill <= 1),
              ExcMessage("axisymmetric stator: a tooth ring needs the strip width, 0 < h_t < h, "
                         "0 < fill <= 1"));
  // Without a contact strip the mesh still has two blocks; the outer one is a quarter of the annulus.
  if (strip_only_)
  {
    // the strip alone: strip_cells x height_cells, with the tags of annulus_rz.geo (material 1;
    // edges inner 1, outer 2, bottom 3, top 4)
    GridGenerator::subdivided_hyper_rectangle(tria, {p.strip_cells, p.height_cells},
                                              Point<2>(p.inner_radius_m, 0), Point<2>(p.outer_radius_m, p.height_m));
    for (const auto &cell : tria.active_cell_iterators())
    {
      cell->set_material_id(1);
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary())
        {
          const Point<2> c = cell->face(f)->center();
          cell->face(f)->set_boundary_id(std::abs(c[0] - p.inner_radius_m) < 1e-9 * width ? inner_id
                                         : std::abs(c[0] - p.outer_radius_m) < 1e-9 * width ? outer_id
                                         : c[1] < 0.5 * p.height_m                           ? bottom_id
                                                                                             : top_id);
        }
    }
  }
  else
  {
    const double s = p.contact_width_m > 0 ? p.contact_width_m : 0.25 * width;
    const std::string file = generate_mesh(
      "annulus_rz.geo", {{"ri", p.inner_radius_m}, {"ra", p.outer_radius_m}, {"h", p.height_m}, {"s", s},
                         {"n1", double(p.radial_cells)}, {"n2", double(p.strip_cells)},
                         {"nz", double(p.height_cells)}, {"g", progression_for_ratio(p.radial_cell_ratio, p.radial_cells)},
                         {"ht", p.tooth_height_m}, {"nt", double(p.tooth_cells)}});
    GridIn<2> grid_in;
    grid_in.attach_triangulation(tria);
    std::ifstream in(file);
    grid_in.read_msh(in);
  }
  tria.refine_global(p.refinements);

  dofs_.distribute_dofs(fe_);
  constraints_.clear();
  if (p.clamp_inner)
    DoFTools::make_zero_boundary_constraints(dofs_, inner_id, constraints_);
  constraints_.close();
  // n = 0 without the clamp: the rigid rotation u_theta = c r pinned at the bottom inner corner
  constraints_torsion_pinned_.clear();
  constraints_torsion_pinned_.merge(constraints_);
  if (!p.clamp_inner)
  {
    const Point<2> corner(p.inner_radius_m, 0);
    for (const auto &cell : dofs_.active_cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        if (cell->vertex(v).distance(corner) < 1e-9 * width && !constraints_torsion_pinned_.is_constrained(
                                                                   cell->vertex_dof_index(v, 1)))
          constraints_torsion_pinned_.add_line(cell->vertex_dof_index(v, 1)); // component 1: U_theta
  }
  constraints_torsion_pinned_.close();

  // Solid: isotropic. Tooth ring: sigma_tt = 0 (slots interrupt the hoop direction), leaving plane
  // stress in (rr, zz), and every term times the fill factor.
  const double E = p.youngs_modulus_pa, nu = p.poisson_ratio;
  const double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  for (unsigned int a = 0; a < 3; ++a)
  {
    for (unsigned int b = 0; b < 3; ++b)
      D_solid(a, b) = lambda + (a == b ? 2 * mu : 0.0);
    D_solid(a + 3, a + 3) = mu;
    D_tooth(a + 3, a + 3) = p.tooth_fill * mu;
  }
  const double Ep = p.tooth_fill * E / (1 - nu * nu);
  D_tooth(0, 0) = D_tooth(2, 2) = Ep;
  D_tooth(0, 2) = D_tooth(2, 0) = Ep * nu;
}

std::array<double, 6> AnnulusHarmonicOperator::strain_row(const unsigned int c, const double N,
                                                          const Tensor<1, 2> &g, const double r, const double n)
{
  if (c == 0) // U_r
    return {{g[0], N / r, 0, g[1], -n * N / r, 0}};
  if (c == 1) // U_theta
    return {{0, n * N / r, 0, 0, g[0] - N / r, g[1]}};
  return {{0, 0, g[1], g[0], 0, -n * N / r}}; // U_z
}

void AnnulusHarmonicOperator::for_each_cell_matrix(const double n, const CellSink &sink) const
{
  const QGauss<2> quadrature(p.degree + 1);
  FEValues<2> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const QGauss<1> face_quadrature(p.degree + 1);
  FEFaceValues<2> face_values(mapping_, fe_, face_quadrature, update_values | update_quadrature_points | update_JxW_values);
  const unsigned int dofs_per_cell = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_K(dofs_per_cell, dofs_per_cell), cell_M(dofs_per_cell, dofs_per_cell);
  std::vector<types::global_dof_index> dofs(dofs_per_cell);
  std::vector<std::array<double, 6>> B(dofs_per_cell);
  for (const auto &cell : dofs_.active_cell_iterators())
  {
    const bool tooth = cell->material_id() == tooth_material_id;
    const FullMatrix<double> &D = elasticity(tooth);
    const double rho = density(tooth);
    fe_values.reinit(cell);
    cell_K = 0;
    cell_M = 0;
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double r = fe_values.quadrature_point(q)[0];
      const double w = r * fe_values.JxW(q);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        B[i] = strain_row(fe_.system_to_component_index(i).first, fe_values.shape_value(i, q),
                          fe_values.shape_grad(i, q), r, n);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        std::array<double, 6> Da{{0, 0, 0, 0, 0, 0}}; // D B_i
        for (unsigned int a = 0; a < 6; ++a)
          for (unsigned int b = 0; b < 6; ++b)
            Da[a] += D(a, b) * B[i][b];
        const unsigned int ci = fe_.system_to_component_index(i).first;
        for (unsigned int j = 0; j < dofs_per_cell; ++j)
        {
          double e = 0;
          for (unsigned int a = 0; a < 6; ++a)
            e += Da[a] * B[j][a];
          cell_K(i, j) += e * w;
          if (ci == fe_.system_to_component_index(j).first)
            cell_M(i, j) += rho * fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * w;
        }
      }
    }
    if (p.foundation_n_m3 > 0) // bottom foundation on U_z: int k_f N_i N_j r dr over z = 0
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == bottom_id)
        {
          face_values.reinit(cell, f);
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          {
            const double w = p.foundation_n_m3 * face_values.quadrature_point(q)[0] * face_values.JxW(q);
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              if (fe_.system_to_component_index(i).first == 2)
                for (unsigned int j = 0; j < dofs_per_cell; ++j)
                  if (fe_.system_to_component_index(j).first == 2)
                    cell_K(i, j) += face_values.shape_value(i, q) * face_values.shape_value(j, q) * w;
          }
        }
    cell->get_dof_indices(dofs);
    sink(cell_K, cell_M, dofs);
  }
}
} // namespace usm::fem

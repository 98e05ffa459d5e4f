// Axisymmetric stator annulus with circumferential harmonic n (formulation.md §6):
// u_r = U_r cos n theta, u_theta = U_theta sin n theta, u_z = U_z cos n theta on an r-z mesh.
// Engineering strains of one harmonic (the cos/sin factors integrate to the same pi, or 2 pi for
// n = 0, in every term of K and M and cancel):
//   eps_rr = U_r,r   eps_tt = (U_r + n U_t) / r   eps_zz = U_z,z   gamma_rz = U_r,z + U_z,r
//   gamma_rt = U_t,r - (U_t + n U_r) / r          gamma_tz = U_t,z - n U_z / r
// with r dr dz integration. n = 0 leaves U_t as the torsional field (u_theta = U_t).
#include "eigensolver.h"

#include <usm/fem/mesh_cache.hpp>
#include <usm/results.hpp>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace usm::fem
{
namespace
{
using namespace dealii;

constexpr types::boundary_id inner_id = 1, top_id = 4;
constexpr types::material_id tooth_material_id = 2;

class AxisymmetricStator
{
public:
  explicit AxisymmetricStator(const AxisymmetricProblem &problem)
    : p(problem), fe(FE_Q<2>(problem.degree), 3), dof_handler(triangulation)
  {
    AssertThrow(p.outer_radius_m > p.inner_radius_m && p.inner_radius_m > 0 && p.height_m > 0,
                ExcMessage("axisymmetric stator: need 0 < r_i < r_a and h > 0"));
    AssertThrow(p.contact_width_m < p.outer_radius_m - p.inner_radius_m,
                ExcMessage("axisymmetric stator: the contact strip is wider than the annulus"));
    AssertThrow(p.tooth_height_m == 0 || (p.contact_width_m > 0 && p.tooth_height_m < p.height_m &&
                                          p.tooth_fill > 0 && p.tooth_fill <= 1),
                ExcMessage("axisymmetric stator: a tooth ring needs the strip width, 0 < h_t < h, "
                           "0 < fill <= 1"));
  }

  AxisymmetricResult run(const std::string &vtu_file);

private:
  void make_grid();
  void setup_system();
  void assemble_system();
  AxisymmetricResult solve();
  void output_results(const AxisymmetricResult &result, const std::string &vtu_file) const;

  /// Plate estimate D (n / r_a)^4 / (rho h): scale of the bending spectrum at harmonic n.
  double spectral_scale() const
  {
    const double E = p.youngs_modulus_pa, nu = p.poisson_ratio;
    const double kn = std::max<double>(p.harmonic, 1) / p.outer_radius_m;
    const double plate = E * p.height_m * p.height_m * std::pow(kn, 4) / (12 * p.density_kg_m3 * (1 - nu * nu));
    const double c_t2 = E / (2 * (1 + nu) * p.density_kg_m3);
    const double shear = c_t2 * std::pow(M_PI / (p.outer_radius_m - p.inner_radius_m), 2);
    return std::max(plate, shear);
  }

  AxisymmetricProblem       p;
  Triangulation<2>          triangulation;
  FESystem<2>               fe;
  DoFHandler<2>             dof_handler;
  MappingQ1<2>              mapping;
  AffineConstraints<double> constraints;
  SparsityPattern           sparsity_pattern;
  PETScWrappers::SparseMatrix stiffness_matrix, mass_matrix;
  std::vector<Vector<double>> modes;
};

void AxisymmetricStator::make_grid()
{
  // Without a contact strip the mesh still has two blocks; the outer one is a quarter of the annulus.
  const double s = p.contact_width_m > 0 ? p.contact_width_m : 0.25 * (p.outer_radius_m - p.inner_radius_m);
  const std::string file = generate_mesh(
    "annulus_rz.geo", {{"ri", p.inner_radius_m}, {"ra", p.outer_radius_m}, {"h", p.height_m}, {"s", s},
                       {"n1", double(p.radial_cells)}, {"n2", double(p.strip_cells)},
                       {"nz", double(p.height_cells)}, {"g", p.radial_grading},
                       {"ht", p.tooth_height_m}, {"nt", double(p.tooth_cells)}});
  GridIn<2> grid_in;
  grid_in.attach_triangulation(triangulation);
  std::ifstream in(file);
  grid_in.read_msh(in);
  triangulation.refine_global(p.refinements);
}

void AxisymmetricStator::setup_system()
{
  dof_handler.distribute_dofs(fe);
  constraints.clear();
  if (p.clamp_inner)
    DoFTools::make_zero_boundary_constraints(dof_handler, inner_id, constraints);
  constraints.close();
  DynamicSparsityPattern dsp(dof_handler.n_dofs());
  DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  sparsity_pattern.copy_from(dsp);
  stiffness_matrix.reinit(sparsity_pattern);
  mass_matrix.reinit(sparsity_pattern);
}

void AxisymmetricStator::assemble_system()
{
  const double E = p.youngs_modulus_pa, nu = p.poisson_ratio, n = p.harmonic;
  const double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const QGauss<2> quadrature(p.degree + 1);
  FEValues<2> fe_values(mapping, fe, quadrature,
                        update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
  FullMatrix<double> cell_K(dofs_per_cell, dofs_per_cell), cell_M(dofs_per_cell, dofs_per_cell);
  std::vector<types::global_dof_index> dofs(dofs_per_cell);
  // B rows: eps_rr, eps_tt, eps_zz, gamma_rz, gamma_rt, gamma_tz
  std::vector<std::array<double, 6>> B(dofs_per_cell);

  // Elasticity in the order (eps_rr, eps_tt, eps_zz, gamma_rz, gamma_rt, gamma_tz). Solid: isotropic.
  // Tooth ring: sigma_tt = 0 (slots interrupt the hoop direction), leaving plane stress in
  // (rr, zz), and every term and the density times the fill factor.
  FullMatrix<double> D_solid(6, 6), D_tooth(6, 6);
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

  for (const auto &cell : dof_handler.active_cell_iterators())
  {
    const bool tooth = cell->material_id() == tooth_material_id;
    const FullMatrix<double> &D = tooth ? D_tooth : D_solid;
    const double rho = tooth ? p.tooth_fill * p.density_kg_m3 : p.density_kg_m3;
    fe_values.reinit(cell);
    cell_K = 0;
    cell_M = 0;
    for (unsigned int q = 0; q < quadrature.size(); ++q)
    {
      const double r = fe_values.quadrature_point(q)[0];
      const double w = r * fe_values.JxW(q);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        const unsigned int c = fe.system_to_component_index(i).first;
        const double N = fe_values.shape_value(i, q);
        const Tensor<1, 2> g = fe_values.shape_grad(i, q); // (d/dr, d/dz)
        B[i] = {{0, 0, 0, 0, 0, 0}};
        if (c == 0) // U_r
          B[i] = {{g[0], N / r, 0, g[1], -n * N / r, 0}};
        else if (c == 1) // U_theta
          B[i] = {{0, n * N / r, 0, 0, g[0] - N / r, g[1]}};
        else // U_z
          B[i] = {{0, 0, g[1], g[0], 0, -n * N / r}};
      }
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        std::array<double, 6> Da{{0, 0, 0, 0, 0, 0}}; // D B_i
        for (unsigned int a = 0; a < 6; ++a)
          for (unsigned int b = 0; b < 6; ++b)
            Da[a] += D(a, b) * B[i][b];
        const unsigned int ci = fe.system_to_component_index(i).first;
        for (unsigned int j = 0; j < dofs_per_cell; ++j)
        {
          double e = 0;
          for (unsigned int a = 0; a < 6; ++a)
            e += Da[a] * B[j][a];
          cell_K(i, j) += e * w;
          if (ci == fe.system_to_component_index(j).first)
            cell_M(i, j) += rho * fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * w;
        }
      }
    }
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(cell_K, dofs, stiffness_matrix);
    constraints.distribute_local_to_global(cell_M, dofs, mass_matrix);
  }
  stiffness_matrix.compress(VectorOperation::add);
  mass_matrix.compress(VectorOperation::add);
}

AxisymmetricResult AxisymmetricStator::solve()
{
  AxisymmetricResult result;
  result.n_dofs = dof_handler.n_dofs();
  const double scale  = spectral_scale();
  // Clamped: K is definite, the lowest modes are nearest 0. Free: rigid-body modes at 0 make K
  // singular, so shift slightly below.
  const double target = std::isfinite(p.solver.target_omega2) ? p.solver.target_omega2
                        : p.clamp_inner                       ? 0.0
                                                              : -1e-3 * scale;
  internal::isolate_constrained_dofs(constraints, stiffness_matrix, mass_matrix, 1e4 * std::max(scale, std::abs(target)));
  const internal::EigenPairs pairs = internal::solve_generalized(stiffness_matrix, mass_matrix, p.solver, target);
  result.solve_time_s = pairs.solve_time_s;

  const QGauss<2> quadrature(p.degree + 1);
  FEValues<2> fe_values(mapping, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
  std::vector<Vector<double>> u_q(quadrature.size(), Vector<double>(3));
  bool found = false;
  for (unsigned int m = 0; m < pairs.omega2.size(); ++m)
  {
    Vector<double> phi(dof_handler.n_dofs());
    for (unsigned int i = 0; i < phi.size(); ++i)
      phi[i] = pairs.vectors[m][i];
    constraints.distribute(phi);
    std::array<double, 3> t_c{{0, 0, 0}};
    double t = 0, t_base = 0, t_base_z = 0; // the base (solid) part decides what bends
    for (const auto &cell : dof_handler.active_cell_iterators())
    {
      fe_values.reinit(cell);
      fe_values.get_function_values(phi, u_q);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
      {
        const double w = fe_values.quadrature_point(q)[0] * fe_values.JxW(q);
        for (unsigned int c = 0; c < 3; ++c)
          t_c[c] += u_q[q][c] * u_q[q][c] * w;
        t += u_q[q].norm_sqr() * w;
        if (cell->material_id() != tooth_material_id)
        {
          t_base += u_q[q].norm_sqr() * w;
          t_base_z += u_q[q][2] * u_q[q][2] * w;
        }
      }
    }
    ModeInfo info;
    info.omega2        = pairs.omega2[m];
    info.frequency_hz  = std::sqrt(std::max(info.omega2, 0.0)) / (2 * M_PI);
    info.bending_score = t_base_z / t_base;
    info.cos_share     = 0;
    info.residual      = pairs.residuals[m];
    if (!found && info.bending_score > 0.5 && info.omega2 > 1e-6 * scale)
    {
      result.operational = m;
      found = true;
    }
    result.modes.push_back(info);
    result.component_shares.push_back({{t_c[0] / t, t_c[1] / t, t_c[2] / t}});
    modes.push_back(std::move(phi));
  }
  if (!found)
    throw EigenSolverError(fmt::format("axisymmetric stator: none of the {} lowest eigenpairs of harmonic "
                                       "n = {} is a bending mode (U_z share of the base > 1/2)",
                                       pairs.omega2.size(), p.harmonic));

  // U_z on the top surface across the contact strip [r_a - s, r_a] (formulation.md §6).
  if (p.contact_width_m > 0)
  {
    std::vector<Point<2>> support_points(dof_handler.n_dofs());
    DoFTools::map_dofs_to_support_points(mapping, dof_handler, support_points);
    std::map<double, double> profile;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    const double r0 = p.outer_radius_m - p.contact_width_m * (1 + 1e-9);
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == top_id)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int i = 0; i < face_dofs.size(); ++i)
            if (fe.face_system_to_component_index(i).first == 2 && support_points[face_dofs[i]][0] >= r0)
              profile[support_points[face_dofs[i]][0]] = modes[result.operational][face_dofs[i]];
        }
    double lo = std::numeric_limits<double>::max(), hi = 0;
    for (const auto &[r, uz] : profile)
    {
      result.profile_r_m.push_back(r);
      result.profile_uz.push_back(uz);
      lo = std::min(lo, std::abs(uz));
      hi = std::max(hi, std::abs(uz));
    }
    result.radial_profile_ratio = hi / lo;
  }
  return result;
}

void AxisymmetricStator::output_results(const AxisymmetricResult &result, const std::string &vtu_file) const
{
  DataOut<2> data_out;
  data_out.attach_dof_handler(dof_handler);
  data_out.add_data_vector(modes[result.operational], std::vector<std::string>{"U_r", "U_theta", "U_z"});
  data_out.build_patches(mapping, p.degree);
  std::ostringstream out;
  data_out.write_vtu(out);
  usm::write_atomically(vtu_file, out.str());
}

AxisymmetricResult AxisymmetricStator::run(const std::string &vtu_file)
{
  Timer timer;
  make_grid();
  setup_system();
  assemble_system();
  AxisymmetricResult result = solve();
  if (!vtu_file.empty())
    output_results(result, vtu_file);
  result.wall_time_s = timer.wall_time();
  return result;
}
} // namespace

AxisymmetricResult solve_axisymmetric(const AxisymmetricProblem &problem, const std::string &vtu_file)
{
  return AxisymmetricStator(problem).run(vtu_file);
}
} // namespace usm::fem

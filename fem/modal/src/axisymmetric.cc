// Axisymmetric stator annulus with circumferential harmonic n (formulation.md §6):
// u_r = U_r cos n theta, u_theta = U_theta sin n theta, u_z = U_z cos n theta on an r-z mesh.
// The operator K(n), M (strains, tooth ring, clamp) is AnnulusHarmonicOperator
// (annulus_operator.cc), shared with the annular contact model; here: SLEPc modes, shares, profile.
#include "eigensolver.h"

#include <usm/fem/annulus_operator.h>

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

constexpr types::boundary_id top_id = AnnulusHarmonicOperator::top_id;
constexpr types::material_id tooth_material_id = AnnulusHarmonicOperator::tooth_material_id;

class AxisymmetricStator
{
public:
  explicit AxisymmetricStator(const AxisymmetricProblem &problem)
    : p(problem), op(problem), fe(op.fe()), dof_handler(op.dof_handler()), mapping(op.mapping()),
      constraints(op.constraints())
  {
  }

  AxisymmetricResult run(const std::string &vtu_file);

private:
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

  AxisymmetricProblem              p;
  AnnulusHarmonicOperator          op; ///< mesh, FE space, clamp and K(n), M (shared with fem/annular)
  const FESystem<2>               &fe;
  const DoFHandler<2>             &dof_handler;
  const MappingQ1<2>              &mapping;
  AffineConstraints<double>        constraints;
  SparsityPattern                  sparsity_pattern;
  PETScWrappers::SparseMatrix      stiffness_matrix, mass_matrix;
  std::vector<Vector<double>>      modes;
};

void AxisymmetricStator::setup_system()
{
  DynamicSparsityPattern dsp(dof_handler.n_dofs());
  DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  sparsity_pattern.copy_from(dsp);
  stiffness_matrix.reinit(sparsity_pattern);
  mass_matrix.reinit(sparsity_pattern);
}

void AxisymmetricStator::assemble_system()
{
  op.for_each_cell_matrix(p.harmonic, [&](const FullMatrix<double> &cell_K, const FullMatrix<double> &cell_M,
                                          const std::vector<types::global_dof_index> &dofs) {
    constraints.distribute_local_to_global(cell_K, dofs, stiffness_matrix);
    constraints.distribute_local_to_global(cell_M, dofs, mass_matrix);
  });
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

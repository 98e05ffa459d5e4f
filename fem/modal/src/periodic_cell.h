// The periodic cell's class (fem/modal, private): periodic_cell.cc holds its phases,
// periodic_cell_receptance.cc its receptances at the contact-force harmonics.
#pragma once

#include "eigensolver.h"

#include <usm/derived.hpp>
#include <usm/fem/modal.hpp>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <string>
#include <vector>

namespace usm::fem::periodic_cell
{
using namespace dealii;

// Material ids (Physical Surface) and boundary ids (Physical Curve) of meshes/periodic_cell.geo.
constexpr types::material_id stator_id = 1, layer_id = 2, rotor_id = 3;
constexpr types::boundary_id left_id = 1, right_id = 2, stator_bottom_id = 10, stator_top_id = 11,
                             layer_bottom_id = 20, layer_top_id = 21, rotor_bottom_id = 30,
                             rotor_top_id = 31;

/// Gauss rule on the part [x_lo, x_hi] of a horizontal straight face, in the face's unit
/// coordinate (from face vertex 0 to 1 in the cell's reference orientation).
inline Quadrature<1> face_interval_quadrature(const Triangulation<2>::cell_iterator &cell,
                                       const unsigned int face, const double x_lo, const double x_hi,
                                       const unsigned int n_points)
{
  const Point<2> v0 = cell->vertex(GeometryInfo<2>::face_to_cell_vertices(face, 0));
  const Point<2> v1 = cell->vertex(GeometryInfo<2>::face_to_cell_vertices(face, 1));
  const double   dx = v1[0] - v0[0];
  const QGauss<1> gauss(n_points);
  std::vector<Point<1>> points;
  std::vector<double>   weights;
  for (unsigned int q = 0; q < gauss.size(); ++q)
  {
    const double x = x_lo + gauss.point(q)[0] * (x_hi - x_lo);
    points.emplace_back((x - v0[0]) / dx);
    weights.push_back(gauss.weight(q) * (x_hi - x_lo) / std::abs(dx));
  }
  return Quadrature<1>(points, weights);
}

inline LameConstants lame(const BodyMaterial &m, const bool plane_stress)
{
  return lame_constants(m.youngs_modulus_pa, m.poisson_ratio, plane_stress);
}

class PeriodicCell
{
public:
  explicit PeriodicCell(const PeriodicCellProblem &problem);
  PeriodicCellResult run(const std::string &vtu_file);

private:
  void make_grid();
  void setup_system();
  void assemble_system();
  void add_face_springs(DynamicSparsityPattern *dsp);
  PeriodicCellResult solve();
  double   beam_estimate_omega2() const;
  double   timoshenko_estimate_omega2() const;
  double   contact_foundation_n_m2() const;
  void     solve_eigenpairs_and_classify(PeriodicCellResult &result);
  bool     has_operational_pair(const PeriodicCellResult &result) const;
  ModeInfo classify_mode(const Vector<double> &phi, unsigned int m, FEValues<2> &fe_values) const;
  void     choose_operational_pair(PeriodicCellResult &result) const;
  void compute_receptances(PeriodicCellResult &result) const;
  void output_results(const PeriodicCellResult &result, const std::string &vtu_file) const;

  const BodyMaterial &material(const types::material_id id) const;
  bool in_zone(const double x) const;

  PeriodicCellProblem p;
  bool                has_layer, has_rotor;
  double              k;

  Triangulation<2>          triangulation;
  FESystem<2>               fe;
  DoFHandler<2>             dof_handler;
  MappingQ1<2>              mapping;
  AffineConstraints<double> constraints;
  SparsityPattern           sparsity_pattern;
  PETScWrappers::SparseMatrix stiffness_matrix, mass_matrix;
  internal::EigenPairs      eigenpairs;
  std::vector<Vector<double>> modes;
};
} // namespace usm::fem::periodic_cell

// Internal (fem/planar): material and boundary ids of the planar mesh, the plane elastic constants
// and the bulk cell operator (elasticity + convected inertia) shared by the model and the
// manufactured-solution check.
#pragma once

#include <usm/derived.hpp>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/types.h>

namespace dealii
{
template <int dim, int spacedim>
class FEValues;
template <typename number>
class FullMatrix;
} // namespace dealii

namespace usm::fem::planar
{
constexpr dealii::types::material_id stator_id = 0, layer_id = 1, rotor_id = 2;
// boundary ids: stator left/right/bottom/top, layer left/right/bottom/top
constexpr dealii::types::boundary_id s_left = 0, s_right = 1, s_bottom = 2, s_top = 3;
constexpr dealii::types::boundary_id l_left = 10, l_right = 11, l_bottom = 12, l_top = 13;

struct Elastic
{
  double lambda, mu, width, rho_v2; ///< Lame constants (plane condition applied), b, rho v^2
  /// b C : a : e, the stiffness form per unit area (width b out of plane)
  double stiffness(const dealii::SymmetricTensor<2, 2> &a, const dealii::SymmetricTensor<2, 2> &e) const
  {
    return width * (lambda * trace(a) * trace(e) + 2 * mu * (a * e));
  }
};

/// A body's operator data: Lame constants of E, nu (usm::lame_constants: the plane condition
/// applied), out-of-plane width b, convected inertia rho v^2.
inline Elastic elastic(double E, double nu, double width, double rho, double v, bool plane_stress)
{
  const LameConstants l = lame_constants(E, nu, plane_stress);
  return {l.lambda, l.mu, width, rho * v * v};
}

/// Adds the bulk operator of one cell, b C : eps(phi_j) : eps(phi_i) - b rho v^2 (dx phi_j, dx phi_i)
/// (elasticity and the steady convected inertia), into A(i, j) for the cell's first n_dofs_per_cell
/// rows and columns (A may be larger: the extra unknowns a cell couples to come after).
void add_bulk_cell_matrix(const Elastic &e, const dealii::FEValues<2, 2> &fv, dealii::FullMatrix<double> &A);
} // namespace usm::fem::planar

// The harmonic operator of the stator annulus (formulation.md §6), shared by the axisymmetric
// modal model (fem/modal) and the annular contact model (fem/annular): the (r, z) mesh of
// meshes/annulus_rz.geo with the optional slotted tooth ring, the FE space, the clamp at r_i, and
// the optional bottom foundation (in K), the cell matrices of K(n) and M for circumferential order n
// with the ansatz
//   u_r = U_r cos n theta,  u_theta = U_theta sin n theta,  u_z = U_z cos n theta.
// The same (K, M) also governs the quarter-period shifted pattern (U_r sin, -U_theta cos, U_z sin).
// Internal to the FE libraries (deal.II types); usm/fem/modal.hpp and usm/fem/annular.hpp stay free
// of them.
#pragma once

#include <usm/fem/modal.hpp>

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>

#include <array>
#include <functional>
#include <vector>

namespace usm::fem
{
class AnnulusHarmonicOperator
{
public:
  static constexpr dealii::types::boundary_id inner_id = 1, outer_id = 2, bottom_id = 3, top_id = 4;
  static constexpr dealii::types::material_id tooth_material_id = 2;

  /// Mesh (gmsh, cached), DoFs and the clamp of `problem` (its `harmonic` is not used here).
  explicit AnnulusHarmonicOperator(const AxisymmetricProblem &problem);

  /// Engineering strains (eps_rr, eps_tt, eps_zz, gamma_rz, gamma_rt, gamma_tz) of shape function
  /// value N, gradient g = (d/dr, d/dz) in component c (0: U_r, 1: U_theta, 2: U_z) at radius r.
  static std::array<double, 6> strain_row(unsigned int c, double N, const dealii::Tensor<1, 2> &g, double r,
                                          double n);

  /// Elasticity matrix in the strain order of strain_row and the density of a cell: isotropic
  /// solid, or the tooth ring (sigma_tt = 0 condensed out, every term times the fill factor).
  const dealii::FullMatrix<double> &elasticity(bool tooth) const { return tooth ? D_tooth : D_solid; }
  double density(bool tooth) const { return tooth ? p.tooth_fill * p.density_kg_m3 : p.density_kg_m3; }

  using CellSink = std::function<void(const dealii::FullMatrix<double> &K, const dealii::FullMatrix<double> &M,
                                      const std::vector<dealii::types::global_dof_index> &dofs)>;
  /// Calls `sink` with every cell's K(n) and M (r dr dz integration; the cos/sin factors integrate
  /// to the same constant in every term and cancel). K includes the bottom foundation
  /// int k_f N_i N_j r dr over z = 0 on U_z (problem().foundation_n_m3 > 0 only).
  void for_each_cell_matrix(double n, const CellSink &sink) const;

  const AxisymmetricProblem               &problem() const { return p; }
  const dealii::Triangulation<2>          &triangulation() const { return tria; }
  const dealii::FESystem<2>               &fe() const { return fe_; }
  const dealii::DoFHandler<2>             &dof_handler() const { return dofs_; }
  const dealii::MappingQ1<2>              &mapping() const { return mapping_; }
  const dealii::AffineConstraints<double> &constraints() const { return constraints_; }
  /// The constraints of order n: constraints(), and for n = 0 without the clamp the rigid rotation
  /// (u_theta = c r, strain free at n = 0) pinned by U_theta = 0 at one node (the bottom inner
  /// corner). At n = 0 U_theta decouples from (U_r, U_z) and no normal load excites it, so the pin
  /// changes no response to such loads; it only removes the null space. (Orders n = 1 without the
  /// clamp keep the lateral rigid translation, which a vertical foundation does not hold; the
  /// annular model never uses n = 1.)
  const dealii::AffineConstraints<double> &constraints(double n) const
  {
    return n == 0 && !p.clamp_inner ? constraints_torsion_pinned_ : constraints_;
  }
  /// True if the annulus is the contact strip itself (contact_width_m = r_a - r_i): one block.
  bool strip_only() const { return strip_only_; }

private:
  AxisymmetricProblem               p;
  dealii::Triangulation<2>          tria;
  dealii::FESystem<2>               fe_;
  dealii::DoFHandler<2>             dofs_;
  dealii::MappingQ1<2>              mapping_;
  dealii::AffineConstraints<double> constraints_, constraints_torsion_pinned_;
  dealii::FullMatrix<double>        D_solid, D_tooth;
  bool                              strip_only_ = false;
};
} // namespace usm::fem

// Internal: the SLEPc generalised eigensolver shared by the modal models.
#pragma once

#include <usm/fem/modal.hpp>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <vector>

namespace usm::fem::internal
{
struct EigenPairs
{
  std::vector<double>                             omega2; ///< ascending
  std::vector<dealii::PETScWrappers::MPI::Vector> vectors;
  std::vector<double>                             residuals; ///< |K x - l M x| / |K x|
  double                                          solve_time_s = 0;
};

/// Rows and columns of constrained DoFs carry only a diagonal after
/// AffineConstraints::distribute_local_to_global; set them to K_ii = d, M_ii = d / spurious so that
/// their eigenvalue `spurious` lies far from the target (the default puts it near the discrete
/// spectrum of coarse meshes).
void isolate_constrained_dofs(const dealii::AffineConstraints<double> &constraints,
                              dealii::PETScWrappers::SparseMatrix &K,
                              dealii::PETScWrappers::SparseMatrix &M, double spurious_omega2);

/// K x = omega^2 M x, Krylov-Schur with shift-invert about `target` (EPS_GHEP, nearest eigenvalues
/// to the target), on MPI_COMM_SELF: every process holds the whole (small) problem and PETSc's own
/// sequential LU factorises K - target M. Throws EigenSolverError with the reason.
EigenPairs solve_generalized(const dealii::PETScWrappers::SparseMatrix &K,
                             const dealii::PETScWrappers::SparseMatrix &M,
                             const EigenSolverSettings &settings, double target);
} // namespace usm::fem::internal

#include "eigensolver.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/slepc_solver.h>
#include <deal.II/lac/slepc_spectral_transformation.h>
#include <deal.II/lac/solver_control.h>

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace usm::fem
{
struct ParallelEnvironment::Impl
{
  Impl(int &argc, char **&argv) : mpi(argc, argv, 1) {}
  dealii::Utilities::MPI::MPI_InitFinalize mpi;
};

ParallelEnvironment::ParallelEnvironment(int &argc, char **&argv)
  : impl(std::make_unique<Impl>(argc, argv))
{}

ParallelEnvironment::~ParallelEnvironment() = default;
} // namespace usm::fem

namespace usm::fem::internal
{
using namespace dealii;

void isolate_constrained_dofs(const AffineConstraints<double> &constraints,
                              PETScWrappers::SparseMatrix &K, PETScWrappers::SparseMatrix &M,
                              const double spurious_omega2)
{
  double       sum = 0;
  unsigned int n   = 0;
  for (unsigned int i = 0; i < K.m(); ++i)
    if (!constraints.is_constrained(i))
    {
      sum += std::abs(K.diag_element(i));
      ++n;
    }
  const double d = n > 0 ? sum / n : 1.0;
  for (unsigned int i = 0; i < K.m(); ++i)
    if (constraints.is_constrained(i))
    {
      K.set(i, i, d);
      M.set(i, i, d / spurious_omega2);
    }
  K.compress(VectorOperation::insert);
  M.compress(VectorOperation::insert);
}

EigenPairs solve_generalized(const PETScWrappers::SparseMatrix &K, const PETScWrappers::SparseMatrix &M,
                             const EigenSolverSettings &settings, const double target)
{
  const unsigned int n_dofs = K.m();
  if (settings.n_eigenpairs == 0 || settings.n_eigenpairs >= n_dofs)
    throw EigenSolverError(fmt::format("eigensolver: {} eigenpairs requested of a problem with {} DoFs",
                                       settings.n_eigenpairs, n_dofs));
  const MPI_Comm comm = MPI_COMM_SELF;

  EigenPairs result;
  Timer      timer;
  std::vector<PetscScalar>           values(settings.n_eigenpairs);
  std::vector<PETScWrappers::MPI::Vector> vectors(settings.n_eigenpairs,
                                                  PETScWrappers::MPI::Vector(comm, n_dofs, n_dofs));
  try
  {
    SolverControl control(settings.max_iterations, settings.tolerance, false, false);
    SLEPcWrappers::SolverKrylovSchur eigensolver(control, comm);
    SLEPcWrappers::TransformationShiftInvert shift_invert(
      comm, SLEPcWrappers::TransformationShiftInvert::AdditionalData(target));
    eigensolver.set_transformation(shift_invert);
    eigensolver.set_target_eigenvalue(target);
    eigensolver.set_which_eigenpairs(EPS_TARGET_MAGNITUDE);
    eigensolver.set_problem_type(EPS_GHEP);
    eigensolver.solve(K, M, values, vectors, settings.n_eigenpairs);
  }
  catch (const std::exception &e)
  {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw EigenSolverError(fmt::format(
      "SLEPc Krylov-Schur with shift-invert about omega^2 = {:.6g} 1/s^2 ({} eigenpairs, "
      "tolerance {:g}, at most {} iterations, {} DoFs) failed: {}",
      target, settings.n_eigenpairs, settings.tolerance, settings.max_iterations, n_dofs, what));
  }
  result.solve_time_s = timer.wall_time();

  std::vector<unsigned int> order(values.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return values[a] < values[b]; });

  PETScWrappers::MPI::Vector Kx(comm, n_dofs, n_dofs), Mx(comm, n_dofs, n_dofs);
  for (const unsigned int i : order)
  {
    K.vmult(Kx, vectors[i]);
    M.vmult(Mx, vectors[i]);
    const double kx_norm = Kx.l2_norm();
    Kx.add(-values[i], Mx);
    result.omega2.push_back(values[i]);
    result.residuals.push_back(kx_norm > 0 ? Kx.l2_norm() / kx_norm : Kx.l2_norm());
    result.vectors.push_back(vectors[i]);
  }
  return result;
}
} // namespace usm::fem::internal

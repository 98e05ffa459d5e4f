// Internal (fem/planar): the MPI layout and the sparse direct solver of the Newton steps. The
// PETSc types stay in direct_solver.cpp.
#pragma once

#include <mpi.h>

#include <memory>

namespace dealii
{
template <typename number>
class SparseMatrix;
template <typename number>
class Vector;
} // namespace dealii

namespace usm::fem::planar
{
/// The processes of `communicator` and this one's rank (a library user that never initialised MPI
/// runs as one).
unsigned int n_processes(MPI_Comm communicator);
unsigned int process_rank(MPI_Comm communicator);

/// Sparse direct solve of the Jacobian: UMFPACK in one process; under mpirun each process holds
/// its part of the Jacobian (the bulk cells and contact pairs it assembled, see PlanarModel::
/// assemble), the parts are added into a PETSc MPI matrix (rows in contiguous blocks, PETSc sends
/// the off-process rows to their owners) and MUMPS solves in parallel (the Jacobian is
/// nonsymmetric: K - v^2 M_x).
class DirectSolver
{
public:
  explicit DirectSolver(MPI_Comm communicator); ///< the processes that share the solves
  ~DirectSolver();
  void factorize(const dealii::SparseMatrix<double> &J);
  void solve(dealii::Vector<double> &x); // in place: right-hand side in, solution out

private:
  struct Implementation;
  std::unique_ptr<Implementation> impl;
};
} // namespace usm::fem::planar

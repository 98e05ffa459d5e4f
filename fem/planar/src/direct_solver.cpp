// The Newton steps' linear solver (fem/planar): UMFPACK in one process, MUMPS under mpirun.
#include "direct_solver.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace usm::fem::planar
{
using namespace dealii;

// MPI_COMM_SELF is answered without asking MPI: models on it may live in threads (the resonance's
// concurrent traces) of a process whose MPI allows calls from its main thread only
unsigned int n_processes(const MPI_Comm communicator)
{
  if (communicator == MPI_COMM_SELF)
    return 1;
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::n_mpi_processes(communicator) : 1;
}
unsigned int process_rank(const MPI_Comm communicator)
{
  if (communicator == MPI_COMM_SELF)
    return 0;
  return Utilities::MPI::job_supports_mpi() ? Utilities::MPI::this_mpi_process(communicator) : 0;
}

struct DirectSolver::Implementation
{
  explicit Implementation(const MPI_Comm c)
    : comm(c), n_proc(n_processes(c)), rank(process_rank(c))
  {}
  const MPI_Comm                   comm;
  const unsigned int               n_proc, rank;
  SparseDirectUMFPACK              umfpack;
  IndexSet                         owned;
  std::unique_ptr<PETScWrappers::MPI::SparseMatrix> A;
};

DirectSolver::DirectSolver(const MPI_Comm communicator)
  : impl(std::make_unique<Implementation>(communicator))
{}

DirectSolver::~DirectSolver() = default;

void DirectSolver::factorize(const SparseMatrix<double> &J)
{
  auto &[comm, n_proc, rank, umfpack, owned, A] = *impl;
  if (n_proc == 1)
  {
    umfpack.initialize(J);
    return;
  }
  const types::global_dof_index n = J.m();
  if (!A || owned.size() != n)
  {
    owned = IndexSet(n);
    owned.add_range(n * rank / n_proc, n * (rank + 1) / n_proc);
    A = std::make_unique<PETScWrappers::MPI::SparseMatrix>(); // PETSc objects only under MPI
    A->reinit(owned, owned, J.get_sparsity_pattern(), comm);
  }
  *A = 0;
  std::vector<PETScWrappers::MatrixBase::size_type> cols;
  std::vector<PetscScalar>                         vals;
  for (types::global_dof_index i = 0; i < n; ++i)
  {
    cols.clear(), vals.clear();
    for (auto it = J.begin(i); it != J.end(i); ++it)
      if (it->value() != 0)
        cols.push_back(it->column()), vals.push_back(it->value());
    if (!cols.empty())
      A->add(i, cols, vals);
  }
  A->compress(VectorOperation::add);
}

void DirectSolver::solve(Vector<double> &x)
{
  auto &[comm, n_proc, rank, umfpack, owned, A] = *impl;
  if (n_proc == 1)
  {
    umfpack.solve(x);
    return;
  }
  PETScWrappers::MPI::Vector b(owned, comm), y(owned, comm);
  for (const auto i : owned)
    b(i) = x(i);
  b.compress(VectorOperation::insert);
  SolverControl                     control(1, 0);
  PETScWrappers::SparseDirectMUMPS mumps(control, comm);
  mumps.solve(*A, y, b);
  x = Vector<double>(y); // gathered on every process
}
} // namespace usm::fem::planar

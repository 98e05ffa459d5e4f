// Independent FE solves at once: the one rule by which the planar model's solves share the
// machine's cores. Solves that build models of their own (a convergence study's members, an
// error bar's coarse and fine mesh, the resonance's traces) may run in threads of one process,
// each model then solving alone (MPI_COMM_SELF: no MPI call leaves a thread, see direct_solver.cpp);
// under mpirun they run one after the other on the processes' shared solver. Each solve is
// deterministic and owns its model, so the results are those of the solves run one after the other.
#pragma once

#include <usm/fem/planar.hpp>

#include <cstddef>
#include <functional>
#include <vector>

namespace usm::fem
{
/// True where independent solves may run at once: the solves' communicator has one process.
bool solves_may_run_concurrently(const SolveOptions &options);

/// How many of n_tasks run_independent_solves would run at once (1: one after the other).
std::size_t independent_solve_workers(const SolveOptions &options, bool concurrent, std::size_t n_tasks);

/// One independent solve: it builds its own models with the options it is given.
using IndependentSolve = std::function<void(const SolveOptions &)>;

/// Runs every task. Concurrently (`concurrent` and solves_may_run_concurrently(options)): at most
/// dealii::MultithreadInfo::n_cores() at once (the machine's cores: the programs set deal.II's own
/// thread limit to 1, so n_threads() would be 1), taken
/// in order, each given `options` with communicator MPI_COMM_SELF; otherwise one after the other
/// with `options`. `finished(i)`, if given, is called after task i ends without an exception, one
/// call at a time (for progress lines; an exception it throws is task i's). A task's exception is rethrown as a loop over the tasks would throw it: one
/// after the other, the first failure ends the run; at once, every task ends first, then the
/// exception of the first task (in task order) that threw is rethrown.
void run_independent_solves(const std::vector<IndependentSolve> &tasks, const SolveOptions &options, bool concurrent = true,
                            const std::function<void(std::size_t)> &finished = {});
} // namespace usm::fem

// Independent FE solves at once (independent_solves.hpp).
#include <usm/fem/independent_solves.hpp>
#include "direct_solver.h"

#include <deal.II/base/multithread_info.h> // n_cores(): the programs limit deal.II's own threads to 1 (MPI_InitFinalize)

#include <algorithm>
#include <atomic>
#include <exception>
#include <future>
#include <mutex>

namespace usm::fem
{
bool solves_may_run_concurrently(const SolveOptions &options) { return planar::n_processes(options.communicator) == 1; }

std::size_t independent_solve_workers(const SolveOptions &options, const bool concurrent, const std::size_t n_tasks)
{
  return std::max<std::size_t>(
    1, std::min<std::size_t>(n_tasks, concurrent && solves_may_run_concurrently(options) ? dealii::MultithreadInfo::n_cores() : 1));
}

void run_independent_solves(const std::vector<IndependentSolve> &tasks, const SolveOptions &options, const bool concurrent,
                            const std::function<void(std::size_t)> &finished)
{
  std::vector<std::exception_ptr> failures(tasks.size());
  std::mutex                      finished_mutex;
  auto run = [&](const std::size_t i, const SolveOptions &o) {
    try
    {
      tasks[i](o);
      if (finished)
      {
        const std::lock_guard<std::mutex> lock(finished_mutex);
        finished(i);
      }
    }
    catch (...) // the task's failure, or its progress line's: the task's, rethrown in task order
    {
      failures[i] = std::current_exception();
    }
  };
  const std::size_t workers = independent_solve_workers(options, concurrent, tasks.size());
  if (workers <= 1)
    for (std::size_t i = 0; i < tasks.size(); ++i)
    {
      run(i, options);
      if (failures[i]) // one after the other: the first failure ends the run, as a plain loop would
        std::rethrow_exception(failures[i]);
    }
  else
  {
    SolveOptions alone = options;
    alone.communicator = MPI_COMM_SELF;
    std::atomic<std::size_t>       next{0};
    std::vector<std::future<void>> running;
    for (std::size_t w = 0; w < workers; ++w)
      running.push_back(std::async(std::launch::async, [&] {
        for (std::size_t i = next++; i < tasks.size(); i = next++)
          run(i, alone);
      }));
    for (auto &r : running)
      r.get();
    for (const auto &f : failures)
      if (f)
        std::rethrow_exception(f);
  }
}
} // namespace usm::fem

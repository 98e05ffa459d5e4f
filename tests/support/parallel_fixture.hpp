// Boost.Test global fixture: MPI, PETSc and SLEPc initialised for a whole test program (the FE
// models' solvers need them), through the model library's ParallelEnvironment.
#pragma once

#include <usm/fem/modal.hpp>

#include <boost/test/unit_test.hpp>

#include <memory>

namespace usm::test
{
struct ParallelFixture
{
  ParallelFixture()
  {
    auto &suite = boost::unit_test::framework::master_test_suite();
    env         = std::make_unique<usm::fem::ParallelEnvironment>(suite.argc, suite.argv);
  }
  std::unique_ptr<usm::fem::ParallelEnvironment> env;
};
} // namespace usm::test

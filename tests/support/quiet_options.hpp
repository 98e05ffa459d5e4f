// The FE planar model's solve options without progress output, for the test programs of every FE
// model that runs the planar one (fem_planar, and fem_annular's slender limit against it).
#pragma once

#include <usm/fem/planar.hpp>

namespace usm::test
{
inline usm::fem::SolveOptions quiet()
{
  usm::fem::SolveOptions o;
  o.verbose = false;
  return o;
}
} // namespace usm::test

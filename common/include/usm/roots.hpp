// Bracketed scalar root finding, one implementation for every model: Boost's TOMS 748
// (Alefeld, Potra, Shi), which keeps the bracket and converges superlinearly.
#pragma once

#include <functional>

namespace usm
{
/// Root of f in the bracket [a, b] (f(a) and f(b) of opposite signs or zero, given as fa, fb),
/// to a bracket width below `tolerance`. Returns the midpoint of the final bracket. Throws
/// std::runtime_error if the bracket is not one or max_evaluations is exhausted; exceptions of f
/// propagate.
double bracketed_root(const std::function<double(double)> &f, double a, double fa, double b, double fb, double tolerance,
                      int max_evaluations = 200);
} // namespace usm

// The decomposition's rows (comparisons/src, private): what a row holds, how one is solved and
// its error bars; decomposition.cpp builds the chain of rows and runs it.
#pragma once

#include <usm/compare/decomposition.hpp>

#include <nlohmann/json.hpp>

#include <ctime>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace usm::compare::decomposition_rows
{
/// Processor time of this process since c0 (every thread's): the cost of the study apart from what
/// other programs on the machine take from its wall time.
inline double cpu_seconds_since(std::clock_t c0) { return double(std::clock() - c0) / CLOCKS_PER_SEC; }

/// Processor time of the calling thread: a row's cost apart from what other programs and the rows
/// solved beside it (decomposition.cpp solves the rows at once) take from its wall time.
inline double thread_cpu_seconds()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// The quantities of a row, in the order of the table; a row's delta has the same keys.
const std::vector<std::string> &quantities();

/// A row that could not be computed, or the start of one: every value absent (null), never 0.
nlohmann::json blank_row();

/// The family a row's error bar comes from (coarsest first) and which member the row itself is:
/// reduced rows N, 2N, 4N; FE rows the mesh coarsened by 4 and 2 (`kind` coarsened, where its
/// coarsest member keeps 16 x 4 cells) or coarsened and refined by 2 (bracketing). `unavailable`:
/// why there is none (a mesh that cannot be coarsened).
struct RowFamily
{
  std::vector<Scene> members;
  std::size_t        reported = 0;
  std::string        description, unavailable;
};
RowFamily row_family(const DecompositionStep &step, const std::string &kind);

/// Fills step.family_modulus_factors for a calibrated FE row (step.calibrated_modulus, a finite
/// factor, `kind` not none): `factor_on_mesh` of every member of row_family(step, kind) but the
/// row's own, which keeps its factor. A calibration that throws gives NaN for that member, unless
/// support::ends_the_harness_run says the run ends. Called before the rows are solved (the calibrations
/// are SLEPc solves, not to be run from the rows' threads).
void calibrate_row_family(DecompositionStep &step, const std::string &kind, const std::function<double(const Scene &)> &factor_on_mesh);

#ifdef USM_HAVE_FEM_MODAL
/// fem::with_calibrated_modulus(s, target_hz), its outcome appended to `records`: `entry` with the
/// mesh and the factor, target, achieved frequency, periodic-cell solves and wall time, or with
/// the failure's reason (the exception is then rethrown).
Scene recorded_calibration(const Scene &s, double target_hz, nlohmann::json entry, nlohmann::json &records);
#endif
} // namespace usm::compare::decomposition_rows

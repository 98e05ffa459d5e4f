// Small helpers shared by the harness rooms (harness, error estimates, convergence study,
// decomposition): wall-clock timing and the JSON conventions of summary.json (a value that was
// not computed is null; a study not run has no section; a key that should be there and is not is
// an error naming it).
#pragma once

#include <usm/exit_status.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

namespace usm::compare::support
{
using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A number for summary.json: NaN and infinities become null.
inline nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The suite's one relative change of x against y: (x - y) / y = x / y - 1 (NaN where either is
/// not finite or y is 0). Every table of the report uses it (summary rows, audit, decomposition,
/// radial variation), so one sign reads the same everywhere: for two values of one sign, + means
/// the magnitude grows (a negative no-load speed: + is faster).
inline double relative_change(double x, double y)
{
  return std::isfinite(x) && std::isfinite(y) && y != 0 ? (x - y) / y : NAN;
}

/// A failure inside one row, bar or member of a harness study is that part's (its values null, the
/// reason kept), except memory and I/O, which end the run. Narrower than usm::ends_the_run: a scene
/// a member cannot be built from (SceneError, e.g. a mesh that cannot be coarsened) is the member's
/// failure.
inline bool ends_the_harness_run(const std::exception &e)
{
  return dynamic_cast<const std::bad_alloc *>(&e) || dynamic_cast<const IOError *>(&e);
}

/// The number at a JSON pointer of a summary that must hold it: null (a value not computed) reads
/// as NaN; a missing entry or one that is not a number throws, naming the pointer, so that a
/// mistyped key is an error, never a silent NaN.
inline double required_number(const nlohmann::json &j, const std::string &pointer)
{
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p))
    throw std::logic_error("harness: the summary has no entry '" + pointer + "'");
  const nlohmann::json &v = j.at(p);
  if (v.is_null())
    return NAN;
  if (!v.is_number())
    throw std::logic_error("harness: the summary's entry '" + pointer + "' is not a number: " + v.dump());
  return v.get<double>();
}

/// A result of a study in a model summary: NaN where the study was not run (the section, the
/// pointer's first component, is absent) or did not converge (its "converged" is false); else the
/// entry must exist (required_number).
inline double study_number(const nlohmann::json &summary, const std::string &pointer)
{
  const auto slash = pointer.find('/', 1);
  const nlohmann::json::json_pointer section(pointer.substr(0, slash));
  if (!summary.is_object() || !summary.contains(section))
    return NAN;
  const nlohmann::json &s = summary.at(section);
  if (s.is_object() && s.contains("converged") && s["converged"].is_boolean() && !s["converged"].get<bool>())
    return NAN;
  return required_number(summary, pointer);
}

/// An entry that is absent by design where it was not computed (an error estimate of a value the
/// estimate did not cover): NaN then.
inline double optional_number(const nlohmann::json &j, const std::string &pointer)
{
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : NAN;
}
} // namespace usm::compare::support

// Small helpers shared by the harness rooms (harness, error estimates, convergence study,
// decomposition): wall-clock timing and the JSON conventions of summary.json (a value that was
// not computed is null; a missing or non-numeric entry reads as NaN).
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <string>

namespace usm::compare::support
{
using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A number for summary.json: NaN and infinities become null.
inline nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The number at a JSON pointer; NaN where there is none.
inline double number_at(const nlohmann::json &j, const std::string &pointer)
{
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : NAN;
}
} // namespace usm::compare::support

// The FE resonance's jump frequencies alone (fem/planar, resonance.cpp): the two sweeps of
// solve_resonance at its M^, each ended at its first turning point. Up to there a sweep's points
// are those of solve_resonance's, so the jumps are the same numbers at a fraction of the four
// traces' cost: what an error bar's coarse and fine mesh need (usm-compare's error estimates).
#pragma once

#include <usm/fem/planar.hpp>

#include <cmath>
#include <string>

namespace usm::fem
{
struct JumpFrequencyResult
{
  bool        converged = false; ///< the operating point converged (a sweep's own end is in *_end)
  std::string failure;
  double      moment_amplitude_n = 0;   ///< the operating point's M^, held along the sweeps
  double      sweep_up_jump_hz   = NAN; ///< as ResonanceResult's; NaN: no turning point, or not swept
  double      sweep_down_jump_hz = NAN;
  std::string sweep_up_end, sweep_down_end; ///< why each sweep ended ("first turning point", ...; empty: not swept)
  int         steps       = 0;
  double      wall_time_s = 0;
};

/// solve_resonance's sweeps up from f_min and down from f_max (those asked for), each ended at the
/// first turning point of its jump (the sweep up's first local maximum of f, the sweep down's first
/// minimum); two sweeps run at once on models of their own as solve_resonance's traces do.
JumpFrequencyResult solve_jump_frequencies(const Scene &scene, double f_min, double f_max, int max_steps, double step,
                                           bool sweep_up, bool sweep_down, const SolveOptions &options = {});

/// The same on resonance_study's mesh and range (studies.resonance, models.fem.resonance_*).
JumpFrequencyResult jump_frequencies_study(const Scene &scene, bool sweep_up, bool sweep_down, const SolveOptions &options);
} // namespace usm::fem

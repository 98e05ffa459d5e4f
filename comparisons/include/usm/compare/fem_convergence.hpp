// The FE convergence study (issue 11): every direction refined together (level l has 2^l times
// the coarsest cell counts along the wavelength and through every body, so the cell aspect ratio
// is fixed), for each polynomial degree; observed orders and Richardson values per quantity from
// the finest three levels; true errors of every run against the best extrapolated value.
#pragma once

#include <usm/compare/error_estimates.hpp>
#include <usm/scene.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace usm::compare
{
/// The scene's FE mesh replaced by level `level` of the isotropic family of `q`.
Scene convergence_level_scene(const Scene &scene, const StudySettings::FemConvergence &q, int degree, int level);

/// Runs the study: normal contact (alpha, b, c, M^, peak deflection), stick/slip at probe_speed
/// (F_motor; skipped if probe_speed is NaN) and the periodic cell's free and full-contact
/// frequencies. Writes fem_convergence.csv, work_precision.png and fem_convergence.png into
/// out_dir (if not empty). Returns the `fem` section of convergence_and_cost. `options`: the
/// program's settings of the FE planar solves (error_estimates.hpp).
nlohmann::json fem_convergence_study(const Scene &scene, const StudySettings::FemConvergence &q, double probe_speed,
                                     const std::string &out_dir, const ProgressFn &progress
#ifdef USM_HAVE_FEM_PLANAR
                                     ,
                                     const fem::SolveOptions &options = {}
#endif
);
} // namespace usm::compare

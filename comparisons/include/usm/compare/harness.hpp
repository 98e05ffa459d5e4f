// The comparison harness: runs every model a scene names, maps the results onto common
// quantities, audits the paper's assumptions, measures convergence and cost, probes stiff and
// extreme cases, and writes the validation report.
#pragma once

#include <usm/scene.hpp>
#ifdef USM_HAVE_FEM_PLANAR
#include <usm/fem/planar.hpp>
#endif

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace usm::compare
{
struct Options
{
  std::string out_dir;
  bool        show_progress = true;
#ifdef USM_HAVE_FEM_PLANAR
  /// The program's settings of every FE planar solve: its communicator (usm-compare: MPI_COMM_WORLD),
  /// the solver settings, debugging aids; the harness sets verbose and vtu_file itself.
  fem::SolveOptions fem;
#endif
};

/// Which FE parts this build has (the harness runs without them and says so).
struct Capabilities
{
  bool fem_planar = false, fem_modal = false, fem_annular = false;
};
Capabilities capabilities();

/// Runs one scene: models, comparison rows, and the harness studies the scene names
/// (assumption_audit, fem_convergence, stability). Model outputs go to out_dir/<model>/.
nlohmann::json compare_scene(const Scene &scene, const Options &options);

/// Writes out_dir/report.md (and summary.json) from the scenes' results.
void write_report(const std::vector<nlohmann::json> &scenes, const std::string &out_dir);

/// Verdict on a relative difference: "agrees" (< 2 %), "close" (< 10 %), "differs".
std::string verdict(double relative_difference);
} // namespace usm::compare

// The command line shared by usm-reduced, usm-fem and usm-compare (contracts: Programs).
#pragma once

#include <usm/scene.hpp>

#include <string>
#include <vector>

namespace CLI
{
class App;
}

namespace usm
{
/// app.parse with the exit-status contract: --help gives 0, every command-line error a one-line
/// reason on stderr and status 1 (exit_bad_input). Returns false if the program should exit now.
bool parse_arguments(CLI::App &app, int argc, char **argv, int &exit_code);

struct CommandLine
{
  std::vector<std::string> scene_files;
  std::vector<Override>    overrides;
  std::string              out_dir; ///< empty: out/<scene name>
  std::string              study;   ///< empty: all of the scene's studies
  bool                     quiet = false;
  // the FE programs' options (fem_options below)
  std::string mesh_cache;          ///< --mesh-cache DIR: the gmsh mesh cache folder (empty: the build tree's)
  bool        state_trace = false; ///< --state-trace: the planar Newton's interface node states on stderr
};

/// Parses argv with CLI11. Returns false if the program should exit at once (after --help);
/// `exit_code` then holds its status. fem_options: also --mesh-cache and --state-trace.
bool parse_command_line(int argc, char **argv, const std::string &program, const std::string &about,
                        bool several_scenes, CommandLine &cl, int &exit_code, bool fem_options = false);

/// Loads the scene with the command line's overrides and --study restriction.
Scene load_scene(const CommandLine &cl, const std::string &file);

/// With --study NAME: an InputError (exit 1) unless `program` computes that study (one of `runs`),
/// so that a study the model does not run never ends in a silent success.
void require_study_run_by(const CommandLine &cl, const Scene &scene, const std::string &program,
                          const std::vector<std::string> &runs);

/// Output folder for a scene: --out DIR, or out/<scene name>.
std::string output_directory(const CommandLine &cl, const Scene &scene);
} // namespace usm

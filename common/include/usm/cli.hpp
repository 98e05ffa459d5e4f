// The command line shared by usm-reduced, usm-fem and usm-compare (contracts: Programs).
#pragma once

#include <usm/scene.hpp>

#include <string>
#include <vector>

namespace usm
{
struct CommandLine
{
  std::vector<std::string> scene_files;
  std::vector<Override>    overrides;
  std::string              out_dir; ///< empty: out/<scene name>
  std::string              study;   ///< empty: all of the scene's studies
  bool                     quiet = false;
};

/// Parses argv with CLI11. Returns false if the program should exit at once (after --help);
/// `exit_code` then holds its status.
bool parse_command_line(int argc, char **argv, const std::string &program, const std::string &about,
                        bool several_scenes, CommandLine &cl, int &exit_code);

/// Loads the scene with the command line's overrides and --study restriction.
Scene load_scene(const CommandLine &cl, const std::string &file);

/// Output folder for a scene: --out DIR, or out/<scene name>.
std::string output_directory(const CommandLine &cl, const Scene &scene);
} // namespace usm

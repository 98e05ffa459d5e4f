#include <usm/cli.hpp>
#include <usm/exit_status.hpp>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

namespace usm
{
bool parse_arguments(CLI::App &app, const int argc, char **argv, int &exit_code)
{
  try
  {
    app.parse(argc, argv);
    return true;
  }
  catch (const CLI::ParseError &e)
  {
    if (e.get_exit_code() == 0) // --help
    {
      exit_code = app.exit(e);
      return false;
    }
    // contracts: every command-line error is bad input (1), with a one-line reason
    std::cerr << app.get_name() << ": " << e.what() << " (see --help)\n";
    exit_code = exit_bad_input;
    return false;
  }
}

bool parse_command_line(int argc, char **argv, const std::string &program, const std::string &about,
                        const bool several_scenes, CommandLine &cl, int &exit_code, const bool fem_options)
{
  CLI::App app{about, program};
  std::vector<std::string> sets;
  if (several_scenes)
    app.add_option("scene", cl.scene_files, "scene files (JSON)")->required()->check(CLI::ExistingFile);
  else
  {
    cl.scene_files.resize(1);
    app.add_option("scene", cl.scene_files[0], "scene file (JSON)")->required()->check(CLI::ExistingFile);
  }
  app.add_option("--set", sets, "override one scene key: KEY=VALUE (dotted path)");
  app.add_option("--out", cl.out_dir, "output folder (default: out/<scene name>)");
  app.add_option("--study", cl.study, "run only this study of the scene");
  app.add_flag("--quiet", cl.quiet, "no progress on stderr");
  if (fem_options)
  {
    app.add_option("--mesh-cache", cl.mesh_cache, "gmsh mesh cache folder (default: the build tree's mesh-cache/)");
    app.add_flag("--state-trace", cl.state_trace, "debugging aid: the FE stick/slip node states per Newton iteration on stderr");
  }
  if (!parse_arguments(app, argc, argv, exit_code))
    return false;
  for (const auto &s : sets)
    cl.overrides.push_back(parse_override(s));
  return true;
}

Scene load_scene(const CommandLine &cl, const std::string &file)
{
  Scene scene = load_scene(file, cl.overrides);
  if (!cl.study.empty())
    restrict_to_study(scene, cl.study);
  return scene;
}

void require_study_run_by(const CommandLine &cl, const Scene &scene, const std::string &program,
                          const std::vector<std::string> &runs)
{
  if (!cl.study.empty() && std::find(runs.begin(), runs.end(), cl.study) == runs.end())
    throw InputError(fmt::format("{}: --study {}: {} does not compute this study (it computes: {})",
                                 scene.source_file, cl.study, program, fmt::join(runs, ", ")));
}

std::string output_directory(const CommandLine &cl, const Scene &scene)
{
  return cl.out_dir.empty() ? "out/" + scene.name : cl.out_dir;
}
} // namespace usm

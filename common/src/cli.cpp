#include <usm/cli.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

namespace usm
{
bool parse_command_line(int argc, char **argv, const std::string &program, const std::string &about,
                        const bool several_scenes, CommandLine &cl, int &exit_code)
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
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError &e)
  {
    exit_code = app.exit(e);
    return false;
  }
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

std::string output_directory(const CommandLine &cl, const Scene &scene)
{
  return cl.out_dir.empty() ? "out/" + scene.name : cl.out_dir;
}
} // namespace usm

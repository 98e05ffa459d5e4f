#include <usm/exit_status.hpp>
#include <usm/fem/mesh_cache.hpp>
#include <usm/process.hpp>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <vector>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace usm::fem
{
namespace
{
std::uint64_t fnv1a(const std::string &text)
{
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text)
  {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string read_file(const std::string &path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(fmt::format("mesh source '{}' cannot be read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string &cache_setting()
{
  static std::string directory; // empty: the build tree's
  return directory;
}
} // namespace

std::string mesh_cache_directory() { return cache_setting().empty() ? std::string(USM_MESH_CACHE_DIR) : cache_setting(); }
void        set_mesh_cache_directory(const std::string &directory) { cache_setting() = directory; }

std::string mesh_source_directory() { return USM_MESH_DIR; }

std::string generate_mesh(const std::string &geo_name, const std::map<std::string, double> &parameters)
{
  namespace fs = std::filesystem;
  const fs::path geo = fs::path(mesh_source_directory()) / geo_name;
  std::string              arguments; // for the cache key
  std::vector<std::string> argv{USM_GMSH_EXECUTABLE, "-2", "-v", "1"};
  for (const auto &[name, value] : parameters)
  {
    arguments += fmt::format(" -setnumber {} {:.17g}", name, value);
    argv.insert(argv.end(), {"-setnumber", name, fmt::format("{:.17g}", value)});
  }

  const std::string key  = read_file(geo.string()) + arguments;
  const fs::path    dir  = mesh_cache_directory();
  const fs::path    mesh = dir / fmt::format("{}-{:016x}.msh", geo.stem().string(), fnv1a(key));
  if (fs::exists(mesh))
    return mesh.string();

  fs::create_directories(dir);
  // Unique temporary name, then rename: concurrent test processes never read a partial file.
  const fs::path tmp = dir / fmt::format(".{}.{}.msh", mesh.filename().string(), ::getpid());
  argv.insert(argv.end(), {geo.string(), "-o", tmp.string()});
  // an argument vector, no shell: a cache folder from --mesh-cache is never read as shell syntax
  if (usm::run_process(argv).exit_status != 0 || !fs::exists(tmp))
  {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw usm::IOError(fmt::format("mesh generation failed: gmsh on {} ({}) -> {}", geo.string(), arguments, tmp.string()));
  }
  fs::rename(tmp, mesh);
  return mesh.string();
}
double progression_for_ratio(const double ratio, const unsigned int cells)
{
  if (!(std::isfinite(ratio) && ratio > 0) || cells == 0)
    throw std::invalid_argument(fmt::format("mesh grading: the ratio of the last to the first cell ({}) must be "
                                            "positive and finite, the cell count ({}) at least 1", ratio, cells));
  return cells == 1 ? 1.0 : std::pow(ratio, 1.0 / (cells - 1.0));
}
} // namespace usm::fem

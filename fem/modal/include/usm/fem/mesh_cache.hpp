// gmsh meshes generated on demand from the .geo sources in meshes/ and cached by their parameters.
#pragma once

#include <map>
#include <string>

namespace usm::fem
{
/// Runs `gmsh -2` on meshes/<geo_name> with the given -setnumber parameters and returns the path
/// of the resulting .msh (format 2.2). The result is cached in the mesh cache directory under a
/// name that hashes the .geo text and the parameters, so a mesh is generated once per parameter
/// set. The cache directory is mesh_cache_directory(): the build tree's mesh-cache/ unless the
/// program set another (usm-fem / usm-compare --mesh-cache DIR).
/// Throws std::runtime_error naming the command if gmsh fails.
std::string generate_mesh(const std::string &geo_name, const std::map<std::string, double> &parameters);

/// gmsh's "Using Progression" factor (successive cells' size ratio) that grades `cells` cells so
/// that the last is `ratio` times the first: ratio^(1/(cells - 1)); 1 for a single cell. Throws
/// std::invalid_argument for a ratio that is not positive and finite or no cells.
double progression_for_ratio(double ratio, unsigned int cells);

/// The mesh cache folder of this process. A program setting, not read from the environment: the
/// programs set it from their command line (--mesh-cache DIR); empty restores the build tree's.
std::string mesh_cache_directory();
void        set_mesh_cache_directory(const std::string &directory);

/// The directory holding the .geo sources (compile definition USM_MESH_DIR).
std::string mesh_source_directory();
} // namespace usm::fem

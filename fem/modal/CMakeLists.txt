# usm_fem_modal: periodic-cell and axisymmetric eigenproblems (SLEPc), gmsh mesh cache.
find_program(GMSH_EXECUTABLE gmsh REQUIRED)

add_library(usm_fem_modal STATIC
  src/mesh_cache.cpp src/eigensolver.cc src/periodic_cell.cc src/periodic_cell_receptance.cc src/annulus_operator.cc src/axisymmetric.cc src/dispersion.cc src/study.cc)
target_include_directories(usm_fem_modal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(usm_fem_modal PRIVATE
  USM_MESH_DIR="${USM_MESH_DIR}"
  USM_MESH_CACHE_DIR="${CMAKE_BINARY_DIR}/mesh-cache"
  USM_GMSH_EXECUTABLE="${GMSH_EXECUTABLE}")
target_compile_options(usm_fem_modal PRIVATE ${USM_WARNINGS})
# DEAL_II_SETUP_TARGET links with the plain signature; so does this target.
find_package(MPI REQUIRED COMPONENTS CXX) # the public header names the program's communicator
target_link_libraries(usm_fem_modal usm_common MPI::MPI_CXX)
DEAL_II_SETUP_TARGET(usm_fem_modal RELEASE)

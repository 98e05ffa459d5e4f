# Planar steady contact model (deal.II): stator strip, point or continuum layer, rigid rotor.
# One class PlanarModel (src/planar_model.h) defined in several translation units, one per
# responsibility; see the list in src/planar_model.h.
add_library(usm_fem_planar STATIC
  src/planar_model.cpp src/mesh.cpp src/dofs.cpp src/bulk.cpp src/excitation.cpp src/layer.cpp
  src/normal_contact.cpp src/tangential.cpp src/stick_transition.cpp src/newton.cpp src/continuation.cpp src/resonance.cpp
  src/postprocess.cpp src/output.cpp src/direct_solver.cpp src/polynomials.cpp
  src/manufactured.cpp src/study_runs.cpp src/studies.cpp src/independent_solves.cpp)
target_include_directories(usm_fem_planar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# MPI: the public header names the communicator of the solves (SolveOptions::communicator)
find_package(MPI REQUIRED COMPONENTS CXX)
target_link_libraries(usm_fem_planar usm_common MPI::MPI_CXX) # plain signature: DEAL_II_SETUP_TARGET uses it
target_compile_options(usm_fem_planar PRIVATE ${USM_WARNINGS})
DEAL_II_SETUP_TARGET(usm_fem_planar RELEASE)

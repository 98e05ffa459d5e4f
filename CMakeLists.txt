cmake_minimum_required(VERSION 3.16)

# deal.II sets its own compiler flags per target (DEAL_II_SETUP_TARGET); the reduced model and
# the shared code need only Eigen, nlohmann_json, fmt and CLI11.
project(usm-contact VERSION 0.1 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program and test executable in one place: build/bin/usm-compare etc. (the quick start's path)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # paths below the source tree hashed relative to it, and the working directory not hashed
  # (deal.II's flags carry -g), so that a fresh clone elsewhere (the CI's) reuses the objects of an
  # earlier build with the same layout
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${CCACHE_PROGRAM})
endif()

option(USM_WITH_FEM "Build the deal.II finite-element models" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.70 REQUIRED COMPONENTS unit_test_framework)
if(USM_WITH_FEM)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
endif()

# Warnings for our own code only (not for deal.II's headers, which come in as system includes).
set(USM_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# One compile definition locates the gmsh sources (style guide: no paths spelled in many places).
set(USM_MESH_DIR "${CMAKE_SOURCE_DIR}/meshes")
set(USM_SCENE_DIR "${CMAKE_SOURCE_DIR}/comparisons/scenes")

enable_testing()

add_subdirectory(common)
add_subdirectory(reduced)
if(USM_WITH_FEM)
  add_subdirectory(fem)
endif()
add_subdirectory(comparisons)
add_subdirectory(tests)

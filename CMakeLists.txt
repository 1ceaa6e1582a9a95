# pair_style granular/superellipsoid for LAMMPS' ASPHERE package.
#
# Superbuild: stages a LAMMPS tree (the pinned Debian source package, or the
# tree given with -D LAMMPS_SOURCE_DIR=...), links our src/ASPHERE files into
# it and builds it with LAMMPS' own CMake project, our plugin (plugin/) against
# the same tree, and our tests.
cmake_minimum_required(VERSION 3.20)
project(lammps_granular_superellipsoid LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# ccache, with paths made relative to this tree so that every clone shares hits
find_program(CCACHE_EXECUTABLE ccache)
if(CCACHE_EXECUTABLE)
  set(_launcher "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}"
      "CCACHE_NOHASHDIR=1" "${CCACHE_EXECUTABLE}")
  set(CMAKE_C_COMPILER_LAUNCHER ${_launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_launcher})
endif()

include(cmake/StageLammps.cmake)

# LAMMPS configuration: the packages our pair style and its tests need; the pair style
# (ASPHERE) computes its forces with the GRANULAR package's granular models
set(PKG_ASPHERE ON CACHE BOOL "" FORCE)
set(PKG_GRANULAR ON CACHE BOOL "GRANULAR package, needed by pair_style granular/superellipsoid")
if(NOT PKG_GRANULAR)
  message(FATAL_ERROR "pair_style granular/superellipsoid (ASPHERE) needs the GRANULAR package: "
                      "its force laws are GRANULAR's granular models (granular_model.h); "
                      "configure with -D PKG_GRANULAR=on")
endif()
set(PKG_GRAPHICS ON CACHE BOOL "" FORCE)
# "plugin load", so that our plugin (plugin/) is tested against this very executable
set(PKG_PLUGIN ON CACHE BOOL "" FORCE)
set(BUILD_MPI ON CACHE BOOL "" FORCE)
# OpenMP threads: pair_style granular/superellipsoid/omp (package omp N, -sf omp)
set(BUILD_OMP ON CACHE BOOL "" FORCE)
set(PKG_OPENMP ON CACHE BOOL "" FORCE)
set(BUILD_SHARED_LIBS ON CACHE BOOL "" FORCE)
set(WITH_PNG ON CACHE BOOL "")
set(WITH_JPEG OFF CACHE BOOL "")
set(WITH_FFMPEG OFF CACHE BOOL "")
set(ENABLE_TESTING OFF CACHE BOOL "LAMMPS' own unit tests (ours are in unittest/)" FORCE)
find_package(MPI REQUIRED COMPONENTS CXX)
add_subdirectory("${LAMMPS_STAGE_DIR}/cmake" lammps-build)

# our contact kernel is written with Eigen's fixed-size types
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(lammps PRIVATE Eigen3::Eigen)

include(CTest)
# build/plugin/granularsuperellipsoidplugin.so, built as users build it
include(cmake/Plugin.cmake)
if(BUILD_TESTING)
  add_subdirectory(unittest)
endif()
if(EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

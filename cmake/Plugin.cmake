# The plugin (plugin/), built as users build it: its own CMake project configured against a
# LAMMPS source tree, here the staged one, with the MPI, OpenMP and integer-size settings of
# our lmp so that it loads into it. Built by default into build/plugin/:
#   granularsuperellipsoidplugin.so         the file to "plugin load"
#   granularsuperellipsoidplugin-styles.so  our styles, opened by it (a host without OPENMP)
#   granularsuperellipsoidplugin-styles-all.so   ... and the /omp ones (a host with OPENMP)
# Its build step runs every time (it is a quick no-op when nothing changed), so that edits
# to our sources rebuild it.
include(ExternalProject)

set(PLUGIN_BUILD_DIR "${CMAKE_BINARY_DIR}/plugin")
set(PLUGIN_FILE "${PLUGIN_BUILD_DIR}/granularsuperellipsoidplugin.so")
set(PLUGIN_STYLES_FILE "${PLUGIN_BUILD_DIR}/granularsuperellipsoidplugin-styles.so"
    "${PLUGIN_BUILD_DIR}/granularsuperellipsoidplugin-styles-all.so")

set(_plugin_args
    "-DLAMMPS_SOURCE_DIR=${LAMMPS_STAGE_DIR}"
    "-DSUPERELLIPSOID_SOURCE_DIR=${PROJECT_SOURCE_DIR}/src"
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DBUILD_MPI=${BUILD_MPI}"
    "-DBUILD_OMP=${BUILD_OMP}"
    "-DLAMMPS_SIZES=${LAMMPS_SIZES}"
    "-DEigen3_DIR=${Eigen3_DIR}"
    "-DPLUGIN_TEST_LOADERS=${BUILD_TESTING}")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  # a list: passed with another separator
  string(REPLACE ";" "|" _launcher "${CMAKE_CXX_COMPILER_LAUNCHER}")
  list(APPEND _plugin_args "-DCMAKE_CXX_COMPILER_LAUNCHER=${_launcher}")
endif()

ExternalProject_Add(plugin
  SOURCE_DIR "${PROJECT_SOURCE_DIR}/plugin"
  BINARY_DIR "${PLUGIN_BUILD_DIR}"
  PREFIX "${CMAKE_BINARY_DIR}/plugin-ep"
  LIST_SEPARATOR "|"
  CMAKE_ARGS ${_plugin_args}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS "${PLUGIN_FILE}" "${PLUGIN_STYLES_FILE}")

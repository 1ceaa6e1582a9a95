# Tests of the plugin (plugin/, built by cmake/Plugin.cmake into build/plugin/), driven by
# plugin_test.py, each against a PLUGIN-enabled lmp:
#  - ours (build/lmp), which has the same styles built in: loading overrides them, and a
#    pile run through the loaded styles must match the built-in run bit for bit;
#  - a LAMMPS without ASPHERE, built here from the same staged tree (test only), into which
#    the plugin must refuse to load with a clear error.
# Included from unittest/CMakeLists.txt (LMP_TEST_ENVIRONMENT, LMP_MPIEXEC).

find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(ExternalProject)

# ---- a LAMMPS without ASPHERE: core, GRANULAR and PLUGIN of the staged tree, a static lmp
# (LAMMPS' default; it exports its symbols to plugins). Same compiler, flags and ccache as our
# lmp, so that most of its objects come from the cache.
set(NOASPHERE_DIR "${CMAKE_BINARY_DIR}/lammps-noasphere")
set(NOASPHERE_LMP "${NOASPHERE_DIR}/lmp")
set(_host_args
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}" "-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}" -DBUILD_MPI=ON -DBUILD_OMP=OFF
    -DBUILD_SHARED_LIBS=OFF -DENABLE_TESTING=OFF -DPKG_PLUGIN=ON -DPKG_GRANULAR=ON
    -DPKG_ASPHERE=OFF -DWITH_PNG=OFF -DWITH_JPEG=OFF -DWITH_FFMPEG=OFF
    "-DLAMMPS_SIZES=${LAMMPS_SIZES}")
foreach(_lang C CXX)
  if(CMAKE_${_lang}_COMPILER_LAUNCHER)
    string(REPLACE ";" "|" _launcher "${CMAKE_${_lang}_COMPILER_LAUNCHER}")
    list(APPEND _host_args "-DCMAKE_${_lang}_COMPILER_LAUNCHER=${_launcher}")
  endif()
endforeach()
ExternalProject_Add(lammps_noasphere
  SOURCE_DIR "${LAMMPS_STAGE_DIR}/cmake"
  BINARY_DIR "${NOASPHERE_DIR}"
  PREFIX "${CMAKE_BINARY_DIR}/lammps-noasphere-ep"
  LIST_SEPARATOR "|"
  CMAKE_ARGS ${_host_args}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS "${NOASPHERE_LMP}")

# ---- the cases
set(_driver ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.py"
    --plugin-dir "${PLUGIN_BUILD_DIR}" --inputs "${CMAKE_CURRENT_SOURCE_DIR}")
list(JOIN LMP_MPIEXEC " " _mpiexec)

# add_plugin_test(<case> <lmp> [RANKS n])
function(add_plugin_test case lmp)
  cmake_parse_arguments(T "" "RANKS" "" ${ARGN})
  if(NOT T_RANKS)
    set(T_RANKS 1)
  endif()
  add_test(NAME Plugin:${case}
           COMMAND ${_driver} --lmp "${lmp}" --np ${T_RANKS} "--mpiexec=${_mpiexec}"
                   --workdir "${CMAKE_CURRENT_BINARY_DIR}/${case}" ${case})
  set_tests_properties(Plugin:${case} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}"
                       PROCESSORS ${T_RANKS})
endfunction()

add_plugin_test(exports $<TARGET_FILE:lmp>)
add_plugin_test(override $<TARGET_FILE:lmp>)
add_plugin_test(bitwise $<TARGET_FILE:lmp> RANKS 2)
add_plugin_test(load-twice $<TARGET_FILE:lmp>)
add_plugin_test(symlink $<TARGET_FILE:lmp>)
add_plugin_test(plugin-path $<TARGET_FILE:lmp>)
add_plugin_test(unload $<TARGET_FILE:lmp>)
add_plugin_test(wrong-version $<TARGET_FILE:lmp> RANKS 2)
add_plugin_test(no-asphere "${NOASPHERE_LMP}")

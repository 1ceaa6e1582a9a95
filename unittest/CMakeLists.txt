# Tests: standalone kernel tests, LAMMPS' own YAML harnesses (compiled from
# the staged tree) running our YAML files, LAMMPS-level tests and MPI runs,
# the plugin in two PLUGIN-enabled LAMMPS (ours, and one without ASPHERE).

find_package(GTest REQUIRED)
# the target names LAMMPS' harnesses link against
foreach(_pair "GTest::GTest;GTest::gtest" "GTest::GMock;GTest::gmock"
              "GTest::GTestMain;GTest::gtest_main" "GTest::GMockMain;GTest::gmock_main")
  list(GET _pair 0 _name)
  list(GET _pair 1 _real)
  if(NOT TARGET ${_name})
    add_library(${_name} ALIAS ${_real})
  endif()
endforeach()
list(APPEND CMAKE_MODULE_PATH "${LAMMPS_STAGE_DIR}/cmake/Modules")
find_package(YAML REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

set(LAMMPS_UNITTEST_DIR "${LAMMPS_STAGE_DIR}/unittest")
set(LMP_TEST_ENVIRONMENT "OMP_NUM_THREADS=1" "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}:$ENV{LD_LIBRARY_PATH}"
    "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1")
# mpirun as root needs these flags; beyond the cores it must oversubscribe
set(LMP_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

# lmp_test(NAME <name> RANKS <n> COMMAND <args...>): a test under mpirun
function(add_mpi_test)
  cmake_parse_arguments(T "" "NAME;RANKS" "COMMAND" ${ARGN})
  add_test(NAME ${T_NAME} COMMAND ${LMP_MPIEXEC} ${MPIEXEC_NUMPROC_FLAG} ${T_RANKS} ${T_COMMAND})
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}" PROCESSORS ${T_RANKS})
endfunction()

# the executable itself: our style is registered, and the staged tree holds
# none of LAMMPS' own superellipsoid pair files
add_test(NAME Build:StyleRegistered COMMAND $<TARGET_FILE:lmp> -h)
set_tests_properties(Build:StyleRegistered PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}"
                     PASS_REGULAR_EXPRESSION "granular/superellipsoid")
add_test(NAME Build:CleanRoom
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check-clean-room.sh" "${LAMMPS_STAGE_DIR}"
                 "${PROJECT_SOURCE_DIR}/src")
# the fetch script's mirror lookup on sample apt configurations (both formats, neither)
add_test(NAME Build:MirrorLookup
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_find_mirror.sh"
                 "${PROJECT_SOURCE_DIR}/cmake/fetch-lammps-source.sh")
set_tests_properties(Build:MirrorLookup PROPERTIES PASS_REGULAR_EXPRESSION "all cases pass")
add_mpi_test(NAME Build:MPIRanks RANKS 2
             COMMAND $<TARGET_FILE:lmp> -log none -in "${CMAKE_CURRENT_SOURCE_DIR}/in.mpi-ranks")
set_tests_properties(Build:MPIRanks PROPERTIES PASS_REGULAR_EXPRESSION "1 by 1 by 2 MPI processor grid")

# ---- LAMMPS' force-style harness: test_pair_style
set(FORCE_DIR "${LAMMPS_UNITTEST_DIR}/force-styles")
set(FORCE_INPUTS "${CMAKE_CURRENT_SOURCE_DIR}/force-styles/tests")
add_library(style_tests STATIC ${LAMMPS_UNITTEST_DIR}/yaml_writer.cpp ${LAMMPS_UNITTEST_DIR}/error_stats.cpp
            ${FORCE_DIR}/test_config_reader.cpp ${FORCE_DIR}/test_main.cpp)
target_compile_definitions(style_tests PRIVATE TEST_INPUT_FOLDER=${FORCE_INPUTS})
target_include_directories(style_tests PUBLIC ${LAMMPS_STAGE_DIR}/src ${LAMMPS_UNITTEST_DIR} ${FORCE_DIR})
target_link_libraries(style_tests PUBLIC GTest::GMock Yaml::Yaml lammps)
add_executable(test_pair_style ${FORCE_DIR}/test_pair_style.cpp)
target_link_libraries(test_pair_style PRIVATE lammps style_tests)

# register_yaml_tests(<driver> <glob> <label> [input folder])
function(register_yaml_tests driver pattern label)
  set(folder "${ARGN}")
  file(GLOB yamls LIST_DIRECTORIES false CONFIGURE_DEPENDS "${pattern}")
  foreach(yaml ${yamls})
    get_filename_component(name "${yaml}" NAME_WE)
    set(args "${yaml}")
    if(folder)
      list(APPEND args -d "${folder}")
    endif()
    add_test(NAME ${label}:${name} COMMAND ${driver} ${args})
    set_tests_properties(${label}:${name} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")
  endforeach()
endfunction()
register_yaml_tests(test_pair_style "${FORCE_INPUTS}/*-pair-*.yaml" PairStyle)
# the host's own ASPHERE pair test: the staged harness and build work
register_yaml_tests(test_pair_style "${FORCE_DIR}/tests/ellipsoid-pair-gayberne.yaml" Host "${FORCE_DIR}/tests")

# ---- LAMMPS' DEM trajectory harness: test_dem_NN
set(DEM_DIR "${LAMMPS_UNITTEST_DIR}/granular")
set(DEM_INPUTS "${CMAKE_CURRENT_SOURCE_DIR}/granular/tests")
add_library(granular_tests STATIC ${LAMMPS_UNITTEST_DIR}/error_stats.cpp ${LAMMPS_UNITTEST_DIR}/yaml_writer.cpp
            ${DEM_DIR}/test_config_reader.cpp ${DEM_DIR}/test_analytic_models.cpp
            ${DEM_DIR}/test_dem_common.cpp ${DEM_DIR}/test_main.cpp)
target_compile_definitions(granular_tests PRIVATE TEST_INPUT_FOLDER=${DEM_INPUTS})
target_include_directories(granular_tests PUBLIC ${LAMMPS_STAGE_DIR}/src ${LAMMPS_UNITTEST_DIR} ${DEM_DIR})
target_link_libraries(granular_tests PUBLIC GTest::GMock Yaml::Yaml lammps)
file(GLOB _dem_drivers "${DEM_DIR}/test_dem_[0-9][0-9].cpp")
foreach(_driver ${_dem_drivers})
  get_filename_component(_exe "${_driver}" NAME_WE)
  string(REGEX REPLACE "test_dem_" "" _num "${_exe}")
  add_executable(${_exe} ${_driver})
  target_link_libraries(${_exe} PRIVATE lammps granular_tests)
  register_yaml_tests(${_exe} "${DEM_INPUTS}/dem${_num}-*.yaml" DEM${_num})
endforeach()
register_yaml_tests(test_dem_05 "${DEM_DIR}/tests/dem05-granular-oblique-3d.yaml" Host "${DEM_DIR}/tests")

# ---- our own tests
foreach(_dir ASPHERE/kernel ASPHERE/pair ASPHERE/compute ASPHERE/fix OPENMP plugin examples)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/CMakeLists.txt")
    add_subdirectory(${_dir})
  endif()
endforeach()

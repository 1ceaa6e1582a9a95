# pair_style granular/superellipsoid/omp against the plain style on 2 threads (added by
# unittest/CMakeLists.txt)
set(_exe test_pair_granular_superellipsoid_omp)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src)
target_link_libraries(${_exe} PRIVATE lammps GTest::GTest)
add_test(NAME PairGranSuperellipsoid:omp COMMAND ${_exe})
set_tests_properties(PairGranSuperellipsoid:omp PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}"
                     PROCESSORS 2)

# fix wall/gran/superellipsoid/omp against the plain fix on 2 threads
set(_exe test_fix_wall_gran_superellipsoid_omp)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src)
target_link_libraries(${_exe} PRIVATE lammps GTest::GTest)
add_test(NAME FixWallGranSuperellipsoid:omp COMMAND ${_exe})
set_tests_properties(FixWallGranSuperellipsoid:omp PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}"
                     PROCESSORS 2)

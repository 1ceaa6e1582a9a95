# LAMMPS-level tests of fix wall/gran/superellipsoid and wall/gran/region/superellipsoid
# (added by unittest/CMakeLists.txt)

set(_exe test_fix_wall_gran_superellipsoid)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/unittest)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_test(NAME FixWallGranSuperellipsoid COMMAND ${_exe})
set_tests_properties(FixWallGranSuperellipsoid PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")

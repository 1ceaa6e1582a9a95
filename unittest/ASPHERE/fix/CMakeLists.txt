# LAMMPS-level tests of fix wall/gran/superellipsoid and wall/gran/region/superellipsoid
# (added by unittest/CMakeLists.txt)

foreach(_t "" _errors)
  set(_exe test_fix_wall_gran_superellipsoid${_t})
  add_executable(${_exe} ${_exe}.cpp)
  target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/unittest)
  target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
  add_test(NAME FixWallGranSuperellipsoid${_t} COMMAND ${_exe})
  set_tests_properties(FixWallGranSuperellipsoid${_t} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")
endforeach()

# the same runs on 1 and 2 ranks (a sub-communicator of a 2-rank job)
set(_exe test_fix_wall_gran_superellipsoid_mpi)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_mpi_test(NAME FixWallGranSuperellipsoid:mpi RANKS 2 COMMAND $<TARGET_FILE:${_exe}>)

# write_restart in mid-contact, read_restart in a new process (lmp executable), redefine the
# fixes, continue: a wiggling floor (the plane fix, its phase in the restart file) and a
# rotating drum (the region fix: warm starts of a curved face, the region's motion)
foreach(_wall plane drum)
  add_test(NAME FixWallGranSuperellipsoid:restart-process-${_wall}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.sh $<TARGET_FILE:lmp>
                   ${CMAKE_CURRENT_SOURCE_DIR}/restart ${_wall} 1e-12)
  set_tests_properties(FixWallGranSuperellipsoid:restart-process-${_wall} PROPERTIES
                       ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")
endforeach()

# LAMMPS-level tests of compute contact/atom/superellipsoid and compute fabric/superellipsoid
# (added by unittest/CMakeLists.txt)

set(_exe test_compute_superellipsoid_contacts)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/src/ASPHERE
                           ${LAMMPS_STAGE_DIR}/unittest ${CMAKE_CURRENT_SOURCE_DIR}/../pair)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_test(NAME ComputeSuperellipsoidContacts COMMAND ${_exe})
set_tests_properties(ComputeSuperellipsoidContacts PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")

# the same pile on 2 ranks and on 1, newton on and off (run under mpirun with 2 ranks)
set(_exe test_compute_superellipsoid_contacts_mpi)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/../pair)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_mpi_test(NAME ComputeSuperellipsoidContacts:mpi RANKS 2 COMMAND $<TARGET_FILE:${_exe}>)

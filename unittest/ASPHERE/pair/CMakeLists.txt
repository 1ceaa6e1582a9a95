# LAMMPS-level tests of pair_style granular/superellipsoid (added by unittest/CMakeLists.txt)

set(_pair_tests errors physics models)
foreach(_t ${_pair_tests})
  set(_exe test_pair_granular_superellipsoid_${_t})
  add_executable(${_exe} ${_exe}.cpp)
  target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/unittest)
  target_compile_definitions(${_exe} PRIVATE TEST_INPUT_FOLDER=${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
  add_test(NAME PairGranSuperellipsoid:${_t} COMMAND ${_exe})
  set_tests_properties(PairGranSuperellipsoid:${_t} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")
endforeach()

# the granular model adapter (GranularModelSuperellipsoid::compute()) fed with hand-made contacts
set(_exe test_granular_model_superellipsoid)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/src/ASPHERE
                           ${LAMMPS_STAGE_DIR}/src/GRANULAR)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_test(NAME GranularModelSuperellipsoid COMMAND ${_exe})
set_tests_properties(GranularModelSuperellipsoid PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")

# the same dense run on 1, 2 and 4 ranks (sub-communicators of one 4-rank job)
set(_exe test_pair_granular_superellipsoid_mpi)
add_executable(${_exe} ${_exe}.cpp)
target_include_directories(${_exe} PRIVATE ${LAMMPS_STAGE_DIR}/src ${LAMMPS_STAGE_DIR}/unittest)
target_link_libraries(${_exe} PRIVATE lammps GTest::GMock GTest::GTest)
add_mpi_test(NAME PairGranSuperellipsoid:mpi RANKS 4 COMMAND $<TARGET_FILE:${_exe}>)

# write_restart during a run, read_restart in a new process (lmp executable), continue;
# "redefined": continued by a new pair_style command with no_bounding_box; "rolling-*": with
# rolling and twisting resistance (undamped: exact), "rolling-marshall-redefined" both
foreach(_case "exact;0.0;0.0;1e-12;none;none;none" "damped;30.0;0.5;3e-4;none;none;none"
              "redefined;0.0;0.0;1e-12;no_bounding_box;none;none"
              "rolling-sds;0.0;0.0;1e-12;none;sds 500.0 0.0 0.3;sds 200.0 0.0 0.2"
              "rolling-marshall-redefined;0.0;0.0;1e-12;no_bounding_box;sds 500.0 0.0 0.3;marshall")
  list(GET _case 0 _name)
  list(GET _case 1 _eta)
  list(GET _case 2 _xgt)
  list(GET _case 3 _tol)
  list(GET _case 4 _redefine)
  list(GET _case 5 _rolling)
  list(GET _case 6 _twisting)
  add_test(NAME PairGranSuperellipsoid:restart-process-${_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.sh $<TARGET_FILE:lmp>
                   ${CMAKE_CURRENT_SOURCE_DIR}/restart ${_eta} ${_xgt} ${_tol} ${_redefine}
                   ${_rolling} ${_twisting})
  set_tests_properties(PairGranSuperellipsoid:restart-process-${_name} PROPERTIES
                       ENVIRONMENT "${LMP_TEST_ENVIRONMENT}")
endforeach()

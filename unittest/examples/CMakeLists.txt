# Smoke tests of the example inputs: a short run of each (the inputs take
# -var overrides for their run lengths), checked by run_example.py: the run
# finishes, no atoms are lost, no thermo value is nan/inf, the contact
# solver statistics show few non-converged solves (and contacts where the
# short run must have some). The collision example is run in full and its
# restitution coefficients checked against the analytic value 0.71017.
#
# Included from unittest/CMakeLists.txt, whose LMP_TEST_ENVIRONMENT and
# LMP_MPIEXEC (mpirun with its flags) it uses; works without the latter
# (the 2-rank examples then run on one rank).

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "Example smoke tests skipped: no python3")
  return()
endif()

set(_driver "${CMAKE_CURRENT_SOURCE_DIR}/run_example.py")
get_filename_component(_examples "${CMAKE_CURRENT_SOURCE_DIR}/../../examples" ABSOLUTE)
if(LMP_MPIEXEC)
  list(JOIN LMP_MPIEXEC " " _mpiexec)
  set(_ranks 2)
else()
  set(_mpiexec "")
  set(_ranks 1)
endif()

# add_example_test(<name> <input relative to examples/> RANKS <n> [CONTACTS]
#                  [CHECKS <driver args>...] [VARS <lammps args>...])
function(add_example_test name input)
  cmake_parse_arguments(E "CONTACTS" "RANKS" "CHECKS;VARS" ${ARGN})
  if(NOT E_RANKS OR E_RANKS GREATER _ranks)
    set(E_RANKS 1)
  endif()
  set(_args --lmp $<TARGET_FILE:lmp> --input "${_examples}/${input}"
            --workdir "${CMAKE_CURRENT_BINARY_DIR}/${name}" --np ${E_RANKS})
  if(E_RANKS GREATER 1)
    list(APPEND _args "--mpiexec=${_mpiexec}")
  endif()
  if(E_CONTACTS)
    list(APPEND _args --contacts)
  endif()
  add_test(NAME Example:${name}
           COMMAND ${Python3_EXECUTABLE} ${_driver} ${_args} ${E_CHECKS} -- ${E_VARS})
  set_tests_properties(Example:${name} PROPERTIES ENVIRONMENT "${LMP_TEST_ENVIRONMENT}"
                       PROCESSORS ${E_RANKS} TIMEOUT 300 LABELS examples)
endfunction()

add_example_test(shapes shapes/in.shapes RANKS 1 VARS -var nsteps 200)
add_example_test(collision collision/in.collision RANKS 1 CONTACTS
                 CHECKS --value e_tip_to_tip "tip-to-tip \\(pair A\\) e = ([0-9.]+)" 0.705 0.715
                        --value e_side_on "side-on +\\(pair B\\) e = ([0-9.]+)" 0.705 0.715)
add_example_test(hopper hopper/in.hopper RANKS 2 CONTACTS
                 VARS -var nsettle 2500 -var nchunks 2 -var images no)
add_example_test(repose repose/in.repose RANKS 2 CONTACTS
                 VARS -var nbatches 5 -var nsettle 800 -var images no)
# spheres with rolling resistance (rolling sds), as rolling_sweep.sh runs them
add_example_test(repose-rolling repose/in.repose RANKS 2 CONTACTS
                 VARS -var nbatches 5 -var nsettle 800 -var images no -var n 2 -var mu_roll 0.2)
# the silo: grains on a floor (plane wall) in a cylinder open at its bottom (region wall)
add_example_test(walls walls/in.silo RANKS 1 CONTACTS
                 CHECKS --value floor_contacts "floor: ([0-9]+) contact-steps" 1 1e12
                        --value side_contacts "side: ([0-9]+) contact-steps" 1 1e12
                 VARS -var nbatches 2 -var nsettle 500 -var nrelax 500 -var ntime 100 -var images no)
# the rotating drum: a region cylinder turning about its axis lifts the bed
add_example_test(drum drum/in.drum RANKS 2 CONTACTS
                 CHECKS --value angle "dynamic angle of repose [^:]*: ([0-9.]+) \\+-" 2 80
                 VARS -var nsettle 2000 -var nspin 2000 -var nmeasure 2000 -var images no)
# the container check, short: 200 mixed grains settled in a cylinder on a floor, none escaped,
# floor + side wall loads = weight within 0.1% (check.sh runs 2000 grains for 1e5 steps); 16000
# steps: after 11000 the pile can still move (kinetic energy 4e-5 falling to 9e-6 in the
# averaging window, a momentum change of 0.17% of the weight over it)
add_example_test(container container/in.container RANKS 1 CONTACTS
                 CHECKS --value escaped "escaped: ([0-9]+) grains" 0 0
                        --value balance "force balance error: (-?[0-9.]+e[-+][0-9]+)" -0.001 0.001
                 VARS -var ngrains 200 -var radius 0.05 -var nsteps 16000 -var images no)
if(EXISTS "${_examples}/flagship/in.flagship")
  add_example_test(flagship flagship/in.flagship RANKS 2 CONTACTS
                   VARS -var nsteps 2000 -var nlayers 2)
endif()

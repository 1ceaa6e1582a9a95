# -*- CMake -*- file for the standalone tests of the superellipsoid contact kernel
# (src/ASPHERE/superellipsoid_*.h): header only,
# they need Eigen3 and GoogleTest, for which the parent project ran find_package()

if(TARGET GTest::gtest_main)
  set(KERNEL_GTEST_MAIN GTest::gtest_main)
elseif(TARGET GTest::GTestMain)
  set(KERNEL_GTEST_MAIN GTest::GTestMain)
elseif(TARGET GTest::Main)
  set(KERNEL_GTEST_MAIN GTest::Main)
else()
  message(FATAL_ERROR "Kernel tests need GoogleTest (GTest::gtest_main)")
endif()

set(KERNEL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../../src/ASPHERE)

# the random-pose tests take seconds optimised and minutes without: optimise them unless
# the build type already does
set(KERNEL_TEST_OPTIMIZE FALSE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT CMAKE_BUILD_TYPE MATCHES "Rel")
  set(KERNEL_TEST_OPTIMIZE TRUE)
endif()

foreach(_kernel_test superellipsoid_shape superellipsoid_contact superellipsoid_protocol
                     superellipsoid_wall)
  add_executable(test_${_kernel_test} test_${_kernel_test}.cpp)
  target_include_directories(test_${_kernel_test} PRIVATE ${KERNEL_SOURCE_DIR})
  target_link_libraries(test_${_kernel_test} PRIVATE ${KERNEL_GTEST_MAIN} Eigen3::Eigen)
  if(KERNEL_TEST_OPTIMIZE)
    target_compile_options(test_${_kernel_test} PRIVATE -O2)
  endif()
endforeach()

add_test(NAME Kernel:SuperellipsoidShape COMMAND test_superellipsoid_shape)
add_test(NAME Kernel:SuperellipsoidContact COMMAND test_superellipsoid_contact)
add_test(NAME Kernel:SuperellipsoidProtocol COMMAND test_superellipsoid_protocol)
add_test(NAME Kernel:SuperellipsoidWall COMMAND test_superellipsoid_wall)

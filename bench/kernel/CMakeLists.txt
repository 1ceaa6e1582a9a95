# -*- CMake -*- micro-benchmark of the superellipsoid contact kernel (header only, Eigen3);
# run by hand, never a test: build/bench/kernel/bench_superellipsoid_kernel [pairs] [steps]

if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 QUIET NO_MODULE)
endif()
if(NOT TARGET Eigen3::Eigen)
  message(STATUS "Eigen3 not found: skipping bench_superellipsoid_kernel")
  return()
endif()

add_executable(bench_superellipsoid_kernel bench_superellipsoid_kernel.cpp)
target_include_directories(bench_superellipsoid_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../../src/ASPHERE ${CMAKE_CURRENT_SOURCE_DIR}/../../unittest/ASPHERE/kernel)
target_link_libraries(bench_superellipsoid_kernel PRIVATE Eigen3::Eigen)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(bench_superellipsoid_kernel PRIVATE -O2)
endif()

# conditioning of the midway point of flat contacts vs blockiness (run by hand)
add_executable(midway_flat_faces midway_flat_faces.cpp)
target_include_directories(midway_flat_faces PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../src/ASPHERE)
target_link_libraries(midway_flat_faces PRIVATE Eigen3::Eigen)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(midway_flat_faces PRIVATE -O2)
endif()

cmake_minimum_required(VERSION 3.25)
project(drem VERSION 0.2.0 LANGUAGES CXX
  DESCRIPTION "Finite-time online parameter estimation by Dynamic Regressor Extension and Mixing")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(DREM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(DREM_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(DREM_BUILD_CLI "Build the drem command" ${PROJECT_IS_TOP_LEVEL})
option(DREM_BUILD_PYTHON "Build the Python module (when pybind11 and numpy are found)" ${PROJECT_IS_TOP_LEVEL})
option(DREM_UNITY_TESTS
  "Compile the sources of each test binary marked UNITY as one translation unit" ON)
# libFuzzer's coverage instrumentation (clang's -fsanitize=fuzzer-no-link) in the code the fuzz
# targets run: the command's library drem_cli and the targets themselves (tests/fuzz). The rest
# of the build (the tests, the prebuilt instances, main.cpp) is not fuzzed, and the
# instrumentation's callback on every comparison made the mechanical tests run 1.7 times as long
# under the sanitizers (docs/testing.md).
option(DREM_FUZZ_COVERAGE
  "Compile drem_cli and the fuzz targets with -fsanitize=fuzzer-no-link (clang)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

# The header-only core: Eigen only, no exceptions or RTTI needed, no heap after construction.
# The target is drem_core (exported as drem::drem) so that the name drem is the command's.
add_library(drem_core INTERFACE)
add_library(drem::drem ALIAS drem_core)
set_target_properties(drem_core PROPERTIES EXPORT_NAME drem)
target_include_directories(drem_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(drem_core INTERFACE Eigen3::Eigen)
target_compile_features(drem_core INTERFACE cxx_std_20)

# GCC collects garbage whenever its heap has grown by a share fixed from the machine's memory;
# the project's translation units, Eigen and model templates, grow heaps of 1 to 2 GB, so it
# collects many times over. Collecting from 1 GB on gives the same object code 10 to 15 % sooner
# for the heavy units, at up to a quarter more memory per compiler (docs/testing.md).
option(DREM_GCC_LESS_GC "Compile with GCC's garbage collector started at 1 GB" ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND DREM_GCC_LESS_GC)
  add_compile_options(--param=ggc-min-expand=100 --param=ggc-min-heapsize=1048576)
endif()

# Warnings for the project's own targets (not exported to consumers), and the instances of the
# friction, PMSM and timevarying models' update they share, compiled once (src/instances;
# docs/testing.md).
add_library(drem_instances STATIC src/instances/mechanical.cpp src/instances/pmsm.cpp
  src/instances/timevarying.cpp)
target_link_libraries(drem_instances PUBLIC drem::drem)
target_compile_options(drem_instances PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(drem_instances PUBLIC DREM_PREBUILT_INSTANCES)
set_target_properties(drem_instances PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module
add_library(drem_warnings INTERFACE)
target_compile_options(drem_warnings INTERFACE -Wall -Wextra -Wpedantic)
target_link_libraries(drem_warnings INTERFACE drem_instances)

include(CMakePackageConfigHelpers)
install(TARGETS drem_core EXPORT dremTargets)
install(DIRECTORY include/drem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  PATTERN "sim" EXCLUDE)
install(EXPORT dremTargets NAMESPACE drem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drem)
configure_package_config_file(cmake/dremConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dremConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dremConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dremConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dremConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/drem)

# Simulators (host only): plants, controllers, scenario runner on Boost.Odeint.
find_package(Boost 1.74 CONFIG)
if(Boost_FOUND)
  add_library(drem_sim INTERFACE)
  add_library(drem::sim ALIAS drem_sim)
  target_link_libraries(drem_sim INTERFACE drem::drem Boost::headers)
endif()

if(DREM_BUILD_CLI)
  if(NOT TARGET drem::sim)
    message(FATAL_ERROR "the drem command's scenarios need Boost.Odeint: "
      "apt-get install libboost-dev (or configure with -DDREM_BUILD_CLI=OFF)")
  endif()
  add_subdirectory(src/cli)
endif()

if(DREM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The benchmarks: built when named (bench/CMakeLists.txt), before the tests in the manifest, so
# that a build that names them with the rest starts their two long units (about 90 s of CPU each)
# first.
if(DREM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(DREM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

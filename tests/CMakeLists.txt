find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest binary per area (docs/testing.md), its cases registered with ctest one by one
# under the names of the cases, each with the label of its area (the folder's name).
#
#   drem_add_test(NAME SOURCES... [LIBS libs...] [UNITY] [RUNS_DREM] [COST seconds])
#     UNITY      the sources compiled as one translation unit (unity build, DREM_UNITY_TESTS):
#                for an area whose sources instantiate the same estimators and simulators,
#                whose templates are most of the compile time (docs/testing.md measures it)
#     RUNS_DREM  the cases run the built drem command (DREM_EXE, tests/cli/run_drem.hpp)
#     COST       the seconds a case takes, so that ctest -j starts the long ones first
function(drem_add_test name)
  cmake_parse_arguments(arg "UNITY;RUNS_DREM" "COST" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE drem::drem drem_warnings GTest::gtest GTest::gtest_main
    ${arg_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/tests/support)
  if(arg_UNITY AND DREM_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  if(arg_RUNS_DREM)
    target_compile_definitions(${name} PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
    add_dependencies(${name} drem)
  endif()
  set(properties ENVIRONMENT "DREM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" LABELS ${drem_test_area})
  if(arg_COST)
    list(APPEND properties COST ${arg_COST})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# drem_add_program_test(TEST_NAME TARGET ARGS... [COST seconds] [TIMEOUT seconds]
#                       [AREA area] [LABELS labels...]): a ctest test that runs a program of the
# tree (or any command), labelled with its area (the folder's, unless AREA names another) and
# LABELS.
function(drem_add_program_test test target)
  cmake_parse_arguments(arg "" "COST;TIMEOUT;AREA" "LABELS" ${ARGN})
  add_test(NAME ${test} COMMAND ${target} ${arg_UNPARSED_ARGUMENTS})
  if(NOT arg_AREA)
    set(arg_AREA ${drem_test_area})
  endif()
  set(labels ${arg_AREA} ${arg_LABELS})
  set_tests_properties(${test} PROPERTIES LABELS "${labels}")
  if(arg_COST)
    set_tests_properties(${test} PROPERTIES COST ${arg_COST})
  endif()
  if(arg_TIMEOUT)
    set_tests_properties(${test} PROPERTIES TIMEOUT ${arg_TIMEOUT})
  endif()
endfunction()

# drem_add_no_exceptions_rtti_check(AREA SOURCE [LIBS...]): SOURCE built with -fno-exceptions
# -fno-rtti, as a user of the header-only core may build it, and run as the test
# AREA.compiles_and_runs_without_exceptions_or_rtti (exit 0 when its estimates are right).
function(drem_add_no_exceptions_rtti_check area source)
  set(target drem_${area}_no_exceptions_rtti)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE drem::drem drem_warnings ${ARGN})
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  drem_add_program_test(${area}.compiles_and_runs_without_exceptions_or_rtti ${target})
endfunction()

# Every folder below tests/ owns its own CMakeLists.txt (consumer/ is a separate project that
# core/ builds against an installed drem); the folder's name is the label of its tests.
file(GLOB drem_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
# The reliability folder first: its units come among the longest, and ninja starts them in the
# manifest's order, so that they do not compile alone at the end of the build.
list(FILTER drem_test_dirs EXCLUDE REGEX "/reliability$")
list(PREPEND drem_test_dirs ${CMAKE_CURRENT_SOURCE_DIR}/reliability)
foreach(dir IN LISTS drem_test_dirs)
  get_filename_component(name ${dir} NAME)
  if(DREM_TEST_DIRS AND NOT name IN_LIST DREM_TEST_DIRS)
    continue()  # a developer's build of some folders only: -DDREM_TEST_DIRS="core;sim"
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name STREQUAL "consumer")
    set(drem_test_area ${name})
    add_subdirectory(${dir})
  endif()
endforeach()

find_package(GTest REQUIRED)
include(GoogleTest)

# drem_add_test(NAME SOURCES... [LIBS libs...]): one gtest binary, its cases registered with ctest.
function(drem_add_test name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE drem::drem drem_warnings GTest::gtest GTest::gtest_main
    ${arg_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support
    ${PROJECT_SOURCE_DIR}/tests/support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "DREM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# Every folder below tests/ owns its own CMakeLists.txt (consumer/ is a separate project that
# core/ builds against an installed drem).
file(GLOB drem_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS drem_test_dirs)
  get_filename_component(name ${dir} NAME)
  if(DREM_TEST_DIRS AND NOT name IN_LIST DREM_TEST_DIRS)
    continue()  # a developer's build of some folders only: -DDREM_TEST_DIRS="core;sim"
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name STREQUAL "consumer")
    add_subdirectory(${dir})
  endif()
endforeach()

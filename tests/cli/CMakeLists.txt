# Tests of the drem command (src/cli): unit tests of its parts, and end-to-end runs of the built
# executable on generated files.
if(NOT TARGET drem)
  return()
endif()

drem_add_test(cli_unit_tests test_csv.cpp test_config_reader.cpp test_settle_tracker.cpp
  LIBS drem_cli_core)
drem_add_test(cli_estimate_tests test_estimate_command.cpp)
drem_add_test(cli_simulate_tests test_simulate_command.cpp)
drem_add_test(cli_pipe_memory_tests test_pipe_memory.cpp)

foreach(t cli_unit_tests cli_estimate_tests cli_simulate_tests cli_pipe_memory_tests)
  target_compile_definitions(${t} PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(${t} drem)
endforeach()
find_package(Threads REQUIRED)
target_link_libraries(cli_pipe_memory_tests PRIVATE Threads::Threads)

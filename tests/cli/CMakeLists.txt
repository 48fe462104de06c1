# Tests of the drem command (src/cli): unit tests of its parts (linked with drem_cli), and
# end-to-end runs of the built executable on generated files.
if(NOT TARGET drem)
  return()
endif()

drem_add_test(cli_tests
  test_csv.cpp
  test_config_reader.cpp
  test_key_table.cpp
  test_settle_tracker.cpp
  test_estimate_command.cpp
  test_simulate_command.cpp
  LIBS drem_cli UNITY RUNS_DREM)

# Ten million rows through pipes, resident set measured: a binary of its own, so that its long
# cases (5 to 10 s) start first under ctest -j.
drem_add_test(cli_pipe_memory_tests test_pipe_memory.cpp RUNS_DREM COST 10)

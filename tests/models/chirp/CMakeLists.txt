# Seed 001, y = A sin(w0 t^n + phi): regressor, estimator, the issue's cases (tests/models/chirp).
drem_add_test(drem_chirp_tests test_regressor.cpp test_estimator.cpp test_fast_paths.cpp)

# The long record (~1e7 samples; a few seconds in Release).
drem_add_test(drem_chirp_long_record_tests test_long_record.cpp)

# Counts operator new, so it needs a binary of its own.
drem_add_test(drem_chirp_no_allocation_tests test_no_allocation.cpp)

# The model must compile and run without exceptions or RTTI.
add_executable(drem_chirp_no_exceptions_rtti no_exceptions_rtti.cpp)
target_link_libraries(drem_chirp_no_exceptions_rtti PRIVATE drem::drem drem_warnings)
target_compile_options(drem_chirp_no_exceptions_rtti PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME chirp.compiles_and_runs_without_exceptions_or_rtti
  COMMAND drem_chirp_no_exceptions_rtti)

# The figures of docs/chirp.md (not a test): build drem_chirp_figures and run it.
add_executable(drem_chirp_figures chirp_figures.cpp)
target_link_libraries(drem_chirp_figures PRIVATE drem::drem drem_warnings)

# End to end through the drem command, when it is built.
if(TARGET drem)
  drem_add_test(drem_chirp_cli_tests test_cli.cpp)
  target_compile_definitions(drem_chirp_cli_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(drem_chirp_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(drem_chirp_cli_tests drem)
endif()

# The timevarying model (seed 000): configuration, filters, the paper's figures, the issue's cases.
# The experiments integrate the plant with Boost.Odeint (drem::sim), so they need Boost.
if(TARGET drem::sim)
  drem_add_test(drem_timevarying_tests
    test_config.cpp
    test_filters.cpp
    test_estimator.cpp
    LIBS drem::sim)

  # Counts operator new, so it needs a binary of its own.
  drem_add_test(drem_timevarying_no_allocation_tests test_no_allocation.cpp LIBS drem::sim)

  # Prints the figures quoted in docs/timevarying.md (not a test; run it by hand).
  add_executable(drem_timevarying_figures figures.cpp)
  target_link_libraries(drem_timevarying_figures PRIVATE drem::sim drem_warnings)
endif()

# The model must compile and run without exceptions or RTTI.
add_executable(drem_timevarying_no_exceptions_rtti no_exceptions_rtti.cpp)
target_link_libraries(drem_timevarying_no_exceptions_rtti PRIVATE drem::drem drem_warnings)
target_compile_options(drem_timevarying_no_exceptions_rtti PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME timevarying.compiles_and_runs_without_exceptions_or_rtti
  COMMAND drem_timevarying_no_exceptions_rtti)

# End to end through the drem command: drem estimate timevarying and drem simulate nomoto.
if(TARGET drem AND TARGET drem::sim)
  drem_add_test(drem_timevarying_cli_tests test_cli.cpp LIBS drem::sim)
  target_compile_definitions(drem_timevarying_cli_tests PRIVATE
    DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(drem_timevarying_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(drem_timevarying_cli_tests drem)
endif()

# Seed 002: the PMSM model (two stages) and the mechanical model (its stage 2 on its own).
# The PMSM experiments drive the motor with the simulator (drem::sim: Boost.Odeint).
drem_add_test(drem_mechanical_tests test_mechanical.cpp)

if(TARGET drem::sim)
  drem_add_test(drem_pmsm_tests
    test_config.cpp
    test_paper.cpp
    test_motors.cpp
    LIBS drem::sim)

  # Prints the figures quoted in docs/pmsm.md (not a test; run it by hand).
  add_executable(drem_pmsm_figures figures.cpp)
  target_link_libraries(drem_pmsm_figures PRIVATE drem::sim drem_warnings)
endif()

# Counts operator new, so it needs a binary of its own.
drem_add_test(drem_pmsm_no_allocation_tests test_no_allocation.cpp)

# Both models must compile and run without exceptions or RTTI.
add_executable(drem_pmsm_no_exceptions_rtti no_exceptions_rtti.cpp)
target_link_libraries(drem_pmsm_no_exceptions_rtti PRIVATE drem::drem drem_warnings)
target_compile_options(drem_pmsm_no_exceptions_rtti PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME pmsm.compiles_and_runs_without_exceptions_or_rtti COMMAND drem_pmsm_no_exceptions_rtti)

# End to end through the drem command (when it is built).
if(TARGET drem AND TARGET drem::sim)
  drem_add_test(drem_pmsm_cli_tests test_cli.cpp LIBS drem::sim)
  target_compile_definitions(drem_pmsm_cli_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(drem_pmsm_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(drem_pmsm_cli_tests drem)
endif()

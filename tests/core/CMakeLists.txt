drem_add_test(drem_core_tests
  test_filters.cpp
  test_mixing.cpp
  test_generator.cpp
  test_scalar_estimators.cpp
  test_kreisselmeier.cpp
  test_properties.cpp
  test_step_clock.cpp
  test_lag_chain_holds.cpp)

# The real-time discipline: no heap allocation in any update() (operator new is counted).
drem_add_test(drem_no_allocation_tests test_no_allocation.cpp)

# The core must compile and run without exceptions or RTTI.
add_executable(drem_no_exceptions_rtti no_exceptions_rtti.cpp)
target_link_libraries(drem_no_exceptions_rtti PRIVATE drem::drem drem_warnings)
target_compile_options(drem_no_exceptions_rtti PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME core.compiles_and_runs_without_exceptions_or_rtti COMMAND drem_no_exceptions_rtti)

# An installed drem is found by find_package from a consumer project.
add_test(NAME core.installed_package_is_found_by_a_consumer_project
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake)

# The header-only core: filters, mixing, generators, estimators, Kreisselmeier, properties, the
# scalar estimators at the edges of floating point, and the real-time discipline (no heap
# allocation in any update(): operator new is counted).
drem_add_test(drem_core_tests
  test_filters.cpp
  test_mixing.cpp
  test_generator.cpp
  test_scalar_estimators.cpp
  test_kreisselmeier.cpp
  test_properties.cpp
  test_step_clock.cpp
  test_lag_chain_holds.cpp
  test_floating_point_edges.cpp
  test_fast_math.cpp
  test_assert.cpp
  test_sample_status.cpp
  test_no_allocation.cpp)

drem_add_no_exceptions_rtti_check(core no_exceptions_rtti.cpp)

# An installed drem is found by find_package from a consumer project.
drem_add_program_test(core.installed_package_is_found_by_a_consumer_project ${CMAKE_COMMAND}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
  -P ${PROJECT_SOURCE_DIR}/tests/consumer/run.cmake
  COST 6)

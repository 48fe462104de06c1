# The timevarying model (Dang, Pyrkin, Bobtsov, Vedyakov 2021): configuration, filters, the
# paper's figures, no allocation, and end to end through the drem command (drem estimate
# timevarying, drem simulate nomoto). The experiments integrate the plant with Boost.Odeint.
if(TARGET drem::sim)
  set(drem_timevarying_sources test_config.cpp test_filters.cpp test_estimator.cpp
    test_no_allocation.cpp)
  if(TARGET drem)
    drem_add_test(drem_timevarying_tests ${drem_timevarying_sources} test_cli.cpp
      LIBS drem::sim UNITY RUNS_DREM)
  else()
    drem_add_test(drem_timevarying_tests ${drem_timevarying_sources} LIBS drem::sim UNITY)
  endif()

  # Prints the figures quoted in docs/timevarying.md (not a test; built only when named, as the
  # page says: scripts/test does not compile it).
  add_executable(drem_timevarying_figures EXCLUDE_FROM_ALL figures.cpp)
  target_link_libraries(drem_timevarying_figures PRIVATE drem::sim drem_warnings)
endif()

drem_add_no_exceptions_rtti_check(timevarying no_exceptions_rtti.cpp)

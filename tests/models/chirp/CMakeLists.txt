# y = A sin(w0 t^n + phi) (Korotina, Aranovskiy, Bobtsov 2020): regressor, estimator, fast
# paths, recovery on demand, no allocation, the Cramér-Rao bound, and end to end through the drem
# command when it is built.
set(drem_chirp_sources test_regressor.cpp test_estimator.cpp test_fast_paths.cpp
  test_no_allocation.cpp test_cramer_rao.cpp test_refinement.cpp test_defaults.cpp
  test_on_demand.cpp)
if(TARGET drem)
  drem_add_test(drem_chirp_tests ${drem_chirp_sources} test_cli.cpp UNITY RUNS_DREM)
else()
  drem_add_test(drem_chirp_tests ${drem_chirp_sources} UNITY)
endif()

# The long record (1e7 samples, about 9 s in Release): a binary of its own, started first.
drem_add_test(drem_chirp_long_record_tests test_long_record.cpp COST 9)

drem_add_no_exceptions_rtti_check(chirp no_exceptions_rtti.cpp)

# The figures of docs/chirp.md (not a test): build drem_chirp_figures and run it (built only
# when named: scripts/test does not compile it).
add_executable(drem_chirp_figures EXCLUDE_FROM_ALL chirp_figures.cpp)
target_link_libraries(drem_chirp_figures PRIVATE drem::drem drem_warnings)
target_include_directories(drem_chirp_figures PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

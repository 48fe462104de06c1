# The baselines drem compares DREM with (include/drem/baselines), heap-free, and `drem compare`.
set(drem_baselines_sources test_baselines.cpp test_baselines_no_allocation.cpp)
if(TARGET drem)
  drem_add_test(baselines_tests ${drem_baselines_sources} test_compare_command.cpp RUNS_DREM)
else()
  drem_add_test(baselines_tests ${drem_baselines_sources})
endif()

# The baselines, like the core, compile and run without exceptions or RTTI.
drem_add_no_exceptions_rtti_check(baselines no_exceptions_rtti.cpp)

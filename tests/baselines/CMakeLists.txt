# The baselines drem compares DREM with (include/drem/baselines) and `drem compare`.
drem_add_test(baselines_tests test_baselines.cpp)
drem_add_test(baselines_no_allocation_tests test_baselines_no_allocation.cpp)

if(TARGET drem)
  drem_add_test(baselines_compare_command_tests test_compare_command.cpp)
  target_compile_definitions(baselines_compare_command_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(baselines_compare_command_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(baselines_compare_command_tests drem)
endif()

# The baselines, like the core, compile and run without exceptions or RTTI.
add_executable(baselines_no_exceptions_rtti no_exceptions_rtti.cpp)
target_link_libraries(baselines_no_exceptions_rtti PRIVATE drem::drem drem_warnings)
target_compile_options(baselines_no_exceptions_rtti PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME baselines.compile_and_run_without_exceptions_or_rtti
  COMMAND baselines_no_exceptions_rtti)

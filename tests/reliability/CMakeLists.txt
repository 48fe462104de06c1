# Reliability (docs/reliability.md): the estimators and models at the edges of floating point,
# with lost excitation, bad samples and repeated or missing time stamps; the soak program.
drem_add_test(reliability_core_edges_tests test_core_edges.cpp)
drem_add_test(reliability_model_edges_tests test_model_edges.cpp)

# drem estimate on broken files (needs the command).
if(TARGET drem)
  drem_add_test(reliability_broken_files_tests test_broken_files.cpp)
  target_compile_definitions(reliability_broken_files_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
  target_include_directories(reliability_broken_files_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
  add_dependencies(reliability_broken_files_tests drem)
endif()

# Soak (docs/reliability.md): 1e6 updates of each model in the tests (the docs report 1e8). A
# release-build test: the asan preset leaves it out.
add_executable(reliability_soak soak.cpp)
target_link_libraries(reliability_soak PRIVATE drem::drem drem_warnings)
target_include_directories(reliability_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_test(NAME reliability.soak_1e6_updates_per_model COMMAND reliability_soak --updates 1000000)
set_tests_properties(reliability.soak_1e6_updates_per_model PROPERTIES TIMEOUT 600)

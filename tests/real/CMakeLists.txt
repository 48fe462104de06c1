# Tests on the measured data beside the checkout (../shared/data/real, docs/real-data.md): the
# mechanical model on the HSM150 servo rig (CSV and the original .mat), the timevarying model on
# the KVLCC2 zig-zag tests. Each test skips, saying so, when the data are absent.
if(NOT TARGET drem)
  return()
endif()

drem_add_test(real_data_tests test_hsm150.cpp test_kvlcc2.cpp)
target_compile_definitions(real_data_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
target_include_directories(real_data_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(real_data_tests drem)

# The .mat reader on small files written by libmatio (no measured data needed).
drem_add_test(mat_input_tests test_mat_input.cpp LIBS PkgConfig::MATIO)
target_compile_definitions(mat_input_tests PRIVATE DREM_EXE="$<TARGET_FILE:drem>")
target_include_directories(mat_input_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(mat_input_tests drem)

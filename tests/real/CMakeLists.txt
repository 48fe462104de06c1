# Tests on the measured data beside the checkout (../shared/data/real, docs/real-data.md): the
# mechanical model on the HSM150 servo rig (CSV and the original .mat), the timevarying model on
# the KVLCC2 zig-zag tests (each skips, saying so, when the data are absent); and the .mat
# reader on small files written by libmatio (no measured data needed).
if(NOT TARGET drem)
  return()
endif()

drem_add_test(real_data_tests test_hsm150.cpp test_kvlcc2.cpp test_mat_input.cpp
  LIBS PkgConfig::MATIO UNITY RUNS_DREM)

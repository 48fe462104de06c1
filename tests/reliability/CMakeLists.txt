# Reliability (docs/reliability.md): the models at the edges of floating point, with lost
# excitation, bad samples and repeated or missing time stamps; drem estimate on broken files and
# every model through drem estimate in each choice of its keys (when the command is built); the
# soak program. The core's estimators at the edges of floating point
# are core tests (tests/core/test_floating_point_edges.cpp).
set(drem_reliability_sources test_model_edges.cpp)
if(TARGET drem)
  drem_add_test(reliability_tests ${drem_reliability_sources} test_broken_files.cpp
    test_command_variants.cpp UNITY RUNS_DREM)
else()
  drem_add_test(reliability_tests ${drem_reliability_sources} UNITY)
endif()

# Soak (docs/reliability.md): 1e6 updates of each model in the default run; 1e8 updates of each
# stationary model (timevarying, mechanical, pmsm: 30 to 80 s each) labelled slow, run by
# `scripts/test --long`. The chirp's 1e8 figure is a sampling limit, not a drift
# (docs/reliability.md); its long record is drem_chirp_long_record_tests.
add_executable(reliability_soak soak.cpp)
target_link_libraries(reliability_soak PRIVATE drem::drem drem_warnings)
target_include_directories(reliability_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
drem_add_program_test(reliability.soak_1e6_updates_per_model reliability_soak --updates 1000000
  TIMEOUT 600)
foreach(model timevarying mechanical pmsm)
  drem_add_program_test(reliability.soak_1e8_updates_${model} reliability_soak
    --updates 100000000 --model ${model} LABELS slow TIMEOUT 1800 COST 80)
endforeach()

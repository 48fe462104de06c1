find_package(benchmark REQUIRED)
# Built when named (docs/performance.md: --target drem_bench drem_count), not by `all`: its two
# units take 180 s of CPU, 15 % of the release build, and no test runs it; scripts/test
# therefore does not compile it, and a change that breaks it shows when the benchmarks are run.
add_executable(drem_bench EXCLUDE_FROM_ALL bench_core.cpp bench_models.cpp)
target_link_libraries(drem_bench PRIVATE drem::drem drem::sim drem_warnings benchmark::benchmark_main)
set_target_properties(drem_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The same workloads, N updates at a time, for instruction counts: bench/callgrind.sh builds it
# when it runs (not part of `all` either).
add_executable(drem_count EXCLUDE_FROM_ALL count_instructions.cpp)
target_link_libraries(drem_count PRIVATE drem::drem drem::sim drem_warnings)
set_target_properties(drem_count PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The full and the packed Kreisselmeier extension with their mixing (extension_workloads.hpp), apart
# from the model workloads so as not to change how those are inlined: `bench/callgrind.sh
# build/release 20000 drem_count_extension`, and its benchmarks in drem_bench_extension.
add_executable(drem_count_extension EXCLUDE_FROM_ALL count_instructions.cpp)
target_compile_definitions(drem_count_extension PRIVATE DREM_COUNT_EXTENSION)
target_link_libraries(drem_count_extension PRIVATE drem::drem drem_warnings)
set_target_properties(drem_count_extension PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      ${CMAKE_CURRENT_BINARY_DIR})
add_executable(drem_bench_extension EXCLUDE_FROM_ALL bench_extension.cpp)
target_link_libraries(drem_bench_extension PRIVATE drem::drem drem_warnings
                                                   benchmark::benchmark_main)
set_target_properties(drem_bench_extension PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                      ${CMAKE_CURRENT_BINARY_DIR})

# The benchmarks measure the models as a user of the header-only library compiles them: every
# template in the benchmark's own translation unit, not the project's prebuilt instances (whose
# absence from the unit also changes what GCC inlines there).
foreach(t drem_bench drem_count drem_count_extension drem_bench_extension)
  target_compile_options(${t} PRIVATE -UDREM_PREBUILT_INSTANCES)
endforeach()

# Fuzz targets of the drem command's readers (docs/reliability.md):
#   fuzz_csv     the CSV reader (src/cli/csv.cpp) on arbitrary bytes
#   fuzz_config  the config reader (TOML file + --set) through every model adapter's factory
# Both link the command's library drem_cli (src/cli/CMakeLists.txt), compiled once per build.
# With clang and libFuzzer (the `sanitize` preset: clang++, everything built with
# -fsanitize=address,undefined, drem_cli and the targets also with libFuzzer's coverage
# instrumentation, DREM_FUZZ_COVERAGE) each is a libFuzzer program, and ctest runs it for
# DREM_FUZZ_SECONDS (30) from the committed seeds in corpus/ (label "fuzz"). With any other
# compiler (the release build) each is a replay program that runs the seeds once.
if(NOT TARGET drem_cli)
  return()
endif()

set(DREM_FUZZ_SECONDS 30 CACHE STRING "Length of each ctest fuzz run [s]")

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]] DREM_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_LINK_OPTIONS)

function(drem_add_fuzz name)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(DREM_HAVE_LIBFUZZER)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    if(DREM_FUZZ_COVERAGE)
      target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE drem_cli drem_warnings)
  if(DREM_HAVE_LIBFUZZER)
    # New inputs go to the build tree; the committed seeds are only read.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
    file(MAKE_DIRECTORY ${work})
    drem_add_program_test(fuzz.${name} fuzz_${name}
      -max_total_time=${DREM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
      -print_final_stats=1 ${work} ${corpus}
      TIMEOUT 300 COST ${DREM_FUZZ_SECONDS})
    set_tests_properties(fuzz.${name} PROPERTIES
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
  else()
    drem_add_program_test(fuzz.${name}_replay fuzz_${name} ${corpus})
  endif()
endfunction()

drem_add_fuzz(csv)
drem_add_fuzz(config)

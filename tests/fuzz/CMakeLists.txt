# Fuzz targets of the drem command's readers (docs/reliability.md):
#   fuzz_csv     the CSV reader (src/cli/csv.cpp) on arbitrary bytes
#   fuzz_config  the config reader (TOML file + --set) through every model adapter's factory
# With clang and libFuzzer (the `fuzz` preset: CMAKE_CXX_COMPILER=clang++, everything built with
# -fsanitize=fuzzer-no-link,address,undefined) each is a libFuzzer program, and ctest runs it for
# DREM_FUZZ_SECONDS (30) from the committed seeds in corpus/ (label "fuzz"). With any other
# compiler (the release and asan builds) each is a replay program that runs the seeds once.
if(NOT TARGET drem_cli_core)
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

# The adapters and everything else the drem command compiles besides main.cpp, with the
# libraries it links: read from the target drem itself (src/cli/CMakeLists.txt), so that the fuzz
# target follows the command's source list.
get_target_property(drem_cli_sources drem SOURCES)
get_target_property(drem_cli_dir drem SOURCE_DIR)
set(drem_fuzz_cli_sources)
foreach(src IN LISTS drem_cli_sources)
  if(NOT IS_ABSOLUTE ${src})
    set(src ${drem_cli_dir}/${src})
  endif()
  get_filename_component(src_name ${src} NAME)
  if(NOT src_name STREQUAL "main.cpp")
    list(APPEND drem_fuzz_cli_sources ${src})
  endif()
endforeach()
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
get_target_property(drem_fuzz_cli_libs drem LINK_LIBRARIES)

function(drem_add_fuzz name)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(DREM_HAVE_LIBFUZZER)
    add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp ${ARGN})
  endif()
  target_link_libraries(fuzz_${name} PRIVATE drem_cli_core drem_warnings)
  if(DREM_HAVE_LIBFUZZER)
    # New inputs go to the build tree; the committed seeds are only read.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz.${name}
      COMMAND fuzz_${name} -max_total_time=${DREM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 ${work} ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
      TIMEOUT 300 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
  else()
    add_test(NAME fuzz.${name}_replay COMMAND fuzz_${name} ${corpus})
  endif()
endfunction()

drem_add_fuzz(csv)
drem_add_fuzz(config ${drem_fuzz_cli_sources})
target_link_libraries(fuzz_config PRIVATE ${drem_fuzz_cli_libs})
get_target_property(drem_fuzz_cli_defs drem COMPILE_DEFINITIONS)
if(drem_fuzz_cli_defs)
  target_compile_definitions(fuzz_config PRIVATE ${drem_fuzz_cli_defs})
endif()

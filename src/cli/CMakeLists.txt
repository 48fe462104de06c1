# The `drem` command: estimate (CSV in, CSV out), simulate (built-in scenarios), compare, list.
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # MATLAB .mat input (libmatio-dev)

# drem_cli: every source of the command but main.cpp (the framework: config, CSV streams, the
# estimate, simulate and compare pipelines; the registry and its adapters under models/ and
# scenarios/, one file each, one line each in adapters.inc). Compiled once per build and linked
# by the command, the CLI unit tests, fuzz_config and the Python module, hence
# position-independent (-fno-semantic-interposition keeps calls inside it direct, as in a
# non-PIC build).
file(GLOB drem_cli_adapters CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cpp)
add_library(drem_cli STATIC
  background_reader.cpp
  background_writer.cpp
  compare.cpp
  compare_records.cpp
  config.cpp
  csv.cpp
  estimate.cpp
  help.cpp
  mat_input.cpp
  paths.cpp
  progress.cpp
  registry.cpp
  settle.cpp
  signals.cpp
  simulate.cpp
  ${drem_cli_adapters})
set_target_properties(drem_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(drem_cli PRIVATE -fno-semantic-interposition)
if(DREM_FUZZ_COVERAGE)  # the fuzz targets run this library (tests/fuzz)
  target_compile_options(drem_cli PRIVATE -fsanitize=fuzzer-no-link)
endif()
target_include_directories(drem_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(drem_cli
  PUBLIC drem::drem tomlplusplus::tomlplusplus muparser::muparser Threads::Threads
  PRIVATE drem_warnings drem::sim PkgConfig::MATIO)
target_compile_definitions(drem_cli PRIVATE
  DREM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DREM_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")
# The sources that instantiate the same model compile as one unit (unity groups): a model's
# adapter with the scenario that drives it (the pmsm group with the mechanical model, its stage
# 2), and compare with its records. Each group compiles in 55 to 65 % of the time of its parts
# (docs/testing.md). In a group two files may not define the same name in an anonymous
# namespace; an adapter that no group lists compiles on its own.
set_source_files_properties(models/pmsm.cpp scenarios/pmsm.cpp models/mechanical.cpp
  PROPERTIES UNITY_GROUP pmsm)
set_source_files_properties(models/timevarying.cpp scenarios/nomoto.cpp
  PROPERTIES UNITY_GROUP timevarying)
set_source_files_properties(models/chirp.cpp scenarios/chirp.cpp PROPERTIES UNITY_GROUP chirp)
set_source_files_properties(compare.cpp compare_records.cpp PROPERTIES UNITY_GROUP compare)
set_target_properties(drem_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)

# The command: target drem, file build/<preset>/drem (the library target is drem_core).
add_executable(drem main.cpp)
target_link_libraries(drem PRIVATE drem_cli drem_warnings CLI11::CLI11)
target_compile_definitions(drem PRIVATE DREM_VERSION="${PROJECT_VERSION}")
set_target_properties(drem PROPERTIES OUTPUT_NAME drem
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

install(TARGETS drem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/drem/scenarios
  FILES_MATCHING PATTERN "*.toml")
install(FILES ${PROJECT_SOURCE_DIR}/python/drem_plot.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/drem/python OPTIONAL)

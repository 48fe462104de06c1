# The `drem` command: estimate (CSV in, CSV out), simulate (built-in scenarios), list.
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(muparser REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # MATLAB .mat input (libmatio-dev)

# The framework (config, CSV streams, the estimate and simulate pipelines), without adapters:
# the drem command and the unit tests under tests/cli both link it.
add_library(drem_cli_core STATIC
  background_reader.cpp
  background_writer.cpp
  config.cpp
  csv.cpp
  estimate.cpp
  help.cpp
  mat_input.cpp
  paths.cpp
  progress.cpp
  signals.cpp
  settle.cpp
  simulate.cpp)
target_include_directories(drem_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(drem_cli_core PUBLIC drem::drem tomlplusplus::tomlplusplus Threads::Threads
  PRIVATE drem_warnings PkgConfig::MATIO)
target_compile_definitions(drem_cli_core PRIVATE
  DREM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DREM_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}")

# Adapters: one file each under models/ and scenarios/, one line each in adapters.inc.
file(GLOB drem_cli_adapters CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.cpp)

# The command: target drem, file build/<preset>/drem (the library target is drem_core).
add_executable(drem main.cpp registry.cpp compare.cpp compare_records.cpp ${drem_cli_adapters})
target_link_libraries(drem PRIVATE drem_cli_core drem::drem drem_warnings CLI11::CLI11
  tomlplusplus::tomlplusplus muparser::muparser)
if(TARGET drem::sim)
  target_link_libraries(drem PRIVATE drem::sim)
endif()
target_compile_definitions(drem PRIVATE DREM_VERSION="${PROJECT_VERSION}")
set_target_properties(drem PROPERTIES OUTPUT_NAME drem
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

install(TARGETS drem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/drem/scenarios
  FILES_MATCHING PATTERN "*.toml")
install(FILES ${PROJECT_SOURCE_DIR}/python/drem_plot.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/drem/python OPTIONAL)

// Where drem finds its data files, in this order:
//   scenarios:     $DREM_SCENARIO_PATH (directories separated by ':'),
//                  <exe>/../share/drem/scenarios (installed), <source>/scenarios (build tree)
//   plot script:   <exe>/../share/drem/python/drem_plot.py, <source>/python/drem_plot.py
//   python:        $DREM_PYTHON, else /usr/bin/python3 (Debian's, with python3-matplotlib),
//                  else python3 on PATH
// <exe> is the directory of the running executable, <source> the source tree it was built from.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dremcli {

std::filesystem::path executable_dir();
std::vector<std::filesystem::path> scenario_dirs();
// The file NAME.toml in the first scenario directory that has it.
std::optional<std::filesystem::path> find_scenario_file(const std::string& name);
// Every NAME.toml in the scenario directories (the first of each name), sorted by name.
std::vector<std::filesystem::path> builtin_scenario_files();
std::optional<std::filesystem::path> find_plot_script();
std::vector<std::filesystem::path> plot_script_candidates();
std::string python_command();

}  // namespace dremcli

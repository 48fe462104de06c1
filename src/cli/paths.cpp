#include "paths.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <string_view>
#include <system_error>

namespace dremcli {

namespace fs = std::filesystem;

namespace {

fs::path install_data_dir() {
  return executable_dir() / ".." / DREM_INSTALL_DATADIR / "drem";
}

fs::path source_dir() {
  return fs::path(DREM_SOURCE_DIR);
}

}  // namespace

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path(ec) : exe.parent_path();
}

std::vector<fs::path> scenario_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("DREM_SCENARIO_PATH"); env != nullptr) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      const auto part = rest.substr(0, colon);
      if (!part.empty()) dirs.emplace_back(part);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  dirs.push_back((install_data_dir() / "scenarios").lexically_normal());
  dirs.push_back(source_dir() / "scenarios");
  return dirs;
}

std::optional<fs::path> find_scenario_file(const std::string& name) {
  std::error_code ec;
  for (const auto& dir : scenario_dirs()) {
    const fs::path p = dir / (name + ".toml");
    if (fs::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
}

std::vector<fs::path> builtin_scenario_files() {
  std::map<std::string, fs::path> by_name;
  std::error_code ec;
  for (const auto& dir : scenario_dirs()) {
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const fs::path& p = entry.path();
      if (p.extension() == ".toml" && entry.is_regular_file(ec)) {
        by_name.emplace(p.stem().string(), p);  // the first directory wins
      }
    }
  }
  std::vector<fs::path> out;
  for (auto& [name, p] : by_name) out.push_back(p);
  return out;
}

std::vector<fs::path> plot_script_candidates() {
  return {(install_data_dir() / "python" / "drem_plot.py").lexically_normal(),
          source_dir() / "python" / "drem_plot.py"};
}

std::optional<fs::path> find_plot_script() {
  std::error_code ec;
  for (const auto& p : plot_script_candidates()) {
    if (fs::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
}

std::string python_command() {
  if (const char* env = std::getenv("DREM_PYTHON"); env != nullptr && *env != '\0') return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

}  // namespace dremcli

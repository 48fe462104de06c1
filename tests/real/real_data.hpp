// Helpers of the tests on measured data: where the data are, and reading a CSV of numbers (the
// data files and drem's output) into columns.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dremtest {

// DREM_SOURCE_DIR/../shared/data/real, or empty when it is not there.
inline std::filesystem::path real_data_dir() {
  const char* src = std::getenv("DREM_SOURCE_DIR");
  if (src == nullptr) return {};
  const auto dir = std::filesystem::path(src) / ".." / "shared" / "data" / "real";
  return std::filesystem::is_directory(dir) ? std::filesystem::canonical(dir)
                                            : std::filesystem::path{};
}

#define DREM_REQUIRE_REAL_DATA(dir)                                                           \
  const std::filesystem::path dir = ::dremtest::real_data_dir();                              \
  if (dir.empty()) {                                                                          \
    GTEST_SKIP() << "no measured data: expected them in $DREM_SOURCE_DIR/../shared/data/real" \
                 << " (see docs/real-data.md)";                                               \
  }

struct Table {
  std::map<std::string, std::vector<double>> columns;
  std::vector<std::string> names;
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns.find(name);
    if (it == columns.end()) throw std::runtime_error("no column " + name);
    return it->second;
  }
  std::size_t rows() const { return names.empty() ? 0 : columns.at(names[0]).size(); }
};

inline Table parse_csv(std::istream& in) {
  Table t;
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) t.names.push_back(name);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream row(line);
    std::size_t i = 0;
    for (std::string field; std::getline(row, field, ',') && i < t.names.size(); ++i) {
      t.columns[t.names[i]].push_back(
          std::strtod(field.c_str(), nullptr));  // stod rejects subnormals
    }
  }
  return t;
}

inline Table read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  return parse_csv(in);
}

inline Table parse_csv_text(const std::string& text) {
  std::istringstream in(text);
  return parse_csv(in);
}

}  // namespace dremtest

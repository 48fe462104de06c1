// drem simulate SCENARIO: run a scenario and write DIR/estimates.csv, DIR/summary.json,
// DIR/figures.json and the figures (PNG, by python/drem_plot.py).
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace dremcli {

struct SimulateOptions {
  std::string scenario;                // built-in name or path to a .toml file
  std::optional<std::string> out_dir;  // default: out/NAME
  std::vector<std::string> sets;       // "key=value" overrides of the scenario file
};

// Throws UsageError / ConfigError (exit 2, before the simulation starts), IoError; returns the
// exit code otherwise: 0, or 1 when the simulation or the plot script failed.
int run_simulate(const SimulateOptions& options, std::span<const ScenarioAdapter* const> adapters);

// The figure spec drem_plot.py reads (JSON), for the given figures of DIR/csv_name.
std::string figures_json(const std::string& csv_name, const std::vector<Figure>& figures);

// A JSON string literal.
std::string json_string(std::string_view s);
// A JSON number, or null when not finite.
std::string json_number(double v);

}  // namespace dremcli

// drem simulate SCENARIO: run a scenario and write DIR/estimates.csv, DIR/summary.json,
// DIR/figures.json and the figures (PNG, by python/drem_plot.py).
#pragma once

#include <filesystem>
#include <memory>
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

// The scenario that a `drem simulate` (or `drem compare`) argument names, configured from its file
// and the "key=value" overrides: every usage and config error is thrown here (exit 2).
struct LoadedScenario {
  std::string name;
  std::unique_ptr<Simulation> simulation;
};
LoadedScenario load_scenario(const std::string& arg, const std::vector<std::string>& sets,
                             std::span<const ScenarioAdapter* const> adapters);

// Runs python/drem_plot.py on a figure spec (figures.json); 0 also when python or matplotlib is
// missing (reported on stderr), 1 when the script failed.
int run_plot_script(const std::filesystem::path& spec);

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

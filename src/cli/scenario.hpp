// The plug-in interface of `drem simulate SCENARIO`: a simulation that closes the loop (plant,
// controller, noise, estimator) and streams one row per sample of
//     t, true values, estimated values, other signals
// A scenario adds one adapter file, src/cli/scenarios/NAME.cpp, defining
//
//     const dremcli::ScenarioAdapter& NAME_scenario();
//
// and one line DREM_CLI_SCENARIO(NAME) in src/cli/adapters.inc. Its settings are a TOML file,
// scenarios/NAME.toml (the built-in ones; a user passes a path to their own), whose top-level key
//     scenario = "NAME"          # which adapter runs it (default: the file's name)
//     description = "one line"   # optional, shown by drem list
// is read by the framework and every other key by the adapter's factory, exactly as for a model
// (ConfigReader: typed getters, unknown keys reported, --set overrides).
//
// The framework writes DIR/estimates.csv (t, then columns()), DIR/summary.json (for each
// parameter: final true value, estimate, relative error, settled_at, the first time after which
// the relative error stays within 1 %, and crb where the scenario gives one) and the figures as PNG
// through python/drem_plot.py.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"

namespace dremcli {

// An estimated parameter: its name in summary.json and the columns holding truth and estimate.
struct ParameterSpec {
  std::string name{};             // "R"
  std::string true_column{};      // "R_true"
  std::string estimate_column{};  // "R"
  // The relative error is |estimate - truth| / scale; scale 0 means |truth| of the same row
  // (give a scale for a parameter whose true value is zero, or passes through it).
  double scale = 0;
  // The Cramér-Rao bound on the standard deviation of an unbiased estimate from the record's
  // samples, in the parameter's unit; written to summary.json as "crb" when finite (the chirp
  // scenario with noise).
  double crb = std::numeric_limits<double>::quiet_NaN();
};

// One line in a figure. style: truth (dashed, dark), estimate (solid), error (solid; with
// minus set, plots |column - minus|, divided by |minus| when relative), signal (solid, thin).
struct Series {
  std::string column{};
  std::string label{};
  std::string style = "estimate";
  std::string minus{};
  bool relative = false;
};

struct ComparisonRecord;  // compare.hpp

// One axes of a figure.
struct Panel {
  std::string ylabel{};  // with units, "R [Ohm]"
  bool log_y = false;
  std::vector<Series> series{};
};

// One figure (one paper figure): DIR/file, panels stacked vertically, sharing the x axis.
struct Figure {
  std::string file{};  // "fig1_speed.png"
  std::string title{};
  std::string xlabel = "t [s]";
  std::string x = "t";  // x column
  std::vector<Panel> panels{};
};

// Where a simulation sends its rows: values follow Simulation::columns().
class RowSink {
 public:
  virtual void row(double t, std::span<const double> values) = 0;

 protected:
  ~RowSink() = default;
};

class Simulation {
 public:
  virtual ~Simulation() = default;
  // Columns after "t" in estimates.csv, in the order run() passes them.
  virtual std::vector<std::string> columns() const = 0;
  virtual std::vector<ParameterSpec> parameters() const = 0;
  virtual std::vector<Figure> figures() const = 0;
  // Runs to the end, one sink.row() per output sample, t strictly increasing. A failure is an
  // exception (std::runtime_error: "drem: scenario 'NAME' failed: ...", exit 1).
  virtual void run(RowSink& sink) = 0;
  // For `drem compare` (compare.hpp): the scenario's estimator run on its samples (noise_free:
  // with the noise switched off), recorded with the regression it formed; null if not supported.
  virtual std::shared_ptr<ComparisonRecord> record_comparison(bool /*noise_free*/) const {
    return nullptr;
  }
};

struct ScenarioAdapter {
  std::string_view name;
  std::string_view summary;
  std::span<const ConfigKey> keys;
  std::unique_ptr<Simulation> (*make)(ConfigReader& config);  // throws ConfigError
  bool hidden = false;
};

}  // namespace dremcli

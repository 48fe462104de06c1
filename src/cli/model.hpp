// The plug-in interface of `drem estimate MODEL`: how a model of the library is reached from a
// CSV stream. A model adds one adapter file, src/cli/models/NAME.cpp, defining
//
//     const dremcli::ModelAdapter& NAME_model();
//
// and one line DREM_CLI_MODEL(NAME) in src/cli/adapters.inc. Everything else (the config file
// and --set, unknown keys, the CSV columns, the time check, bad rows, --every, output, progress,
// exit codes) is the framework's.
//
// The run, for every model:
//   1. config = --config FILE.toml with the --set overrides applied;
//   2. model = adapter.make(reader): reads its keys through the ConfigReader (typed getters),
//      checks them, and throws ConfigError for a bad one: reader.fail(key, why), or
//      reader.check(cfg.validate()) to report a library Config's Problems; then every key the
//      factory did not read is reported as unknown. All of this happens before any data is read
//      (exit 2). The factory is the place for every allocation the model needs;
//   3. the input must have a column "t" and the columns model->inputs();
//   4. for every row (t strictly increasing and every value finite, else a data error, exit 3):
//      model->update(t, inputs, outputs); the output row is t followed by model->outputs().
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"

namespace dremcli {

// Why a model rejected a row (a data error: "drem: FILE:LINE: MESSAGE"); nullopt when it took it.
using RowError = std::optional<std::string>;

// One configured model, ready for rows.
class Model {
 public:
  virtual ~Model() = default;

  // Input columns it needs besides "t", in the order update() receives them.
  virtual std::vector<std::string> inputs() const = 0;
  // Output columns it writes after "t", in the order update() fills them.
  virtual std::vector<std::string> outputs() const = 0;

  // One sample. in.size() == inputs().size() and out.size() == outputs().size(); t is strictly
  // greater than at the previous call and every value is finite (the framework checks both).
  // Must not allocate on success. On a bad sample (e.g. t before signal.t0) return the reason and
  // leave the state as it was: with --skip-bad-rows the run goes on with the next row.
  virtual RowError update(double t, std::span<const double> in, std::span<double> out) = 0;

  // Warnings about the whole record once the last row is in (e.g. parameters the data did not
  // determine), one line each; the framework prints them to stderr as "drem: warning: ...".
  virtual std::vector<std::string> finish() const { return {}; }
};

struct ModelAdapter {
  std::string_view name;                                 // as typed: drem estimate NAME
  std::string_view summary;                              // one line, for drem list and --help
  std::span<const ConfigKey> keys;                       // every key the factory reads, for --help
  std::unique_ptr<Model> (*make)(ConfigReader& config);  // throws ConfigError
  bool hidden = false;  // left out of drem list and the --help overview
};

}  // namespace dremcli

// drem estimate MODEL: a CSV of samples in, a CSV of estimates out, one row per row, streaming.
//
// The contract, for every model:
//   - Config: --config FILE.toml, then each --set key=value in order. The model's factory reads
//     it; a key it did not read is an unknown key. Any config or usage error (unknown key, wrong
//     type, missing required key, bad value, unknown model, an input that cannot be opened, an
//     output that cannot be created) exits 2 before a byte of data is read, and an output file is
//     not created (or truncated) then.
//   - Input (csv.hpp): column t and the model's input columns, found by name. A missing column,
//     an empty file, a bad field, a non-finite value, a row with fewer or more fields than the
//     header, t not strictly increasing, or a row the model rejects: exit 3 with
//     "drem: FILE:LINE: ..." after every row before it is written and flushed. A file with a
//     header and no rows is not an error: the output is the header alone, exit 0, and a warning.
//   - A MATLAB .mat input (a name ending in .mat, or --mat-variable / --mat-columns given) is
//     read by MatReader (mat_input.hpp) behind the same row interface; its rows are named
//     "FILE:VARIABLE:ROW" in messages.
//   - Gaps: a row whose t is more than --max-gap (default 10) times the first step after the
//     previous good row is a data error (exit 3, "a gap of ..."): the models would take the whole
//     gap as one step of the declared hold, which is not what happened in it. --max-gap 0 accepts
//     any step (irregular sampling). A gap is not a bad row: --skip-bad-rows does not skip it.
//   - --skip-bad-rows: a bad row (not a missing column or an empty file) is a warning instead,
//     the first ten shown, and "drem: skipped N bad rows" at the end; exit 0. The time check is
//     then against the last good row.
//   - Output: t and the model's output columns, numbers in shortest round-trip form. --every N
//     writes good rows 0, N, 2N, ... Rows are written by a second thread as they are computed;
//     whenever drem is about to wait for input, the rows so far go out. SIGINT, SIGTERM or SIGHUP
//     stops the run after the current row: the rows computed so far are written, and drem then
//     dies by that signal. Only whole lines are ever written.
//   - Progress on stderr when it is a terminal and the output is not (progress.hpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "model.hpp"

namespace dremcli {

struct EstimateOptions {
  std::string input;                       // "-" = standard input
  std::string output = "-";                // "-" = standard output
  std::optional<std::string> config_file;  // TOML
  std::vector<std::string> sets;           // "key=value", applied after the file, in order
  std::size_t every = 1;                   // write output rows 0, N, 2N, ... (of the good rows)
  bool skip_bad_rows = false;              // a bad row is a warning, counted at the end
  double max_gap = 10;                     // largest step, in first steps (0: no limit)
  // MAT input (mat_input.hpp; used for an input named *.mat, or when either is given): the
  // variable and its column names (else the config keys input.mat_variable, input.mat_columns).
  std::optional<std::string> mat_variable;
  std::vector<std::string> mat_columns;
};

// Builds the config (file, then --set), then the model (ConfigError, exit 2, before any data is
// read), then streams. Throws UsageError, ConfigError, DataError or IoError; returns the exit
// code otherwise (0).
int run_estimate(const ModelAdapter& adapter, const EstimateOptions& options);

// The config table of --config FILE and the --set overrides (UsageError / ConfigError).
toml::table build_config(const std::optional<std::string>& file,
                         const std::vector<std::string>& sets);

}  // namespace dremcli

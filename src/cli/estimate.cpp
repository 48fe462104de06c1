#include "estimate.hpp"

#include <cstdio>
#include <string>
#include <type_traits>

#include "background_reader.hpp"
#include "background_writer.hpp"
#include "csv.hpp"
#include "errors.hpp"
#include "mat_input.hpp"
#include "progress.hpp"
#include "signals.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

// Bad rows shown one by one with --skip-bad-rows before only the count is kept.
constexpr std::size_t max_warnings = 10;

}  // namespace

toml::table build_config(const std::optional<std::string>& file,
                         const std::vector<std::string>& sets) {
  toml::table root = file ? load_config_file(*file) : toml::table{};
  for (const auto& s : sets) apply_set(root, s);
  return root;
}

namespace {

// Step 4 of run_estimate: the rows of `reader` (a CsvReader, a BackgroundCsvReader or a
// MatReader, header read) through the model to `writer` (header written).
template <class Reader>
int rows_through(Reader& reader, CsvWriter& writer, Model* model,
                 const std::vector<std::string>& in_columns,
                 const std::vector<std::string>& out_columns, const EstimateOptions& options) {
  BackgroundCsvWriter rows_out(writer, out_columns.size());
  // Before waiting for input, hand the rows so far to the writer, which writes them at once.
  reader.on_refill([&rows_out] { rows_out.submit(); });
  const auto flush_all = [&] {
    rows_out.flush();
    writer.flush();  // the header, when no row was written
  };

  std::vector<double> in(in_columns.size());
  std::vector<double> out(out_columns.size());
  const std::span<const double> model_in(in.data() + 1, in.size() - 1);
  const std::span<double> model_out(out.data() + 1, out.size() - 1);
  const std::span<const double> out_row(out);

  Progress progress(Progress::should_show(writer.fd()), reader.size());
  std::uint64_t rows = 0;  // good rows
  std::uint64_t bad = 0;
  double prev_t = 0;
  double first_step = 0;  // t_1 - t_0 of the good rows: the scale of a gap
  std::uint64_t prev_line = 0;
  std::size_t until_write = 0;  // good rows to go before the next written one

  const auto bad_row = [&](const std::string& message) {
    const std::string text = reader.name() + ":" + std::to_string(reader.line()) + ": " + message;
    if (!options.skip_bad_rows) {
      progress.done();
      flush_all();
      throw DataError(text);
    }
    if (++bad <= max_warnings) {
      progress.done();
      std::fprintf(stderr, "drem: warning: %s (row skipped)\n", text.c_str());
    }
  };

  for (;;) {
    const auto r = reader.next(in);
    if (r == Reader::Row::end) break;
    if (r == Reader::Row::bad) {
      bad_row(reader.error());
      continue;
    }
    const double t = in[0];
    if (rows > 0 && !(t > prev_t)) {
      bad_row("column 't': " + format_number(t) + " is not after the previous time " +
              format_number(prev_t) + " (line " + std::to_string(prev_line) + ")");
      continue;
    }
    if (rows > 0 && options.max_gap > 0) {
      const double step = t - prev_t;
      if (first_step == 0) {
        first_step = step;
      } else if (step > options.max_gap * first_step) {
        progress.done();
        flush_all();
        throw DataError(reader.name() + ":" + std::to_string(reader.line()) +
                        ": column 't': " + format_number(t) + " comes " + format_number(step) +
                        " after the previous time (line " + std::to_string(prev_line) +
                        "): a gap of " + format_number(step / first_step) +
                        " times the first step " + format_number(first_step) +
                        " (more than --max-gap " + format_number(options.max_gap) +
                        "; --max-gap 0 takes any step as one step of the declared hold)");
      }
    }
    if (RowError e = model->update(t, model_in, model_out)) {
      bad_row(*e);
      continue;
    }
    prev_t = t;
    prev_line = reader.line();
    out[0] = t;
    if (until_write == 0) {
      rows_out.write_row(out_row);
      until_write = options.every;
    }
    --until_write;
    ++rows;
    progress.tick(rows, reader.bytes_read());
    if (stop_requested()) break;
  }
  progress.done();
  flush_all();
  reraise_stop_signal();

  if (bad > max_warnings) {
    std::fprintf(stderr, "drem: (%llu more bad rows not shown)\n",
                 static_cast<unsigned long long>(bad - max_warnings));
  }
  if (bad > 0) {
    std::fprintf(stderr, "drem: skipped %llu bad row%s\n", static_cast<unsigned long long>(bad),
                 bad == 1 ? "" : "s");
  }
  if (rows == 0 && bad == 0) {
    std::fprintf(stderr, "drem: warning: %s has a header but no data rows\n",
                 reader.name().c_str());
  } else {
    for (const auto& w : model->finish()) std::fprintf(stderr, "drem: warning: %s\n", w.c_str());
  }
  return exit_ok;
}

// Steps 3 and 4 of run_estimate on an opened input (CsvReader or MatReader).
template <class Reader>
int stream(Reader& reader, CsvWriter& writer, Model* model,
           const std::vector<std::string>& in_columns, const std::vector<std::string>& out_columns,
           const EstimateOptions& options) {
  // 3. Header.
  reader.read_header();
  reader.select(in_columns);
  writer.write_header(out_columns);
  // 4. Rows. A CSV file is parsed on a thread of its own, ahead of the model (and the output's
  // formatting has one too), so that the three share the machine's cores.
  if constexpr (std::is_same_v<Reader, CsvReader>) {
    if (reader.regular_file()) {
      BackgroundCsvReader parsed(reader, in_columns.size());
      return rows_through(parsed, writer, model, in_columns, out_columns, options);
    }
  }
  return rows_through(reader, writer, model, in_columns, out_columns, options);
}

// The MAT input's options: the command line's, else the config's input.mat_variable and
// input.mat_columns (read, so not unknown keys, for every model).
MatOptions mat_options(ConfigReader& config, const EstimateOptions& options) {
  MatOptions m;
  m.variable =
      options.mat_variable ? options.mat_variable : config.find<std::string>("input.mat_variable");
  const auto columns = config.find<std::vector<std::string>>("input.mat_columns");
  m.columns = !options.mat_columns.empty() ? options.mat_columns
                                           : columns.value_or(std::vector<std::string>{});
  return m;
}

}  // namespace

int run_estimate(const ModelAdapter& adapter, const EstimateOptions& options) {
  // 1. Config and model: every usage error before any data is read.
  ConfigReader config(build_config(options.config_file, options.sets));
  config.add_hints(adapter.keys);
  const MatOptions mat = mat_options(config, options);
  std::unique_ptr<Model> model = adapter.make(config);
  config.finish();
  config.print_warnings();
  if (options.every == 0) throw UsageError("--every must be at least 1");

  std::vector<std::string> in_columns{"t"};
  for (auto& c : model->inputs()) in_columns.push_back(std::move(c));
  std::vector<std::string> out_columns{"t"};
  for (auto& c : model->outputs()) out_columns.push_back(std::move(c));

  // 2. Open both ends (input first: a bad input path must not truncate the output file). A .mat
  // input (or one given MAT options) is read by MatReader, anything else as CSV.
  const bool is_mat =
      is_mat_path(options.input) || options.mat_variable || !options.mat_columns.empty();
  // The config's MAT keys do not choose the reader (a config serves many inputs), so on an input
  // read as CSV they would be ignored: an error instead of a silent skip.
  if (!is_mat && (mat.variable || !mat.columns.empty())) {
    const char* key = mat.variable ? "input.mat_variable" : "input.mat_columns";
    throw ConfigError(key, std::string("config key '") + key +
                               "': applies to a MATLAB .mat input, but '" + options.input +
                               "' is read as CSV (name a .mat file, or remove the key)");
  }
  if (is_mat) {
    MatReader reader(options.input, mat);
    CsvWriter writer(options.output);
    install_stop_handlers();
    return stream(reader, writer, model.get(), in_columns, out_columns, options);
  }
  CsvReader reader(options.input);
  CsvWriter writer(options.output);
  install_stop_handlers();
  return stream(reader, writer, model.get(), in_columns, out_columns, options);
}

}  // namespace dremcli

#include "simulate.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "csv.hpp"
#include "errors.hpp"
#include "paths.hpp"
#include "settle.hpp"
#include "text.hpp"

extern char** environ;

namespace dremcli {

namespace fs = std::filesystem;

namespace {

// Exit status of drem_plot.py when matplotlib cannot be imported.
constexpr int plot_status_no_matplotlib = 10;

// Relative error within which a parameter counts as settled (summary.json, settled_at).
constexpr double settle_tolerance = 0.01;

std::string known_names(std::span<const ScenarioAdapter* const> adapters) {
  std::string s;
  for (const auto& f : builtin_scenario_files()) s += (s.empty() ? "" : ", ") + f.stem().string();
  for (const auto* a : adapters) {
    if (a->hidden || find_scenario_file(std::string(a->name))) continue;
    s += (s.empty() ? "" : ", ") + std::string(a->name);
  }
  return s.empty() ? "none" : s;
}

const ScenarioAdapter* find_in(std::span<const ScenarioAdapter* const> adapters,
                               std::string_view name) {
  for (const auto* a : adapters) {
    if (a->name == name) return a;
  }
  return nullptr;
}

std::size_t column_index(const std::vector<std::string>& columns, const std::string& name,
                         const std::string& what) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) {
    throw std::logic_error(what + " names column '" + name +
                           "', which the scenario does not write");
  }
  return static_cast<std::size_t>(it - columns.begin());
}

// Writes the rows to estimates.csv and follows every parameter's error.
class Recorder final : public RowSink {
 public:
  Recorder(CsvWriter& writer, std::size_t width, std::vector<ParameterSpec> params,
           const std::vector<std::string>& columns)
      : writer_(writer), row_(width + 1), params_(std::move(params)) {
    for (const auto& p : params_) {
      truth_.push_back(column_index(columns, p.true_column, "parameter '" + p.name + "'"));
      estimate_.push_back(column_index(columns, p.estimate_column, "parameter '" + p.name + "'"));
      trackers_.emplace_back(settle_tolerance, p.scale);
    }
  }

  void row(double t, std::span<const double> values) override {
    if (values.size() + 1 != row_.size()) {
      throw std::logic_error("a row of " + std::to_string(values.size()) + " values, expected " +
                             std::to_string(row_.size() - 1));
    }
    if (rows_ > 0 && !(t > last_t_)) {
      throw std::logic_error("t = " + format_number(t) + " is not after the previous row's " +
                             format_number(last_t_));
    }
    row_[0] = t;
    std::copy(values.begin(), values.end(), row_.begin() + 1);
    writer_.write_row(row_);
    for (std::size_t i = 0; i < trackers_.size(); ++i) {
      trackers_[i].add(t, values[truth_[i]], values[estimate_[i]]);
    }
    last_t_ = t;
    ++rows_;
  }

  std::uint64_t rows() const { return rows_; }
  const std::vector<ParameterSpec>& params() const { return params_; }
  const std::vector<SettleTracker>& trackers() const { return trackers_; }

 private:
  CsvWriter& writer_;
  std::vector<double> row_;
  std::vector<ParameterSpec> params_;
  std::vector<std::size_t> truth_, estimate_;
  std::vector<SettleTracker> trackers_;
  std::uint64_t rows_ = 0;
  double last_t_ = 0;
};

std::string summary_json(const std::string& scenario, const Recorder& rec) {
  std::string s = "{\n  \"scenario\": " + json_string(scenario) + ",\n  \"parameters\": {";
  const auto& params = rec.params();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto& tr = rec.trackers()[i];
    const auto settled = tr.settled_at();
    s += (i ? ",\n    " : "\n    ") + json_string(params[i].name) +
         ": {\"true\": " + json_number(tr.last_truth()) +
         ", \"estimate\": " + json_number(tr.last_estimate()) +
         ", \"rel_error\": " + json_number(tr.last_rel_error()) +
         ", \"settled_at\": " + (settled ? json_number(*settled) : std::string("null")) +
         (std::isfinite(params[i].crb) ? ", \"crb\": " + json_number(params[i].crb) : "") + "}";
  }
  s += params.empty() ? "}\n}\n" : "\n  }\n}\n";
  return s;
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw IoError("cannot write " + path.string());
}

// Runs the plot script; returns 0 when the figures were made or could not be for want of
// python or matplotlib (reported once), 1 when the script failed.
int make_figures(const fs::path& spec) {
  const auto script = find_plot_script();
  if (!script) {
    std::string where;
    for (const auto& p : plot_script_candidates())
      where += (where.empty() ? "" : ", ") + p.string();
    std::fprintf(stderr,
                 "drem: figures not made: drem_plot.py not found (looked in %s); "
                 "estimates.csv and summary.json are written\n",
                 where.c_str());
    return exit_ok;
  }
  const std::string python = python_command();
  const std::string script_s = script->string();
  const std::string spec_s = spec.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script_s.c_str()),
                             const_cast<char*>(spec_s.c_str()), nullptr};
  pid_t pid = 0;
  const int err = ::posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    std::fprintf(stderr,
                 "drem: figures not made: cannot run %s (%s); estimates.csv and summary.json "
                 "are written\n",
                 python.c_str(), std::strerror(err));
    return exit_ok;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::fprintf(stderr, "drem: figures: waitpid: %s\n", std::strerror(errno));
      return exit_failure;
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return exit_ok;
  if (WIFEXITED(status) && WEXITSTATUS(status) == plot_status_no_matplotlib) {
    std::fprintf(stderr,
                 "drem: figures not made: matplotlib is not available to %s (on Debian: apt-get "
                 "install python3-matplotlib); estimates.csv and summary.json are written\n",
                 python.c_str());
    return exit_ok;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    std::fprintf(stderr,
                 "drem: figures not made: cannot run %s; estimates.csv and summary.json are "
                 "written\n",
                 python.c_str());
    return exit_ok;
  }
  std::fprintf(stderr, "drem: figures failed: %s %s %s ended with %s %d\n", python.c_str(),
               script_s.c_str(), spec_s.c_str(), WIFEXITED(status) ? "status" : "signal",
               WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
  return exit_failure;
}

}  // namespace

int run_plot_script(const fs::path& spec) {
  return make_figures(spec);
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  return std::isfinite(v) ? format_number(v) : "null";
}

std::string figures_json(const std::string& csv_name, const std::vector<Figure>& figures) {
  std::string s = "{\n  \"csv\": " + json_string(csv_name) + ",\n  \"figures\": [";
  for (std::size_t f = 0; f < figures.size(); ++f) {
    const Figure& fig = figures[f];
    s += (f ? ",\n    {" : "\n    {");
    s += "\"file\": " + json_string(fig.file) + ", \"title\": " + json_string(fig.title) +
         ", \"xlabel\": " + json_string(fig.xlabel) + ", \"x\": " + json_string(fig.x) +
         ", \"panels\": [";
    for (std::size_t p = 0; p < fig.panels.size(); ++p) {
      const Panel& panel = fig.panels[p];
      s += (p ? ",\n      {" : "\n      {");
      s += "\"ylabel\": " + json_string(panel.ylabel) +
           ", \"log_y\": " + (panel.log_y ? "true" : "false") + ", \"series\": [";
      for (std::size_t i = 0; i < panel.series.size(); ++i) {
        const Series& se = panel.series[i];
        s += (i ? ",\n        {" : "\n        {");
        s += "\"column\": " + json_string(se.column) + ", \"label\": " + json_string(se.label) +
             ", \"style\": " + json_string(se.style) + ", \"minus\": " + json_string(se.minus) +
             ", \"relative\": " + (se.relative ? "true" : "false") + "}";
      }
      s += "]}";
    }
    s += "]}";
  }
  s += figures.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return s;
}

LoadedScenario load_scenario(const std::string& arg, const std::vector<std::string>& sets,
                             std::span<const ScenarioAdapter* const> adapters) {
  // 1. Which scenario: a path, a built-in file, or an adapter run with its defaults.
  std::optional<fs::path> file;
  std::string name;
  std::error_code ec;
  const bool is_path = arg.find('/') != std::string::npos ||
                       (arg.size() > 5 && arg.compare(arg.size() - 5, 5, ".toml") == 0);
  if (is_path) {
    if (!fs::is_regular_file(arg, ec)) {
      throw UsageError("cannot read scenario file '" + arg + "': no such file");
    }
    file = fs::path(arg);
    name = file->stem().string();
  } else if (auto found = find_scenario_file(arg)) {
    file = *found;
    name = arg;
  } else if (const auto* a = find_in(adapters, arg); a != nullptr) {
    name = arg;
  } else {
    throw UsageError("unknown scenario '" + arg + "' (built-in: " + known_names(adapters) +
                     "; or give the path of a scenario .toml file)");
  }

  // 2. Its config, and the simulation: every usage error before it runs.
  toml::table root = file ? load_config_file(file->string()) : toml::table{};
  for (const auto& s : sets) apply_set(root, s);
  ConfigReader config(std::move(root));
  const auto kind_key = config.find<std::string>("scenario");
  config.find<std::string>("description");
  const std::string kind = kind_key.value_or(name);
  const ScenarioAdapter* adapter = find_in(adapters, kind);
  if (adapter == nullptr) {
    std::string known;
    for (const auto* a : adapters) {
      if (!a->hidden) known += (known.empty() ? "" : ", ") + std::string(a->name);
    }
    if (!kind_key) {
      throw ConfigError("scenario", "missing required config key 'scenario' in " + arg +
                                        " (the simulation to run: " + known + ")");
    }
    config.fail("scenario", "unknown simulation '" + kind + "' (known: " + known + ")");
  }
  config.add_hints(adapter->keys);
  std::unique_ptr<Simulation> sim = adapter->make(config);
  config.finish();
  config.print_warnings();
  return {name, std::move(sim)};
}

int run_simulate(const SimulateOptions& options, std::span<const ScenarioAdapter* const> adapters) {
  auto [name, sim] = load_scenario(options.scenario, options.sets, adapters);
  std::error_code ec;

  const std::vector<std::string> columns = sim->columns();
  const std::vector<Figure> figures = sim->figures();

  // 3. Output directory and files.
  const fs::path dir = options.out_dir ? fs::path(*options.out_dir) : fs::path("out") / name;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw UsageError("cannot create output directory '" + dir.string() + "': " + ec.message());
  }
  const fs::path csv_path = dir / "estimates.csv";
  std::uint64_t rows = 0;
  std::string summary;
  std::vector<std::pair<std::string, SettleTracker>> table;
  {
    CsvWriter writer(csv_path.string());
    std::vector<std::string> header{"t"};
    header.insert(header.end(), columns.begin(), columns.end());
    writer.write_header(header);
    Recorder recorder(writer, columns.size(), sim->parameters(), columns);
    try {
      sim->run(recorder);
    } catch (const UsageError&) {
      throw;
    } catch (const std::exception& e) {
      writer.flush();
      std::fprintf(stderr, "drem: scenario '%s' failed: %s (rows so far are in %s)\n", name.c_str(),
                   e.what(), csv_path.string().c_str());
      return exit_failure;
    }
    writer.flush();
    rows = recorder.rows();
    summary = summary_json(name, recorder);
    for (std::size_t i = 0; i < recorder.params().size(); ++i) {
      table.emplace_back(recorder.params()[i].name, recorder.trackers()[i]);
    }
  }
  write_text_file(dir / "summary.json", summary);

  // 4. Report.
  std::printf("%s: %llu rows in %s\n", name.c_str(), static_cast<unsigned long long>(rows),
              csv_path.string().c_str());
  if (!table.empty()) {
    std::printf("  %-12s %-24s %-24s %-12s %s\n", "parameter", "true", "estimate", "rel_error",
                "settled_at");
    for (const auto& [pname, tr] : table) {
      const auto settled = tr.settled_at();
      char rel[32];
      std::snprintf(rel, sizeof rel, "%.3g", tr.last_rel_error());
      std::printf("  %-12s %-24s %-24s %-12s %s\n", pname.c_str(),
                  format_number(tr.last_truth()).c_str(), format_number(tr.last_estimate()).c_str(),
                  rel, settled ? format_number(*settled).c_str() : "never");
    }
  }
  std::fflush(stdout);

  // 5. Figures.
  if (figures.empty()) return exit_ok;
  const fs::path spec = dir / "figures.json";
  write_text_file(spec, figures_json("estimates.csv", figures));
  return make_figures(spec);
}

}  // namespace dremcli

// The drem command. Exit codes: 0 ok; 1 a system or simulation failure; 2 usage or config error
// (always before any data is read); 3 bad input data (the complete rows before it are written).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "compare.hpp"
#include "errors.hpp"
#include "estimate.hpp"
#include "help.hpp"
#include "paths.hpp"
#include "registry.hpp"
#include "simulate.hpp"

namespace {

using namespace dremcli;

std::string model_names() {
  std::string s;
  for (const auto* m : models()) {
    if (!m->hidden) s += (s.empty() ? "" : ", ") + std::string(m->name);
  }
  return s.empty() ? "none" : s;
}

std::string models_help(const std::string& chosen) {
  if (const auto* m = find_model(chosen)) {
    return "Config keys (in the --config TOML file, or --set key=value):\n" +
           describe_keys(m->name, m->summary, m->keys);
  }
  std::string s =
      "Input: a CSV file with a header row; column t (time, strictly increasing) and the model's "
      "input columns, found by name.\nOutput: t and the model's output columns, one row per "
      "input row.\n\nModels and their config keys (in the --config TOML file, or --set "
      "key=value):\n";
  for (const auto* m : models()) {
    if (!m->hidden) s += "\n" + describe_keys(m->name, m->summary, m->keys);
  }
  return s;
}

std::string scenarios_help(const std::string& chosen) {
  if (const auto* a = find_scenario(chosen)) {
    return "Config keys (in the scenario file, or --set key=value):\n" +
           describe_keys(a->name, a->summary, a->keys);
  }
  std::string s =
      "Writes DIR/estimates.csv, DIR/summary.json and the scenario's figures (PNG).\n"
      "A scenario file is TOML: scenario = \"NAME\" picks the simulation, every other key is "
      "one of its config keys.\n\nScenarios and their config keys:\n";
  for (const auto* a : scenarios()) {
    if (!a->hidden) s += "\n" + describe_keys(a->name, a->summary, a->keys);
  }
  return s;
}

int list() {
  std::size_t w = 0;
  for (const auto* m : models()) w = std::max(w, m->name.size());
  const auto files = builtin_scenario_files();
  for (const auto& f : files) w = std::max(w, f.stem().string().size());
  for (const auto* m : models()) {
    if (!m->hidden) {
      std::printf("model     %-*s  %.*s\n", static_cast<int>(w), std::string(m->name).c_str(),
                  static_cast<int>(m->summary.size()), m->summary.data());
    }
  }
  for (const auto& f : files) {
    // The one-line description: the file's own, else its simulation's summary.
    std::string what;
    try {
      const toml::table t = toml::parse_file(f.string());
      const std::string kind = t["scenario"].value_or(f.stem().string());
      if (auto d = t["description"].value<std::string>()) {
        what = *d;
      } else if (const auto* a = find_scenario(kind)) {
        what = std::string(a->summary);
      }
    } catch (const std::exception& e) {
      what = std::string("(unreadable: ") + e.what() + ")";
    }
    std::printf("scenario  %-*s  %s\n", static_cast<int>(w), f.stem().string().c_str(),
                what.c_str());
  }
  for (const auto* a : scenarios()) {
    if (a->hidden || find_scenario_file(std::string(a->name))) continue;
    std::printf("scenario  %-*s  %.*s\n", static_cast<int>(w), std::string(a->name).c_str(),
                static_cast<int>(a->summary.size()), a->summary.data());
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drem: finite-time online parameter estimation (DREM)", "drem"};
  app.set_version_flag("--version", "drem " DREM_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 1 system or simulation failure, 2 usage or config error, 3 bad input "
      "data.");

  // estimate
  EstimateOptions est;
  std::string model_name;
  std::string config_file;
  auto* estimate = app.add_subcommand(
      "estimate", "estimate a model's parameters from a CSV of samples, streaming");
  estimate->add_option("MODEL", model_name, "the model: " + model_names())->required();
  estimate
      ->add_option("-i,--input", est.input, "input CSV ('-' = standard input) or MATLAB .mat file")
      ->required();
  estimate->add_option("-c,--config", config_file, "config file (TOML)");
  estimate->add_option("--set", est.sets, "override a config key: key=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  estimate->add_option("-o,--output", est.output, "output CSV ('-' = standard output, default)");
  estimate->add_option("--every", est.every, "write every Nth output row (rows 0, N, 2N, ...)")
      ->check(CLI::PositiveNumber);
  estimate->add_option(
      "--mat-variable", est.mat_variable,
      "MAT input (*.mat): the variable holding the samples (config input.mat_variable; "
      "default: the only matrix)");
  estimate
      ->add_option("--mat-columns", est.mat_columns,
                   "MAT input: the name of each column of that matrix, in order (config "
                   "input.mat_columns)")
      ->delimiter(',')
      ->type_name("NAME,...");
  estimate
      ->add_option("--max-gap", est.max_gap,
                   "largest step between rows, in first steps; a larger one is a data error "
                   "(0: any step)")
      ->default_val(10)
      ->check(CLI::NonNegativeNumber);
  estimate->add_flag("--skip-bad-rows", est.skip_bad_rows,
                     "warn about bad rows and go on (their count is printed at the end)");
  estimate->footer([&model_name] { return models_help(model_name); });

  // simulate
  SimulateOptions sim;
  std::string out_dir;
  auto* simulate = app.add_subcommand(
      "simulate", "run a scenario: simulation and estimator, with summary and figures");
  simulate->add_option("SCENARIO", sim.scenario, "built-in scenario name, or a scenario .toml file")
      ->required();
  simulate->add_option("-o,--output-dir", out_dir, "output directory (default: out/SCENARIO)");
  simulate->add_option("--set", sim.sets, "override a scenario key: key=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  simulate->footer([&sim] { return scenarios_help(sim.scenario); });

  // compare
  CompareOptions cmp;
  std::string cmp_out_dir, cmp_input;
  auto* compare = app.add_subcommand(
      "compare", "DREM beside RLS, a Kalman filter and a plain gradient on a scenario's samples");
  std::string cmp_config;
  compare
      ->add_option("SCENARIO", cmp.target,
                   "built-in scenario name or .toml file; with --input, the model (chirp, pmsm, "
                   "mechanical, timevarying)")
      ->required();
  compare->add_option("-i,--input", cmp_input,
                      "CSV of samples with the model's input columns and the truth as true_NAME");
  compare->add_option("-c,--config", cmp_config, "the model's config file (TOML), with --input");
  compare->add_option("-o,--output-dir", cmp_out_dir,
                      "output directory (default: out/compare_SCENARIO)");
  compare->add_option("--set", cmp.sets, "override a scenario key: key=value (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  compare->footer(
      "Writes DIR/comparison.csv (method, parameter, final_rel_error, settled_at, "
      "max_error_after_settling, ns_per_update, setting, mean_error_last_fifth), DIR/tuning.csv, "
      "DIR/errors.csv and "
      "DIR/comparison_errors.png. With --input FILE: truth columns true_NAME for every "
      "parameter (chirp: A, omega0, phi; pmsm: R, L, lambda_m, j, f, tau_L; mechanical: its "
      "friction model's, e.g. j, f, f_c, tau_L), and for mechanical the inverse-model least "
      "squares beside the baselines (method idim_ls; keys idim.cutoff [Hz, 0: automatic], "
      "idim.order, idim.decimation, idim.dead_band). See docs/comparison.md.");

  auto* list_cmd = app.add_subcommand("list", "list the models and scenarios, one line each");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "drem: %s\nRun 'drem --help' (or 'drem COMMAND --help') for usage.\n",
                 e.what());
    return exit_usage;
  }

  try {
    if (*estimate) {
      const ModelAdapter* m = find_model(model_name);
      if (m == nullptr) {
        throw UsageError("unknown model '" + model_name + "' (models: " + model_names() + ")");
      }
      if (!config_file.empty()) est.config_file = config_file;
      return run_estimate(*m, est);
    }
    if (*simulate) {
      if (!out_dir.empty()) sim.out_dir = out_dir;
      return run_simulate(sim, scenarios());
    }
    if (*compare) {
      if (!cmp_out_dir.empty()) cmp.out_dir = cmp_out_dir;
      if (!cmp_input.empty()) cmp.input = cmp_input;
      if (!cmp_config.empty()) cmp.config_file = cmp_config;
      return run_compare(cmp, scenarios());
    }
    if (*list_cmd) return list();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "drem: %s\n", e.what());
    return exit_usage;
  } catch (const DataError& e) {
    std::fprintf(stderr, "drem: %s\n", e.what());
    return exit_data;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drem: %s\n", e.what());
    return exit_failure;
  }
  return exit_usage;
}

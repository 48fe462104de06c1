// End-to-end tests of `drem simulate` and `drem list`, with the hidden `selftest` scenario:
// p = 2 estimated by 2 (1 - exp(-t / tau)), so settled_at is the first sample at or after
// tau ln 100; q = -1 estimated by -1.5, which never settles.
#include <gtest/gtest.h>

#include <cmath>

#include "run_drem.hpp"

namespace {

using dremtest::count_of;
using dremtest::read_file;
using dremtest::run_drem;
using dremtest::RunOptions;
using dremtest::TempDir;
namespace fs = std::filesystem;

// The first sample time k / rate at or after tau ln 100, formatted as drem writes it.
double settle_time(double tau, double rate) {
  return std::ceil(tau * std::log(100.0) * rate) / rate;
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

const std::string selftest_summary =
    "{\n"
    "  \"scenario\": \"selftest\",\n"
    "  \"parameters\": {\n"
    "    \"p\": {\"true\": 2, \"estimate\": 1.999909200140475, \"rel_error\": "
    "4.539992976249074e-05, \"settled_at\": 0.461},\n"
    "    \"q\": {\"true\": -1, \"estimate\": -1.5, \"rel_error\": 0.5, \"settled_at\": null}\n"
    "  }\n"
    "}\n";

class CliSimulate : public ::testing::Test {
 protected:
  TempDir dir;
  std::string out() const { return (dir / "out").string(); }
};

TEST_F(CliSimulate, writes_estimates_csv_with_a_header_and_one_row_per_sample) {
  const auto r = run_drem({"simulate", "selftest", "-o", out(), "--set", "rate=100"},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = read_file(dir / "out" / "estimates.csv");
  EXPECT_EQ(csv.rfind("t,p,p_hat,q,q_hat,u\n0,2,0,-1,-1.5,0\n0.01,2,", 0), 0u) << csv.substr(0, 80);
  EXPECT_EQ(count_of(csv, "\n"), 1u + 101u);
}

TEST_F(CliSimulate, summary_json_has_final_values_relative_error_and_settled_at) {
  const auto r = run_drem({"simulate", "selftest", "-o", out()},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(dir / "out" / "summary.json"), selftest_summary);
  EXPECT_DOUBLE_EQ(settle_time(0.1, 1000), 0.461);
}

TEST_F(CliSimulate, settled_at_follows_the_configured_time_constant) {
  const auto r = run_drem({"simulate", "selftest", "-o", out(), "--set", "tau=0.2"},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(dir / "out" / "summary.json");
  EXPECT_NE(json.find("\"settled_at\": 0.922}"), std::string::npos) << json;
  EXPECT_DOUBLE_EQ(settle_time(0.2, 1000), 0.922);
}

TEST_F(CliSimulate, prints_a_table_of_the_parameters) {
  const auto r = run_drem({"simulate", "selftest", "-o", out()},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("selftest: 1001 rows in "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  p            2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.461"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("never"), std::string::npos) << r.out;
}

TEST_F(CliSimulate, writes_the_figure_spec_next_to_the_csv) {
  const auto r = run_drem({"simulate", "selftest", "-o", out()},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string spec = read_file(dir / "out" / "figures.json");
  EXPECT_NE(spec.find("\"csv\": \"estimates.csv\""), std::string::npos) << spec;
  EXPECT_NE(spec.find("\"file\": \"selftest_errors.png\""), std::string::npos) << spec;
  EXPECT_NE(spec.find("\"log_y\": true"), std::string::npos) << spec;
  EXPECT_NE(spec.find("\"minus\": \"p\", \"relative\": true"), std::string::npos) << spec;
}

TEST_F(CliSimulate, makes_the_figures_as_png_with_debian_matplotlib) {
  if (!have_matplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  const auto r = run_drem({"simulate", "selftest", "-o", out()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"selftest_estimates.png", "selftest_errors.png"}) {
    const std::string png = read_file(dir / "out" / f);
    ASSERT_GT(png.size(), 1000u) << f;
    EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n") << f;
  }
}

TEST_F(CliSimulate, a_missing_python_is_reported_once_and_csv_and_json_are_still_written) {
  const auto r = run_drem({"simulate", "selftest", "-o", out()},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(count_of(r.err, "figures not made"), 1u) << r.err;
  EXPECT_EQ(count_of(r.err, "\n"), 1u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/python3"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "estimates.csv"));
  EXPECT_EQ(read_file(dir / "out" / "summary.json"), selftest_summary);
}

TEST_F(CliSimulate,
       a_python_without_matplotlib_is_reported_once_and_csv_and_json_are_still_written) {
  // -S -I: no site packages, so no matplotlib.
  const std::string py = dir.write("python3", "#!/bin/sh\nexec /usr/bin/python3 -S -I \"$@\"\n");
  fs::permissions(py, fs::perms::owner_all);
  const auto r = run_drem({"simulate", "selftest", "-o", out()}, {.env = {{"DREM_PYTHON", py}}});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "drem: figures not made: matplotlib is not available to " + py +
                       " (on Debian: apt-get install python3-matplotlib); estimates.csv and "
                       "summary.json are written\n");
  EXPECT_EQ(read_file(dir / "out" / "summary.json"), selftest_summary);
  EXPECT_FALSE(fs::exists(dir / "out" / "selftest_errors.png"));
}

TEST_F(CliSimulate, default_output_directory_is_out_slash_name) {
  const auto r = run_drem({"simulate", "selftest"},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}, .cwd = dir.path()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(dir / "out" / "selftest" / "summary.json"), selftest_summary);
}

TEST_F(CliSimulate, runs_a_scenario_file_given_by_path_with_set_overrides) {
  const std::string file =
      dir.write("fast.toml", "scenario = \"selftest\"\ndescription = \"a faster p\"\ntau = 0.05\n");
  const auto r = run_drem({"simulate", file, "-o", out(), "--set", "duration=0.5"},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(dir / "out" / "summary.json");
  EXPECT_NE(json.find("\"scenario\": \"fast\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"settled_at\": 0.231}"), std::string::npos) << json;
  EXPECT_EQ(count_of(read_file(dir / "out" / "estimates.csv"), "\n"), 1u + 501u);
}

TEST_F(CliSimulate, finds_a_built_in_name_as_a_toml_file_in_the_scenario_path) {
  dir.write("mine.toml", "scenario = \"selftest\"\ntau = 0.05\n");
  const auto r = run_drem({"simulate", "mine", "-o", out()},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"},
                                   {"DREM_SCENARIO_PATH", dir.path().string()}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_file(dir / "out" / "summary.json").find("\"scenario\": \"mine\""),
            std::string::npos);
}

TEST_F(CliSimulate, unknown_scenario_exits_2) {
  const auto r = run_drem({"simulate", "nosuch", "-o", out()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drem: unknown scenario 'nosuch' (built-in: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliSimulate, missing_scenario_file_exits_2) {
  const auto r = run_drem({"simulate", (dir / "nope.toml").string(), "-o", out()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: cannot read scenario file '" + (dir / "nope.toml").string() +
                       "': no such file\n");
}

TEST_F(CliSimulate, unknown_key_exits_2_before_anything_is_written) {
  const auto r = run_drem({"simulate", "selftest", "-o", out(), "--set", "tua=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: unknown key 'tua' (did you mean 'tau'?)\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST_F(CliSimulate, invalid_value_exits_2_naming_the_key) {
  const auto r = run_drem({"simulate", "selftest", "-o", out(), "--set", "rate=-5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: config key 'rate': must be positive, got -5\n");
}

TEST_F(CliSimulate, a_scenario_file_naming_no_known_simulation_exits_2) {
  const std::string nokey = dir.write("custom.toml", "tau = 1\n");
  const auto r = run_drem({"simulate", nokey, "-o", out()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drem: missing required config key 'scenario' in " + nokey, 0), 0u)
      << r.err;
  const std::string bad = dir.write("bad.toml", "scenario = \"warp-drive\"\n");
  const auto r2 = run_drem({"simulate", bad, "-o", out()});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_EQ(r2.err.rfind("drem: config key 'scenario': unknown simulation 'warp-drive'", 0), 0u)
      << r2.err;
}

TEST_F(CliSimulate, a_failing_simulation_exits_1_and_keeps_the_rows_so_far) {
  const auto r = run_drem({"simulate", "selftest", "-o", out(), "--set", "fail_at=0.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("drem: scenario 'selftest' failed: asked to fail at t = 0.5"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(count_of(read_file(dir / "out" / "estimates.csv"), "\n"), 1u + 500u);
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

TEST_F(CliSimulate, help_lists_the_scenario_keys_with_defaults) {
  const auto r = run_drem({"simulate", "selftest", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("tau"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.1"), std::string::npos) << r.out;
}

// ---- drem list ------------------------------------------------------------------------------

TEST(CliList, prints_one_line_per_model_and_scenario_and_hides_the_test_adapters) {
  TempDir dir;
  dir.write("mine.toml", "scenario = \"selftest\"\ndescription = \"my own run\"\n");
  const auto r = run_drem({"list"}, {.env = {{"DREM_SCENARIO_PATH", dir.path().string()}}});
  EXPECT_EQ(r.exit_code, 0);
  std::size_t start = 0;
  while (start < r.out.size()) {
    const auto end = r.out.find('\n', start);
    const std::string line = r.out.substr(start, end - start);
    EXPECT_TRUE(line.rfind("model ", 0) == 0 || line.rfind("scenario ", 0) == 0) << line;
    EXPECT_EQ(line.find("echo"), std::string::npos) << line;
    EXPECT_EQ(line.find("selftest"), std::string::npos) << line;
    start = end + 1;
  }
  EXPECT_NE(r.out.find("scenario  mine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("my own run\n"), std::string::npos) << r.out;
}

}  // namespace

// `drem compare SCENARIO` end to end on shortened scenarios: a complete table (every method x
// parameter, finite numbers), the tuning log over the documented grids, the error curves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "drem/sim/axis.hpp"
#include "drem/sim/nomoto.hpp"
#include "run_drem.hpp"

namespace {

using dremtest::read_file;
using dremtest::run_drem;
using dremtest::TempDir;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

bool finite_number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
}

using Rows = std::vector<std::vector<std::string>>;

// Runs drem compare and checks comparison.csv: one row per method and parameter, in order;
// returns its rows.
Rows expect_complete_table(const std::vector<std::string>& args,
                           const std::vector<std::string>& parameters,
                           const std::vector<std::string>& methods = {"drem", "rls", "kalman",
                                                                      "gradient"}) {
  TempDir dir;
  std::vector<std::string> full = {"compare"};
  full.insert(full.end(), args.begin(), args.end());
  full.insert(full.end(), {"-o", dir.path().string()});
  const auto r = run_drem(full);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto rows = csv_rows(read_file(dir / "comparison.csv"));
  if (rows.empty()) {
    ADD_FAILURE() << "no comparison.csv";
    return rows;
  }
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"method", "parameter", "final_rel_error", "settled_at",
                                      "max_error_after_settling", "ns_per_update", "setting",
                                      "mean_error_last_fifth"}));
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& f = rows[i];
    if (f.size() != 8u) {
      ADD_FAILURE() << "row " << i << " has " << f.size() << " fields";
      return rows;
    }
    seen.insert({f[0], f[1]});
    EXPECT_TRUE(finite_number(f[2])) << f[0] << " " << f[1] << ": final_rel_error " << f[2];
    EXPECT_TRUE(finite_number(f[5]) && std::stod(f[5]) > 0) << f[0] << ": ns " << f[5];
    // Never settled: both settling columns empty; settled: both finite, the error within 1 %.
    if (f[3].empty()) {
      EXPECT_TRUE(f[4].empty());
    } else {
      EXPECT_TRUE(finite_number(f[3]) && finite_number(f[4])) << f[3] << " " << f[4];
      EXPECT_LE(std::stod(f[4]), 0.01);
    }
    EXPECT_FALSE(f[6].empty());
    EXPECT_TRUE(finite_number(f[7])) << f[0] << " " << f[1] << ": mean_error_last_fifth " << f[7];
  }
  std::size_t expected = 0;
  for (const auto& m : methods) {
    for (const auto& p : parameters) {
      EXPECT_TRUE(seen.count({m, p})) << "missing " << m << " " << p;
      ++expected;
    }
  }
  EXPECT_EQ(rows.size(), expected + 1);
  // Every grid point of the three knobs was tried (stage by stage), with a finite score.
  const auto tuning = csv_rows(read_file(dir / "tuning.csv"));
  std::map<std::string, int> per_method;
  for (std::size_t i = 1; i < tuning.size(); ++i) {
    ++per_method[tuning[i][0]];
    EXPECT_TRUE(finite_number(tuning[i][4])) << tuning[i][0] << " " << tuning[i][3];
  }
  EXPECT_GT(per_method["rls"], 0);
  EXPECT_GT(per_method["kalman"], 0);
  EXPECT_GT(per_method["gradient"], 0);
  // The error curves: t and one column per method and parameter.
  const auto errors = csv_rows(read_file(dir / "errors.csv"));
  EXPECT_GT(errors.size(), 2u);
  if (!errors.empty()) {
    EXPECT_EQ(errors[0].size(), 1 + expected);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "figures.json"));
  return rows;
}

TEST(CompareCommand, nomoto_writes_every_method_and_parameter) {
  expect_complete_table({"nomoto", "--set", "duration=2"}, {"a", "a_d1", "b", "b_d1"});
}

TEST(CompareCommand, noisy_chirp_writes_every_method_and_parameter) {
  expect_complete_table({"chirp", "--set", "signal.t_end=2.5", "--set", "signal.rate=2000", "--set",
                         "noise.sd=0.015"},
                        {"A", "omega0", "phi"});
}

TEST(CompareCommand, pmsm_writes_both_stages_parameters) {
  expect_complete_table({"pmsm", "--set", "duration=0.5", "--set", "rate=20000"},
                        {"R", "L", "lambda_m", "j", "f", "tau_L"});
}

// The salient scenario: stage 1's four unknowns (its ridge row in every method's regression).
TEST(CompareCommand, pmsm_salient_writes_Ld_and_Lq) {
  const Rows rows = expect_complete_table({"pmsm-salient", "--set", "duration=0.8"},
                                          {"R", "Ld", "Lq", "lambda_m", "j", "f", "tau_L"});
  for (const auto& f : rows) {
    if (f[0] == "drem") {
      EXPECT_LT(std::stod(f[2]), 1e-3) << f[1];  // measured: 2.0e-4 at most
    }
  }
}

// The axis scenario: the mechanical model's record (as `drem compare mechanical --input` builds
// it) with the inverse-model least squares; with an encoder and torque noise the baselines are
// tuned on the exact twin.
TEST(CompareCommand, axis_writes_every_method_and_parameter_with_the_inverse_model) {
  for (const char* noise : {"noise.torque=0", "noise.torque=0.01"}) {
    const Rows rows = expect_complete_table(
        {"axis", "--set", "duration=6", "--set", "sensor.counts=65536", "--set", noise},
        {"j", "f", "f_c", "tau_L"}, {"drem", "rls", "kalman", "gradient", "idim_ls"});
    for (const auto& f : rows) {
      if (f[0] == "rls") {
        EXPECT_NE(f[6].find("(tuned noise-free)"), std::string::npos) << f[6];
      }
      if (f[0] == "drem" || f[0] == "idim_ls") {
        EXPECT_LT(std::stod(f[2]), 0.05) << noise << " " << f[0] << " " << f[1];
      }
    }
  }
}

TEST(CompareCommand, on_exact_nomoto_data_the_kalman_filter_with_the_generator_settles) {
  TempDir dir;
  const auto r = run_drem({"compare", "nomoto", "--set", "duration=3", "-o", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const auto& f : csv_rows(read_file(dir / "comparison.csv"))) {
    if (f[0] == "kalman" || f[0] == "drem") {
      EXPECT_FALSE(f[3].empty()) << f[0] << " " << f[1] << " never settled";
    }
  }
}

// y = 1.5 sin(2.1 t^3) sampled at 5 kHz from t = 1 to 3.5 s, with the truth columns.
std::string chirp_csv(bool with_phi_truth) {
  std::string s =
      std::string("t,y,true_A,true_omega0") + (with_phi_truth ? ",true_phi" : "") + "\n";
  for (int k = 0; k <= 12500; ++k) {
    const double t = 1 + k / 5000.0;
    s += std::to_string(t) + "," + std::to_string(1.5 * std::sin(2.1 * t * t * t)) + ",1.5,2.1" +
         (with_phi_truth ? ",0" : "") + "\n";
  }
  return s;
}

TEST(CompareCommand, a_model_on_a_users_data_with_truth_columns_writes_the_table) {
  TempDir data;
  const std::string input = data.write("chirp.csv", chirp_csv(true));
  expect_complete_table({"chirp", "--input", input, "--set", "signal.n=3"}, {"A", "omega0", "phi"});
}

// A drive train with Coulomb friction (sim/axis.hpp) that reverses without sticking, logged at
// 1 kHz with the truth: drem and the inverse-model least squares both within 1 %.
TEST(CompareCommand, mechanical_on_a_logged_axis_adds_the_inverse_model_least_squares) {
  const dremlib::sim::AxisParameters p;
  const auto rec = dremlib::sim::simulate_axis(p, dremlib::sim::reversing_torque, 1e3, 12.0);
  std::string csv = "t,angle,torque,true_j,true_f,true_f_c,true_tau_L\n";
  char buf[200];
  for (const auto& s : rec) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%g,%g,%g,%g\n", s.t, s.theta, s.torque, p.j,
                  p.f_pos, p.f_c, p.tau_L);
    csv += buf;
  }
  TempDir data;
  const std::string input = data.write("axis.csv", csv);
  const Rows rows = expect_complete_table(
      {"mechanical", "--input", input, "--set", "friction=\"coulomb\"", "--set",
       "columns.theta=\"angle\"", "--set", "preset=\"default\""},
      {"j", "f", "f_c", "tau_L"}, {"drem", "rls", "kalman", "gradient", "idim_ls"});
  int checked = 0;
  for (const auto& f : rows) {
    if (f[0] != "drem" && f[0] != "idim_ls") continue;
    EXPECT_LT(std::stod(f[2]), 0.01) << f[0] << " " << f[1];
    ++checked;
    if (f[0] == "idim_ls") {
      EXPECT_NE(f[6].find("cut-off"), std::string::npos) << f[6];
    }
  }
  EXPECT_EQ(checked, 8);
}

// The paper's ship (the nomoto scenario's plant, 3 s, noise-free) logged with its truth, and the
// timevarying model configured on the log as the scenario configures it: the same record, so
// every method's figures equal the scenario's (only the timings and the tuning note differ).
TEST(CompareCommand, timevarying_on_a_users_log_matches_the_scenario_it_was_logged_from) {
  dremlib::sim::NomotoRun run;
  run.duration = 3.0;
  dremlib::sim::NomotoSimulator sim(run);
  std::string csv = "t,r,rudder,true_a,true_a_d1,true_b,true_b_d1\n";
  char buf[300];
  while (!sim.done()) {
    const auto s = sim.next();
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.t, s.y_measured,
                  s.u, s.a[0], s.a[1], s.b[0], s.b[1]);
    csv += buf;
  }
  TempDir data;
  const std::string input = data.write("ship.csv", csv);
  const std::string config = data.write("ship.toml", R"toml(
[model]
output = "r"
[[parameter]]
name = "a"
regressor = "r*abs(r)"
degree = 1
[[parameter]]
name = "b"
regressor = "rudder"
degree = 1
[estimator]
preset = "paper"
)toml");
  const std::vector<std::string> params = {"a", "a_d1", "b", "b_d1"};
  const Rows logged =
      expect_complete_table({"timevarying", "--input", input, "-c", config}, params);
  const Rows scenario = expect_complete_table({"nomoto", "--set", "duration=3"}, params);
  ASSERT_EQ(logged.size(), scenario.size());
  for (std::size_t i = 1; i < logged.size(); ++i) {
    for (std::size_t c : {0u, 1u, 2u, 3u, 4u, 7u}) {
      EXPECT_EQ(logged[i][c], scenario[i][c])
          << logged[i][0] << " " << logged[i][1] << " column " << scenario[0][c];
    }
    if (logged[i][0] == "drem") {
      EXPECT_LT(std::stod(logged[i][2]), 1e-6) << logged[i][1];
    }
  }
}

// A regressor that is not finite on a row is a data error naming the file and line.
TEST(CompareCommand, timevarying_regressor_not_finite_is_a_data_error_naming_the_line) {
  TempDir data;
  std::string csv = "t,y,u,true_a\n";
  for (int k = 0; k < 50; ++k) {
    csv += std::to_string(k * 0.01) + ",1," + (k == 20 ? "-1" : "1") + ",0\n";
  }
  const std::string input = data.write("log.csv", csv);
  const std::string config = data.write("m.toml", R"toml(
[[parameter]]
name = "a"
regressor = "sqrt(u)"
degree = 0
)toml");
  const auto r = run_drem(
      {"compare", "timevarying", "--input", input, "-c", config, "-o", (data / "out").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("log.csv:22:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("regressor of parameter 'a'"), std::string::npos) << r.err;
}

TEST(CompareCommand, a_missing_truth_column_is_a_data_error_naming_it) {
  TempDir data;
  const std::string input = data.write("chirp.csv", chirp_csv(false));
  const auto r = run_drem(
      {"compare", "chirp", "--input", input, "--set", "signal.n=3", "-o", (data / "out").string()});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("missing column 'true_phi'"), std::string::npos) << r.err;
}

TEST(CompareCommand, a_model_without_its_required_key_is_a_config_error) {
  TempDir data;
  const std::string input = data.write("chirp.csv", chirp_csv(true));
  const auto r = run_drem({"compare", "chirp", "--input", input, "-o", (data / "out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("signal.n"), std::string::npos) << r.err;
}

TEST(CompareCommand, an_unknown_scenario_is_a_usage_error) {
  const auto r = run_drem({"compare", "no_such_scenario"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown scenario"), std::string::npos) << r.err;
}

TEST(CompareCommand, a_bad_override_is_a_config_error_before_anything_runs) {
  TempDir dir;
  const auto r = run_drem({"compare", "nomoto", "--set", "rate=-1", "-o", dir.path().string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rate"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "comparison.csv"));
}

}  // namespace

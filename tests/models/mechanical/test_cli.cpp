// End to end: `drem estimate mechanical` with friction = coulomb / asymmetric on a simulated axis
// (sim/axis.hpp): the columns of the column rule, the library's numbers, and the warning for
// parameters a one-way record does not determine. Then the model's scenario, `drem simulate axis`:
// the columns of estimates.csv, the truth columns against the keys, the samples against the
// simulator and its torque profiles, the encoder's quantisation and the torque noise as
// configured, and the record read back by `drem compare mechanical --input`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "drem/models/mechanical/mechanical.hpp"
#include "drem/sim/axis.hpp"
#include "run_drem.hpp"

namespace mechanical_cli_test {

using dremtest::run_drem;
using dremtest::RunOptions;

constexpr double kPi = std::numbers::pi;

std::string axis_log(double (*torque)(double), double t_end) {
  const auto rec = dremlib::sim::simulate_axis({}, torque, 1e3, t_end);
  std::string s = "t,theta,torque\n";
  char buf[128];
  for (const auto& r : rec) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", r.t, r.theta, r.torque);
    s += buf;
  }
  return s;
}

double one_way(double t) {
  return 0.05 + 0.03 * std::sin(2 * kPi * 1.3 * t);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  std::istringstream in(line);
  for (std::string c; std::getline(in, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
  return v;
}

TEST(MechanicalCli, coulomb_columns_and_the_library_numbers) {
  const std::string log = axis_log(dremlib::sim::reversing_torque, 10.0);
  const auto r = run_drem({"estimate", "mechanical", "--input", "-", "--set", "preset=\"default\"",
                           "--set", "friction=\"coulomb\""},
                          RunOptions{.stdin_data = log});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = lines(r.out);
  ASSERT_GT(out.size(), 10000u);
  EXPECT_EQ(out[0],
            "t,j,f,f_c,tau_L,w,converged,refined,j_sd,f_sd,f_c_sd,tau_L_sd,noise_sd,fit,"
            "j_identified,f_identified,f_c_identified,tau_L_identified");
  // The library on the same samples.
  dremlib::mechanical::Config<double> cfg;
  cfg.friction = dremlib::mechanical::Friction::coulomb;
  dremlib::mechanical::Estimator<double> est(cfg);
  const auto in = lines(log);
  for (std::size_t i = 1; i < in.size(); ++i) {
    const auto v = numbers(in[i]);
    est.update({v[0], v[1], v[2]});
  }
  const auto last = numbers(out.back());
  const auto& e = est.estimate();
  EXPECT_NEAR(last[1], e.j, 1e-12 * std::abs(e.j));
  EXPECT_NEAR(last[3], e.f_c, 1e-12 * std::abs(e.f_c));
  EXPECT_NEAR(last[1] / 2e-4, 1.0, 0.01);
  EXPECT_NEAR(last[3] / 0.02, 1.0, 0.01);
  for (int k = 14; k < 18; ++k) EXPECT_EQ(last[std::size_t(k)], 1.0) << k;
  // The error bars are the library's, and finite once the estimate has been certified.
  const auto bars = est.error_bars();
  EXPECT_NEAR(last[8], bars.j, 1e-12 * bars.j);
  EXPECT_NEAR(last[11], bars.tau_L, 1e-12 * bars.tau_L);
  EXPECT_NEAR(last[12], bars.noise_sd, 1e-12 * bars.noise_sd);
  EXPECT_GT(last[8], 0.0);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(MechanicalCli, asymmetric_columns) {
  const auto r =
      run_drem({"estimate", "mechanical", "--input", "-", "--set", "friction=\"asymmetric\""},
               RunOptions{.stdin_data = axis_log(dremlib::sim::reversing_torque, 2.0)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out)[0],
            "t,j,f_pos,f_neg,f_c,tau_L,w,converged,refined,j_sd,f_pos_sd,f_neg_sd,f_c_sd,"
            "tau_L_sd,noise_sd,fit,j_identified,f_pos_identified,f_neg_identified,"
            "f_c_identified,tau_L_identified");
}

TEST(MechanicalCli, viscous_columns_have_no_identified_flags) {
  const auto r = run_drem({"estimate", "mechanical", "--input", "-"},
                          RunOptions{.stdin_data = axis_log(dremlib::sim::reversing_torque, 1.0)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out)[0], "t,j,f,tau_L,w,converged,refined,j_sd,f_sd,tau_L_sd,noise_sd,fit");
}

TEST(MechanicalCli, one_way_record_warns_that_f_c_and_tau_L_are_not_determined) {
  const auto r = run_drem({"estimate", "mechanical", "--input", "-", "--set", "preset=\"default\"",
                           "--set", "friction=\"coulomb\""},
                          RunOptions{.stdin_data = axis_log(one_way, 10.0)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the data do not determine f_c, tau_L: the axis moved one way only"),
            std::string::npos)
      << r.err;
  const auto last = numbers(lines(r.out).back());
  EXPECT_EQ(last[16], 0.0);  // f_c_identified
  EXPECT_EQ(last[17], 0.0);  // tau_L_identified
  EXPECT_EQ(last[14], 1.0);  // j_identified
  // A parameter the data do not determine has no error bar (the ridge that holds f_c at its
  // prior is not information about it); j and f have theirs.
  EXPECT_TRUE(std::isnan(last[10])) << "f_c_sd";
  EXPECT_TRUE(std::isnan(last[11])) << "tau_L_sd";
  EXPECT_GT(last[8], 0.0) << "j_sd";
  EXPECT_GT(last[9], 0.0) << "f_sd";
}

// The viscous model on an axis with Coulomb friction: converged, f 47 % high, and a warning that
// the model does not explain the data; the coulomb model on the same record fits (above).
TEST(MechanicalCli, viscous_model_on_a_coulomb_axis_warns_that_it_does_not_fit) {
  const auto r = run_drem({"estimate", "mechanical", "--input", "-", "--set", "preset=\"default\""},
                          RunOptions{.stdin_data = axis_log(dremlib::sim::reversing_torque, 10.0)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: the model does not explain the data"), std::string::npos) << r.err;
  const auto last = numbers(lines(r.out).back());
  EXPECT_EQ(last[5], 1.0);                             // converged
  EXPECT_GT(last[11], dremlib::mechanical::poor_fit);  // fit
}

// examples/mechanical/linear_axis.toml on a position in mm (steps beyond pi) and a force in N.
TEST(MechanicalCli, linear_axis_example_config) {
  const char* src = std::getenv("DREM_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  const auto rec = dremlib::sim::simulate_axis({}, dremlib::sim::reversing_torque, 1e3, 10.0);
  std::string log = "t,x_mm,force_N\n";
  char buf[128];
  for (const auto& r : rec) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", r.t, 100.0 * r.theta, r.torque);
    log += buf;
  }
  const auto r = run_drem({"estimate", "mechanical", "--input", "-", "--set", "preset=\"default\"",
                           "--config", std::string(src) + "/examples/mechanical/linear_axis.toml"},
                          RunOptions{.stdin_data = log});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto last = numbers(lines(r.out).back());
  EXPECT_NEAR(last[1] / 2e-6, 1.0, 0.01);  // j / 100
  EXPECT_NEAR(last[3] / 0.02, 1.0, 0.01);  // f_c
}

TEST(MechanicalCli, unknown_friction_model_is_a_config_error) {
  const auto r =
      run_drem({"estimate", "mechanical", "--input", "-", "--set", "friction=\"stribeck\""},
               RunOptions{.stdin_data = "t,theta,torque\n0,0,0\n"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("friction"), std::string::npos) << r.err;
}

}  // namespace mechanical_cli_test

namespace axis_scenario_test {

using dremtest::read_file;
using dremtest::run_drem;
using dremtest::RunOptions;
using dremtest::TempDir;

// A CSV of numbers: its header and its rows.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  std::vector<double> values(const std::string& name) const {
    const std::size_t c = column(name);
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(c < r.size() ? r[c] : NAN);
    return v;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}

Table read_table(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const auto& f : split(line)) row.push_back(std::strtod(f.c_str(), nullptr));
    t.rows.push_back(row);
  }
  return t;
}

const RunOptions no_figures{.env = {{"DREM_PYTHON", "/nonexistent/python3"}}};

// Runs drem simulate axis with the overrides into dir/out; returns estimates.csv.
Table simulate(const TempDir& dir, std::vector<std::string> sets) {
  std::vector<std::string> args = {"simulate", "axis", "-o", (dir / "out").string()};
  for (auto& s : sets) args.insert(args.end(), {"--set", std::move(s)});
  const auto r = run_drem(args, no_figures);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_table(read_file(dir / "out" / "estimates.csv"));
}

TEST(MechanicalScenario, writes_the_samples_the_truth_and_the_estimates) {
  TempDir dir;
  const Table t = simulate(dir, {"duration=2"});
  EXPECT_EQ(t.header, (std::vector<std::string>{"t",
                                                "theta",
                                                "torque",
                                                "omega",
                                                "true_j",
                                                "true_f",
                                                "true_f_c",
                                                "true_tau_L",
                                                "j",
                                                "f",
                                                "f_c",
                                                "tau_L",
                                                "w",
                                                "converged",
                                                "refined",
                                                "j_sd",
                                                "f_sd",
                                                "f_c_sd",
                                                "tau_L_sd",
                                                "noise_sd",
                                                "fit",
                                                "j_identified",
                                                "f_identified",
                                                "f_c_identified",
                                                "tau_L_identified"}));
  ASSERT_EQ(t.rows.size(), 2001u);
  EXPECT_EQ(t.rows.back()[0], 2.0);
  const std::string json = read_file(dir / "out" / "summary.json");
  for (const char* p : {"\"j\"", "\"f\"", "\"f_c\"", "\"tau_L\""}) {
    EXPECT_NE(json.find(p), std::string::npos) << p << " in " << json;
  }
}

TEST(MechanicalScenario, the_truth_columns_are_the_keys) {
  const std::vector<std::string> axis = {"axis.j=3e-4",   "axis.f_pos=2e-3", "axis.f_neg=1e-3",
                                         "axis.f_c=0.03", "axis.f_s=0.04",   "axis.tau_L=-0.005",
                                         "duration=1"};
  {
    TempDir dir;
    auto sets = axis;
    sets.push_back("estimator.friction=\"asymmetric\"");
    const Table t = simulate(dir, sets);
    const std::map<std::string, double> truth = {{"true_j", 3e-4},
                                                 {"true_f_pos", 2e-3},
                                                 {"true_f_neg", 1e-3},
                                                 {"true_f_c", 0.03},
                                                 {"true_tau_L", -0.005}};
    for (const auto& [column, value] : truth) {
      for (double v : t.values(column)) ASSERT_EQ(v, value) << column;
    }
    EXPECT_EQ(std::count(t.header.begin(), t.header.end(), "true_f"), 0);
  }
  {
    // One viscous coefficient: the mean of the two directions'.
    TempDir dir;
    const Table t = simulate(dir, axis);
    for (double v : t.values("true_f")) ASSERT_DOUBLE_EQ(v, 1.5e-3);
    for (double v : t.values("true_f_c")) ASSERT_EQ(v, 0.03);
  }
  {
    TempDir dir;
    auto sets = axis;
    sets.push_back("estimator.friction=\"viscous\"");
    const Table t = simulate(dir, sets);
    EXPECT_EQ(std::count(t.header.begin(), t.header.end(), "true_f_c"), 0);
    for (double v : t.values("true_tau_L")) ASSERT_EQ(v, -0.005);
  }
}

// The exact samples are the simulator's on the library's torque profile, sample for sample.
TEST(MechanicalScenario, the_samples_are_the_simulators_on_the_chosen_profile) {
  for (const bool sticking : {false, true}) {
    TempDir dir;
    const Table t =
        simulate(dir, {"duration=3", sticking ? "profile=\"sticking\"" : "profile=\"reversing\""});
    const auto torque = sticking ? dremlib::sim::sticking_torque : dremlib::sim::reversing_torque;
    const auto rec = dremlib::sim::simulate_axis({}, torque, 1e3, 3.0);
    ASSERT_EQ(t.rows.size(), rec.size());
    const auto theta = t.values("theta"), tq = t.values("torque"), omega = t.values("omega");
    int stuck = 0;
    for (std::size_t k = 0; k < rec.size(); ++k) {
      ASSERT_EQ(theta[k], rec[k].theta) << k;
      ASSERT_EQ(omega[k], rec[k].omega) << k;
      ASSERT_EQ(tq[k], torque(rec[k].t)) << k;
      if (k > 0 && omega[k] == 0) ++stuck;
    }
    // Only the sticking profile holds the axis at rest.
    if (sticking) {
      EXPECT_GT(stuck, 10);
    } else {
      EXPECT_EQ(stuck, 0);
    }
  }
}

TEST(MechanicalScenario, the_encoder_reads_whole_counts_below_the_true_angle) {
  TempDir dir;
  const Table t = simulate(dir, {"duration=3", "sensor.counts=4096"});
  const auto rec = dremlib::sim::simulate_axis({}, dremlib::sim::reversing_torque, 1e3, 3.0);
  const double q = 2 * std::numbers::pi / 4096;
  const auto theta = t.values("theta");
  ASSERT_EQ(theta.size(), rec.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const double counts = theta[k] / q;
    ASSERT_NEAR(counts, std::round(counts), 1e-9) << k;
    ASSERT_LE(theta[k], rec[k].theta + 1e-15) << k;
    ASSERT_GT(theta[k], rec[k].theta - q) << k;
    if (theta[k] != rec[k].theta) ++differ;
  }
  EXPECT_GT(differ, rec.size() / 2);
}

// n = torque / T - 1 has the configured standard deviation; uniform noise stays within
// sqrt(3) sd, Gaussian noise does not.
TEST(MechanicalScenario, the_torque_noise_has_the_configured_deviation_and_distribution) {
  for (const char* dist : {"uniform", "gaussian"}) {
    TempDir dir;
    const Table t = simulate(dir, {"duration=10", "noise.torque=0.01",
                                   std::string("noise.distribution=\"") + dist + "\""});
    double sum = 0, sum2 = 0, largest = 0;
    const auto time = t.values("t"), tq = t.values("torque");
    for (std::size_t k = 0; k < tq.size(); ++k) {
      const double n = tq[k] / dremlib::sim::reversing_torque(time[k]) - 1;
      sum += n;
      sum2 += n * n;
      largest = std::max(largest, std::abs(n));
    }
    const double count = double(tq.size());
    const double sd = std::sqrt(sum2 / count - (sum / count) * (sum / count));
    EXPECT_NEAR(sd, 0.01, 0.0005) << dist;      // 10001 samples: sd's own sd ~ 0.7 %
    EXPECT_NEAR(sum / count, 0, 3e-4) << dist;  // 3 standard errors of the mean
    if (std::string(dist) == "uniform") {
      EXPECT_LT(largest, std::sqrt(3.0) * 0.01) << dist;
      EXPECT_GT(largest, 0.99 * std::sqrt(3.0) * 0.01) << dist;
    } else {
      EXPECT_GT(largest, 3 * 0.01) << dist;
    }
  }
}

TEST(MechanicalScenario, an_invalid_axis_is_a_config_error_naming_the_key) {
  TempDir dir;
  const auto r = run_drem(
      {"simulate", "axis", "-o", (dir / "out").string(), "--set", "axis.f_s=0.01"}, no_figures);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'axis.f_s'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "estimates.csv"));
}

// The record as `drem compare mechanical --input` reads it: DREM on it ends with the errors of
// the scenario's own summary (the same estimator on the same samples), and the inverse-model
// least squares runs beside it.
TEST(MechanicalScenario, drem_compare_mechanical_reads_the_record_as_it_is) {
  TempDir dir;
  simulate(dir, {"duration=6", "sensor.counts=65536", "noise.torque=0.01"});
  const auto r =
      run_drem({"compare", "mechanical", "--input", (dir / "out" / "estimates.csv").string(),
                "--set", "friction=\"coulomb\"", "-o", (dir / "compare").string()},
               no_figures);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = read_file(dir / "out" / "summary.json");
  std::istringstream in(read_file(dir / "compare" / "comparison.csv"));
  std::string line;
  int drem = 0, idim = 0;
  while (std::getline(in, line)) {
    const auto f = split(line);
    if (f[0] == "idim_ls") {
      ++idim;
      EXPECT_LT(std::stod(f[2]), 0.05) << line;
    }
    if (f[0] != "drem") continue;
    ++drem;
    const std::string key = "\"" + f[1] + "\": {\"true\": ";
    const auto at = json.find(key);
    ASSERT_NE(at, std::string::npos) << f[1];
    const auto rel = json.find("\"rel_error\": ", at);
    EXPECT_DOUBLE_EQ(std::stod(f[2]), std::stod(json.substr(rel + 13))) << f[1];
  }
  EXPECT_EQ(drem, 4);
  EXPECT_EQ(idim, 4);
}

}  // namespace axis_scenario_test

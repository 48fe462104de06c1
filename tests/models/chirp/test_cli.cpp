// End to end: `drem estimate chirp` and `drem simulate chirp` on the built command (the adapter
// src/cli/models/chirp.cpp, the scenario src/cli/scenarios/chirp.cpp, scenarios/chirp.toml).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "drem/models/chirp/cramer_rao.hpp"
#include "run_drem.hpp"

namespace {

using dremtest::run_drem;
using dremtest::TempDir;

// The paper's example from t_start to t_end at 10 kHz as CSV text (%.17g: exact doubles).
std::string paper_csv(double t_start, double t_end) {
  std::string text = "t,y\n";
  char buf[96];
  const long n = std::lround((t_end - t_start) * 1e4);
  for (long k = 0; k <= n; ++k) {
    const double t = t_start + k * 1e-4;
    std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", t, 1.5 * std::sin(2.1 * t * t * t));
    text += buf;
  }
  return text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> out;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) {
    out.push_back(std::strtod(field.c_str(), nullptr));  // stod throws on denormals (w)
  }
  return out;
}

class CliChirp : public ::testing::Test {
 protected:
  dremtest::RunResult estimate(const std::string& csv, std::vector<std::string> extra) {
    const std::string in = dir.write("data.csv", csv);
    std::vector<std::string> args{"estimate", "chirp", "--input", in};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_drem(args);
  }
  TempDir dir;
};

TEST_F(CliChirp, estimates_the_paper_example_from_a_csv) {
  const auto r = estimate(paper_csv(1.0, 6.0), {"--set", "signal.n=3", "--every", "10000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 7u) << r.out;  // header, t = 1, 2, ..., 6
  EXPECT_EQ(lines[0],
            "t,A,omega0,phi,theta1,theta2,theta3,delta,settled,w,anchor,refined,A_sd,omega0_sd,"
            "phi_sd,noise_sd");
  const auto first = numbers_of(lines[1]);
  EXPECT_EQ(first[0], 1.0);
  EXPECT_EQ(first[10], 1.0);  // anchor = t0 = the first t
  EXPECT_EQ(first[8], 0.0);   // not settled
  const auto last = numbers_of(lines.back());
  EXPECT_EQ(last[0], 6.0);
  EXPECT_NEAR(last[1], 1.5, 1.5e-10);
  EXPECT_NEAR(last[2], 2.1, 2.1e-12);
  EXPECT_NEAR(std::remainder(last[3], 2 * std::numbers::pi), 0.0, 1e-9);
  EXPECT_EQ(last[8], 1.0);  // settled
  EXPECT_NEAR(last[6], 2.1 * 2.1, 1e-10);
}

// estimator.refine = "rls" (the defaults' too): the last row refined, A, omega0 and phi the
// refinement's (exact without noise, beyond the finite-time estimate's 1.5e-10), the sd columns
// finite; NaN with the paper preset, which does not refine.
TEST_F(CliChirp, refine_rls_fills_the_refined_and_sd_columns) {
  const std::string csv = paper_csv(1.0, 6.0);
  const auto r = estimate(
      csv, {"--set", "signal.n=3", "--set", "estimator.refine=\"rls\"", "--every", "10000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto last = numbers_of(lines_of(r.out).back());
  ASSERT_EQ(last.size(), 16u);
  EXPECT_EQ(last[11], 1.0);  // refined
  EXPECT_NEAR(last[1], 1.5, 1.5e-12);
  EXPECT_NEAR(last[2], 2.1, 2.1e-12);
  for (int i = 12; i < 16; ++i) EXPECT_TRUE(std::isfinite(last[static_cast<std::size_t>(i)])) << i;
  const auto plain = estimate(
      csv, {"--set", "signal.n=3", "--set", "estimator.preset=\"paper\"", "--every", "10000"});
  const auto p = numbers_of(lines_of(plain.out).back());
  EXPECT_EQ(p[11], 0.0);
  EXPECT_TRUE(std::isnan(p[12]));
  const auto bad = estimate(csv, {"--set", "signal.n=3", "--set", "estimator.refine=\"kalman\""});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("estimator.refine"), std::string::npos) << bad.err;
  // An unknown preset is a configuration error naming the key and the values it takes.
  const auto preset = estimate(csv, {"--set", "signal.n=3", "--set", "estimator.preset=\"fast\""});
  EXPECT_EQ(preset.exit_code, 2);
  EXPECT_NE(preset.err.find("estimator.preset"), std::string::npos) << preset.err;
  EXPECT_NE(preset.err.find("expected \"default\" or \"paper\", got \"fast\""), std::string::npos)
      << preset.err;
  EXPECT_TRUE(preset.out.empty()) << "no row before the configuration is checked";
}

TEST_F(CliChirp, config_file_with_gains_per_element_and_without_decorrelation) {
  const std::string cfg = dir.write("chirp.toml",
                                    "[signal]\nn = 3.0\nt0 = 1.0\n[estimator]\n"
                                    "gamma = [3.5, 3.0, 4.0]\ndecorrelate = false\n");
  const auto r = estimate(paper_csv(1.0, 5.0), {"--config", cfg, "--every", "40000"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto last = numbers_of(lines_of(r.out).back());
  EXPECT_NEAR(last[1], 1.5, 1e-6);
  EXPECT_NEAR(last[2], 2.1, 1e-6);
}

TEST_F(CliChirp, a_row_before_signal_t0_is_a_data_error_or_skipped) {
  const auto r =
      estimate(paper_csv(1.0, 1.01), {"--set", "signal.n=3", "--set", "signal.t0=1.005"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("data.csv:2: t = 1 is before signal.t0 = 1.005"), std::string::npos)
      << r.err;
  const auto s = estimate(paper_csv(1.0, 1.01),
                          {"--set", "signal.n=3", "--set", "signal.t0=1.005", "--skip-bad-rows"});
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(lines_of(s.out).size(), 1u + 51u);  // t = 1.005 ... 1.01
}

TEST_F(CliChirp, bad_config_is_reported_by_key_before_any_data) {
  struct Case {
    std::vector<std::string> sets;
    std::string message;
  };
  const Case cases[] = {
      {{}, "missing required config key 'signal.n'"},
      {{"signal.n=1"}, "config key 'signal.n': must be finite and > 1"},
      {{"signal.n=3", "signal.t0=0"}, "config key 'signal.t0': must be finite and > 0"},
      {{"signal.n=3", "estimator.a=-1"}, "config key 'estimator.a': must be finite and > 0"},
      {{"signal.n=3", "estimator.gamma=[1,2]"},
       "config key 'estimator.gamma': needs one number or three, got 2 numbers"},
      {{"signal.n=3", "estimator.gamma=[1,2,3]"},
       "config key 'estimator.decorrelate': needs equal"},
      {{"signal.n=3", "estimator.prior=[0,0]"}, "config key 'estimator.prior': needs three"},
      {{"signal.n=3", "estimator.nodes=9"}, "config key 'estimator.nodes': must be in 2..8"},
      {{"signal.n=3", "estimator.clock=s"}, "config key 'estimator.clock': must be \"t\" or"},
      {{"signal.n=3", "estimator.gama=1"},
       "unknown key 'estimator.gama' (did you mean 'estimator.gamma'?)"},
      {{"signal.n=\"three\""}, "config key 'signal.n': expected a number"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args;
    for (const auto& s : c.sets) args.insert(args.end(), {"--set", s});
    const auto r = estimate("t,y\n1,0\nbad row\n", args);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "") << c.message;
  }
}

TEST_F(CliChirp, the_deprecated_key_theta0_is_read_as_prior_with_a_warning) {
  const std::string csv = paper_csv(1.0, 1.5);
  const auto by_new = estimate(csv, {"--set", "signal.n=3", "--set", "estimator.prior=[0,0,2]"});
  const auto by_old = estimate(csv, {"--set", "signal.n=3", "--set", "estimator.theta0=[0,0,2]"});
  ASSERT_EQ(by_new.exit_code, 0) << by_new.err;
  ASSERT_EQ(by_old.exit_code, 0) << by_old.err;
  EXPECT_EQ(by_old.out, by_new.out);
  EXPECT_EQ(by_new.err.find("deprecated"), std::string::npos) << by_new.err;
  EXPECT_NE(by_old.err.find("drem: warning: config key 'estimator.theta0' is deprecated: it is "
                            "now 'estimator.prior'"),
            std::string::npos)
      << by_old.err;
  // A bad value under the old name is reported under the new one.
  const auto bad = estimate(csv, {"--set", "signal.n=3", "--set", "estimator.theta0=[0,0]"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("config key 'estimator.prior': needs three"), std::string::npos)
      << bad.err;
}

TEST_F(CliChirp, simulate_runs_the_paper_example_and_summarises_it) {
  const std::string out = (dir / "out").string();
  const auto r = run_drem({"simulate", "chirp", "-o", out, "--set", "signal.t_end=5"},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = dremtest::read_file(dir / "out" / "summary.json");
  for (const char* name : {"\"A\"", "\"omega0\"", "\"phi\""}) {
    const auto at = summary.find(name);
    ASSERT_NE(at, std::string::npos) << summary;
    const auto rel = summary.find("\"rel_error\": ", at);
    ASSERT_NE(rel, std::string::npos) << summary;
    EXPECT_LT(std::stod(summary.substr(rel + 13)), 1e-9) << name << " in " << summary;
  }
  const auto lines = lines_of(dremtest::read_file(dir / "out" / "estimates.csv"));
  EXPECT_EQ(lines.size(), 1u + 4001u);  // every 10th of 40001 samples
  EXPECT_EQ(lines[0].rfind("t,y,A_true,A,", 0), 0u) << lines[0];
}

// With noise, summary.json gives each parameter's Cramér-Rao bound for the record's samples (the
// library's), and without noise none.
TEST_F(CliChirp, simulate_with_noise_gives_the_cramer_rao_bound_in_the_summary) {
  const auto bound = dremlib::chirp::cramer_rao_bound(1.5, 2.1, 3.0, 0.0, 0.015, 1.0, 3.0, 2000.0);
  for (const char* sd : {"noise.sd=0.015", "noise.sd=0"}) {
    const std::string out = (dir / "out").string();
    const auto r = run_drem({"simulate", "chirp", "-o", out, "--set", "signal.t_end=3", "--set",
                             "signal.rate=2000", "--set", sd},
                            {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = dremtest::read_file(dir / "out" / "summary.json");
    int i = 0;
    for (const char* name : {"\"A\"", "\"omega0\"", "\"phi\""}) {
      const auto at = summary.find(name);
      ASSERT_NE(at, std::string::npos) << summary;
      const auto end = summary.find('}', at);
      const auto crb = summary.find("\"crb\": ", at);
      if (sd == std::string("noise.sd=0")) {
        EXPECT_TRUE(crb == std::string::npos || crb > end) << name << " in " << summary;
      } else {
        ASSERT_LT(crb, end) << name << " in " << summary;
        EXPECT_NEAR(std::stod(summary.substr(crb + 7)), bound(i), 1e-12 * bound(i)) << name;
      }
      ++i;
    }
  }
}

// The refinement in the scenario: estimates.csv carries its columns, and the summary's final
// errors (the refined estimate's) lie within 4 times the bound.
TEST_F(CliChirp, simulate_with_the_refinement_reaches_the_bound_and_writes_its_columns) {
  const std::string out = (dir / "out").string();
  const auto r = run_drem({"simulate", "chirp", "-o", out, "--set", "signal.t_end=6", "--set",
                           "noise.sd=0.015", "--set", "estimator.refine=\"rls\""},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(dremtest::read_file(dir / "out" / "estimates.csv"));
  ASSERT_GT(lines.size(), 2u);
  EXPECT_NE(lines[0].find(",anchor,refined,A_sd,omega0_sd,phi_sd,noise_sd"), std::string::npos)
      << lines[0];
  const auto last = numbers_of(lines.back());
  EXPECT_EQ(last[19], 1.0) << lines.back();    // refined
  EXPECT_NEAR(last[23], 0.015, 0.015 * 0.05);  // noise_sd
  const std::string summary = dremtest::read_file(dir / "out" / "summary.json");
  for (const char* name : {"\"A\"", "\"omega0\"", "\"phi\""}) {
    const auto at = summary.find(name);
    ASSERT_NE(at, std::string::npos) << summary;
    const double rel = std::stod(summary.substr(summary.find("\"rel_error\": ", at) + 13));
    const double truth = std::stod(summary.substr(summary.find("\"true\": ", at) + 8));
    const double crb = std::stod(summary.substr(summary.find("\"crb\": ", at) + 7));
    const double abs_error = truth != 0 ? rel * std::abs(truth) : rel;  // phi: absolute
    EXPECT_LT(abs_error, 4 * crb) << name << " in " << summary;
  }
}

TEST_F(CliChirp, simulate_rejects_a_bad_scenario_key) {
  const auto r =
      run_drem({"simulate", "chirp", "-o", (dir / "out").string(), "--set", "signal.rate=-5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("config key 'signal.rate': must be positive"), std::string::npos) << r.err;
  const auto u =
      run_drem({"simulate", "chirp", "-o", (dir / "out").string(), "--set", "estimator.nodes=1"});
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("config key 'estimator.nodes'"), std::string::npos) << u.err;
}

}  // namespace

// End to end: `drem estimate pmsm` on a log written by the simulator, its configuration errors and
// bad rows, and `drem simulate pmsm`. The happy path must give exactly the library's numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "drive_cases.hpp"
#include "run_drem.hpp"
#include "sanitized.hpp"

namespace {

using dremtest::read_file;
using dremtest::run_drem;
using dremtest::TempDir;

// The second motor (1.2 Ohm, 4 pole pairs) at 20 kHz to 0.6 s, as a CSV log with full precision.
std::string motor_log(const pmsm_test::Run& run, std::size_t rows = 0) {
  std::string s = "t,theta,i_alpha,i_beta,u_alpha,u_beta\n";
  char buf[256];
  std::size_t n = 0;
  for (const auto& r : run.rows) {
    if (rows && n++ == rows) break;
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t, r.theta, r.i_alpha,
                  r.i_beta, r.u_alpha, r.u_beta);
    s += buf;
  }
  return s;
}

std::vector<double> last_row(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::vector<double> v;
  std::istringstream fields(last);
  std::string f;
  while (std::getline(fields, f, ',')) v.push_back(std::strtod(f.c_str(), nullptr));
  return v;
}

const pmsm_test::Run& log_run() {
  return pmsm_test::motor_run(0, 20e3, 0.6);
}

TEST(PmsmCli, estimate_gives_the_library_estimates_and_the_documented_columns) {
  TempDir dir;
  const std::string log = dir.write("log.csv", motor_log(log_run()));
  const auto r = run_drem({"estimate", "pmsm", "--input", log, "--set", "motor.pole_pairs=4",
                           "--output", (dir / "est.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = read_file(dir / "est.csv");
  EXPECT_EQ(out.substr(0, out.find('\n')),
            "t,R,L,lambda_m,j,f,tau_L,stage1_w,stage2_w,stage1_converged,stage2_converged");
  const std::vector<double> v = last_row(out);
  ASSERT_EQ(v.size(), 11u);

  dremlib::pmsm::Estimator<double> est(pmsm_test::defaults<double>(4));
  for (const auto& row : log_run().rows) est.update(pmsm_test::sample<double>(row));
  const auto& e = est.estimate();
  EXPECT_EQ(v[0], e.t);
  EXPECT_EQ(v[1], e.R);
  EXPECT_EQ(v[2], e.L);
  EXPECT_EQ(v[3], e.lambda_m);
  EXPECT_EQ(v[4], e.j);
  EXPECT_EQ(v[5], e.f);
  EXPECT_EQ(v[6], e.tau_L);
  EXPECT_EQ(v[9], 1.0);
  EXPECT_EQ(v[10], 1.0);
  const auto err = pmsm_test::errors(e, log_run());
  EXPECT_LT(err.stage1(), 1e-3);
  EXPECT_LT(err.stage2(), 1e-3);
}

// stage2.friction = coulomb: f_c after f, NAME_identified for stage 2's parameters at the end, the
// library's numbers. The simulated motor has no Coulomb friction and turns one way, so f_c and
// tau_L are not separable: flagged, and said on stderr.
TEST(PmsmCli, stage2_coulomb_friction_columns_and_flags) {
  TempDir dir;
  const std::string log = dir.write("log.csv", motor_log(log_run()));
  const auto r =
      run_drem({"estimate", "pmsm", "--input", log, "--set", "motor.pole_pairs=4", "--set",
                "stage2.friction=\"coulomb\"", "--output", (dir / "est.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = read_file(dir / "est.csv");
  EXPECT_EQ(out.substr(0, out.find('\n')),
            "t,R,L,lambda_m,j,f,f_c,tau_L,stage1_w,stage2_w,stage1_converged,stage2_converged,"
            "j_identified,f_identified,f_c_identified,tau_L_identified");
  const std::vector<double> v = last_row(out);
  ASSERT_EQ(v.size(), 16u);
  auto cfg = pmsm_test::defaults<double>(4);
  cfg.stage2.friction = dremlib::mechanical::Friction::coulomb;
  dremlib::pmsm::Estimator<double> est(cfg);
  for (const auto& row : log_run().rows) est.update(pmsm_test::sample<double>(row));
  const auto& e = est.estimate();
  EXPECT_EQ(v[4], e.j);
  EXPECT_EQ(v[5], e.f);
  EXPECT_EQ(v[6], e.f_c);
  EXPECT_EQ(v[7], e.tau_L);
  EXPECT_EQ(v[14], 0.0);  // f_c: one way only
  EXPECT_EQ(v[15], 0.0);  // tau_L
  EXPECT_NE(
      r.err.find("stage 2: the data do not determine f_c, tau_L: the axis moved one way only"),
      std::string::npos)
      << r.err;
}

TEST(PmsmCli, the_paper_preset_from_a_config_file_switches_on_at_the_papers_times) {
  TempDir dir;
  const std::string log = dir.write("log.csv", motor_log(log_run(), 10000));
  const std::string cfg = dir.write("pmsm.toml",
                                    "preset = \"paper\"\n[motor]\npole_pairs = 4\n"
                                    "[stage2]\nstart = 0.3\n");
  const auto r = run_drem({"estimate", "pmsm", "--input", log, "--config", cfg, "--output",
                           (dir / "est.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(read_file(dir / "est.csv"));
  std::string line;
  std::getline(in, line);
  double first1 = -1, first2 = -1;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) v.push_back(std::strtod(f.c_str(), nullptr));
    if (first1 < 0 && v[9] == 1.0) first1 = v[0];
    if (first2 < 0 && v[10] == 1.0) first2 = v[0];
  }
  EXPECT_NEAR(first1, 0.2, 1e-3);  // mu_1 from 0.2 s, unnormalised gain 5: converged at once
  EXPECT_NEAR(first2, 0.3, 1e-3);  // the start set in the file overrides the preset's 0.4 s
}

TEST(PmsmCli, configuration_errors_exit_2_and_name_the_key) {
  TempDir dir;
  const std::string log = dir.write("log.csv", motor_log(log_run(), 100));
  const auto fails = [&](std::vector<std::string> sets, const std::string& expect) {
    std::vector<std::string> args = {"estimate", "pmsm", "--input", log};
    for (auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    const auto r = run_drem(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  };
  fails({}, "motor.pole_pairs");
  fails({"motor.pole_pairs=2.5"}, "motor.pole_pairs");
  fails({"motor.pole_pairs=0"}, "positive integer");
  fails({"motor.pole_pairs=-4"}, "positive integer");
  fails({"motor.pole_pairs=4", "stage1.gama=5"}, "stage1.gama");
  fails({"motor.pole_pairs=4", "preset=papr"}, "preset");
  fails({"motor.pole_pairs=4", "stage2.betas=[50, 50, 75]"}, "stage2.betas");
  fails({"motor.pole_pairs=4", "stage1.alphas=[50]"}, "stage1.alphas");
  fails({"motor.pole_pairs=4", "stage1.current_hold=linear"}, "stage1.current_hold");
  fails({"motor.pole_pairs=4", "stage2.rho=0"}, "stage2.rho");
  fails({"motor.pole_pairs=4", "stage2.prior=[1, 2]"}, "stage2.prior");
}

TEST(PmsmCli, a_missing_column_or_a_non_finite_row_is_a_data_error) {
  TempDir dir;
  std::string text = motor_log(log_run(), 2000);
  const std::string no_column =
      dir.write("no_column.csv", "t,theta,i_alpha,i_beta,u_alpha\n0,0,0,0,0\n1e-4,0,0,0,0\n");
  auto r = run_drem({"estimate", "pmsm", "--input", no_column, "--set", "motor.pole_pairs=4"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("u_beta"), std::string::npos) << r.err;

  // Row 1001 (line 1002) gets a NaN current.
  std::size_t pos = 0;
  for (int line = 0; line < 1001; ++line) pos = text.find('\n', pos) + 1;
  const std::size_t comma = text.find(',', text.find(',', pos) + 1);
  text.insert(comma + 1, "nan");
  text.erase(comma + 4, text.find(',', comma + 4) - comma - 4);
  const std::string bad = dir.write("bad.csv", text);
  r = run_drem({"estimate", "pmsm", "--input", bad, "--set", "motor.pole_pairs=4"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(":1002:"), std::string::npos) << r.err;
  r = run_drem(
      {"estimate", "pmsm", "--input", bad, "--set", "motor.pole_pairs=4", "--skip-bad-rows"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skipped 1 bad row"), std::string::npos) << r.err;
}

TEST(PmsmCli, simulate_pmsm_writes_estimates_and_summary) {
  TempDir dir;
  const auto r = run_drem({"simulate", "pmsm", "--set", "duration=0.45", "--set", "every=100",
                           "--set", "estimator.preset=default", "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string summary = read_file(dir / "out" / "summary.json");
  for (const char* p : {"\"R\"", "\"L\"", "\"lambda_m\"", "\"j\"", "\"f\"", "\"tau_L\""}) {
    EXPECT_NE(summary.find(p), std::string::npos) << p;
  }
  const std::string csv = read_file(dir / "out" / "estimates.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,omega,omega_ref,R_true,R,L_true,L,lambda_m_true,lambda_m,j_true,j,f_true,f,"
            "tau_L_true,tau_L,eta1_error,eta2_error,stage1_w,stage2_w,stage1_converged,"
            "stage2_converged");
  const auto bad = run_drem(
      {"simulate", "pmsm", "--set", "estimator.stage1.gama=1", "-o", (dir / "bad").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("estimator.stage1.gama"), std::string::npos) << bad.err;
}

// The motor with Coulomb friction f_c = 0.02 N m, a speed reference 15 sin(5 t) rad/s that
// reverses it (it sticks briefly at each reversal), no noise, and stage2.friction = "coulomb":
// stage 2 identifies f_c with j, f and tau_L; with f_c = 0 the same model finds f_c = 0.
TEST(PmsmCli, simulate_pmsm_with_coulomb_friction_identifies_f_c) {
  // Measured: f_c 4.7e-4, j 2.0e-4, f 1.4e-5, tau_L 4.3e-6; with f_c = 0: f_c 5.6e-7 N m.
  for (const char* f_c : {"0.02", "0"}) {
    TempDir dir;
    const auto r = run_drem({"simulate", "pmsm",
                             "--set",    std::string("motor.f_c=") + f_c,
                             "--set",    "estimator.stage2.friction=\"coulomb\"",
                             "--set",    "estimator.preset=default",
                             "--set",    "noise.current=0",
                             "--set",    "noise.voltage=0",
                             "--set",    "noise.voltage_scale=1",
                             "--set",    "rate=20000",
                             "--set",    "duration=3",
                             "--set",    "control.speed_reference=0",
                             "--set",    "control.speed_amplitude=15",
                             "--set",    "control.speed_frequency=5",
                             "-o",       (dir / "out").string()},
                            {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string csv = read_file(dir / "out" / "estimates.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "t,omega,omega_ref,R_true,R,L_true,L,lambda_m_true,lambda_m,j_true,j,f_true,f,"
              "f_c_true,f_c,tau_L_true,tau_L,eta1_error,eta2_error,stage1_w,stage2_w,"
              "stage1_converged,stage2_converged");
    const std::vector<double> v = last_row(csv);
    ASSERT_EQ(v.size(), 23u);
    EXPECT_EQ(v[13], std::strtod(f_c, nullptr));  // f_c_true is the key
    EXPECT_EQ(v[9], 6e-5);                        // j_true
    const double truth[4] = {v[9], v[11], v[13], v[15]}, est[4] = {v[10], v[12], v[14], v[16]};
    const char* names[4] = {"j", "f", "f_c", "tau_L"};
    for (int i = 0; i < 4; ++i) {
      if (truth[i] == 0) {
        EXPECT_LT(std::abs(est[i]), 1e-4) << names[i] << " [N m]";
      } else {
        EXPECT_LT(std::abs(est[i] / truth[i] - 1), 0.01) << names[i];
      }
    }
  }
}

// The relative error `drem simulate` reports for a parameter in summary.json.
double rel_error(const std::string& summary, const std::string& name) {
  const auto at = summary.find("\"" + name + "\": {");
  if (at == std::string::npos) return NAN;
  const auto e = summary.find("\"rel_error\": ", at);
  return e == std::string::npos ? NAN : std::strtod(summary.c_str() + e + 13, nullptr);
}

// The salient scenario (scenarios/pmsm-salient.toml: L_q / L_d = 2.3 under load at 20 kHz) with
// the estimator's defaults: noise-free, and with the paper's noise (uniform +-0.05 A, +-0.1 V)
// over four seeds, stage 1 within 3 % and stage 2 within 10 %.
TEST(PmsmCli, simulate_pmsm_salient_identifies_Ld_and_Lq) {
  // Measured: noise-free the largest error 2.0e-4 (Lq); with the noise Ld 4.5e-3 to 1.0e-2, the
  // others below 5.1e-3.
  const std::vector<std::string> names = {"R", "Ld", "Lq", "lambda_m", "j", "f", "tau_L"};
  for (int seed = 0; seed <= 4; ++seed) {
    TempDir dir;
    std::vector<std::string> args = {"simulate", "pmsm-salient", "-o", (dir / "out").string()};
    if (seed > 0) {
      for (const std::string& kv : std::vector<std::string>{
               "noise.current=0.05", "noise.voltage=0.1", "noise.seed=" + std::to_string(seed)}) {
        args.insert(args.end(), {"--set", kv});
      }
    }
    const auto r = run_drem(args, {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(dir / "out" / "summary.json");
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double bound = seed == 0 ? 1e-3 : i < 4 ? 0.03 : 0.10;
      EXPECT_LT(rel_error(summary, names[i]), bound) << names[i] << " seed " << seed;
    }
  }
}

// `drem estimate pmsm --set motor.salient=true`: the salient columns, the library's numbers, and
// on a log whose i_d never varies Ld_identified = 0 with a warning that names Ld.
TEST(PmsmCli, estimate_salient_writes_Ld_Lq_and_what_the_data_determine) {
  auto c = pmsm_test::other_motors()[0];
  c.motor.L_d = 3e-3;
  c.motor.L_q = 4.5e-3;
  for (const bool varying : {true, false}) {
    auto d = pmsm_test::motor_drive(c, 20e3);
    if (!varying) d.foc.d_current_reference = [](double) { return 0.0; };
    const pmsm_test::Run run = pmsm_test::record(d, 1.0, c.load);
    TempDir dir;
    const std::string log = dir.write("log.csv", motor_log(run));
    const auto r =
        run_drem({"estimate", "pmsm", "--input", log, "--set", "motor.pole_pairs=4", "--set",
                  "motor.salient=true", "--output", (dir / "est.csv").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string out = read_file(dir / "est.csv");
    EXPECT_EQ(out.substr(0, out.find('\n')),
              "t,R,Ld,Lq,lambda_m,j,f,tau_L,stage1_w,stage2_w,stage1_converged,stage2_converged,"
              "R_identified,Ld_identified,Lq_identified,lambda_m_identified,j_identified,"
              "f_identified,tau_L_identified");
    const std::vector<double> v = last_row(out);
    ASSERT_EQ(v.size(), 19u);
    auto cfg = pmsm_test::defaults<double>(4);
    cfg.salient = true;
    dremlib::pmsm::Estimator<double> est(cfg);
    for (const auto& row : run.rows) est.update(pmsm_test::sample<double>(row));
    const auto& e = est.estimate();
    EXPECT_EQ(v[1], e.R);
    EXPECT_EQ(v[2], e.L_d);
    EXPECT_EQ(v[3], e.L_q);
    EXPECT_EQ(v[4], e.lambda_m);
    EXPECT_EQ(v[7], e.tau_L);
    EXPECT_EQ(v[13], varying ? 1.0 : 0.0);  // Ld_identified
    for (int i : {12, 14, 15, 16, 17, 18}) EXPECT_EQ(v[std::size_t(i)], 1.0) << i;
    EXPECT_LT(std::abs(e.L_q / 4.5e-3 - 1), 0.01);
    const bool warned = r.err.find("stage 1: the data do not determine Ld") != std::string::npos;
    EXPECT_EQ(warned, !varying) << r.err;
  }
}

// The drive's dead time (48 V, 1 us at 20 kHz) and one period of delay on the salient scenario,
// noise off: with the defaults the log's commands bias stage 1 by several percent; with the
// estimator's compensation stage 1 is within 2 % (measured: as without them, 2.0e-4). A
// compensation key out of range is named.
TEST(PmsmCli, compensation_removes_the_dead_time_and_the_delay) {
  const std::vector<std::string> drive = {
      "--set", "drive.vdc=48", "--set", "drive.dead_time=1e-6", "--set", "drive.delay_periods=1"};
  const std::vector<std::string> comp = {"--set", "estimator.compensation.vdc=48",
                                         "--set", "estimator.compensation.dead_time=1e-6",
                                         "--set", "estimator.compensation.delay_periods=1"};
  for (const bool compensated : {false, true}) {
    TempDir dir;
    std::vector<std::string> args = {"simulate", "pmsm-salient", "-o", (dir / "out").string()};
    args.insert(args.end(), drive.begin(), drive.end());
    if (compensated) args.insert(args.end(), comp.begin(), comp.end());
    const auto r = run_drem(args, {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(dir / "out" / "summary.json");
    double worst = 0;
    for (const char* n : {"R", "Ld", "Lq", "lambda_m"}) {
      worst = std::max(worst, rel_error(summary, n));
    }
    if (compensated) {
      EXPECT_LT(worst, 0.02);
    } else {
      EXPECT_GT(worst, 0.05);  // measured 0.16 (R)
    }
  }
  TempDir dir;
  const auto bad = run_drem({"simulate", "pmsm-salient", "--set",
                             "estimator.compensation.delay_periods=9", "-o", (dir / "o").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("estimator.compensation.delay_periods"), std::string::npos) << bad.err;
  const auto half = run_drem({"simulate", "pmsm-salient", "--set",
                              "estimator.compensation.dead_time=1e-6", "-o", (dir / "p").string()});
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_NE(half.err.find("estimator.compensation.dead_time"), std::string::npos) << half.err;
}

// A three-phase motor logged in amplitude-invariant alpha-beta (the torque 3/2 n_p i^T J lambda):
// motor.clarke = "amplitude" gives j, f, tau_L in SI; the default reads the same log's torque as
// n_p i^T J lambda and gives them 2/3 of it; stage 1 is the same (measured: 3.4e-5, 1.3e-4, 7.6e-6
// and 0.333 for each).
TEST(PmsmCli, motor_clarke_sets_the_torque_factor) {
  for (const bool amplitude : {false, true}) {
    TempDir dir;
    std::vector<std::string> args = {"simulate", "pmsm-salient",
                                     "-o",       (dir / "out").string(),
                                     "--set",    "motor.clarke=\"amplitude\""};
    if (amplitude) args.insert(args.end(), {"--set", "estimator.motor.clarke=\"amplitude\""});
    const auto r = run_drem(args, {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(dir / "out" / "summary.json");
    EXPECT_LT(rel_error(summary, "R"), 1e-3);
    EXPECT_LT(rel_error(summary, "Lq"), 1e-3);
    for (const char* n : {"j", "f", "tau_L"}) {
      if (amplitude) {
        EXPECT_LT(rel_error(summary, n), 1e-3) << n;
      } else {
        EXPECT_NEAR(rel_error(summary, n), 1.0 / 3.0, 1e-3) << n;
      }
    }
  }
}

// The columns of a CSV by name.
std::map<std::string, std::vector<double>> read_columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream h(line);
    std::string n;
    while (std::getline(h, n, ',')) names.push_back(n);
  }
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string v;
    for (std::size_t i = 0; i < names.size() && std::getline(f, v, ','); ++i) {
      cols[names[i]].push_back(std::strtod(v.c_str(), nullptr));
    }
  }
  return cols;
}

constexpr bool kLongRecords = !dremlib::test::kSanitized;  // 60 s records take minutes there

// R rising 20 % and lambda_m falling 3 % on the salient scenario, linearly and first-order (time
// constant half the record), over 4 s and 60 s: with stage1.track_drift R and lambda_m within 1 %
// of their current true values at every row from 0.4 s on, noise-free, and within 3 % with the
// paper's noise (measured: R 6.0e-3, 8.1e-3, 4.2e-4, 8.1e-4 noise-free; 2.3e-2 and 2.5e-2 with
// the noise; scripts/pmsm-drift). Without it R is 7.6 % off. With motor.R_ref the column
// T_winding is the temperature that R gives.
TEST(PmsmCli, track_drift_follows_R_and_lambda_m) {
  struct Case {
    const char* shape;
    double duration;
    int seed;
    bool track;
  };
  std::vector<Case> cases = {{"linear", 4, 0, true},
                             {"first_order", 4, 0, true},
                             {"linear", 4, 1, true},
                             {"linear", 4, 0, false}};
  if (kLongRecords) {
    cases.push_back({"linear", 60, 0, true});
    cases.push_back({"first_order", 60, 0, true});
  }
  for (const Case& c : cases) {
    TempDir dir;
    const double time = std::string(c.shape) == "linear" ? c.duration : c.duration / 2;
    std::vector<std::string> args = {
        "simulate", "pmsm-salient",
        "-o",       (dir / "out").string(),
        "--set",    "motor.R_drift=0.2",
        "--set",    "motor.lambda_m_drift=-0.03",
        "--set",    std::string("motor.drift_shape=\"") + c.shape + "\"",
        "--set",    "motor.drift_time=" + std::to_string(time),
        "--set",    "duration=" + std::to_string(c.duration),
        "--set",    "every=20"};
    if (c.track) args.insert(args.end(), {"--set", "estimator.stage1.track_drift=true"});
    if (c.seed > 0) {
      args.insert(args.end(), {"--set", "noise.current=0.05", "--set", "noise.voltage=0.1"});
    }
    const auto r = run_drem(args, {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto cols = read_columns(read_file(dir / "out" / "estimates.csv"));
    double worst = 0;
    for (const char* n : {"R", "lambda_m"}) {
      const auto& v = cols[n];
      const auto& truth = cols[std::string(n) + "_true"];
      ASSERT_EQ(v.size(), cols["t"].size());
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (cols["t"][k] >= 0.4) worst = std::max(worst, std::abs(v[k] / truth[k] - 1));
      }
    }
    const std::string what = std::string(c.shape) + " " + std::to_string(c.duration) + " s seed " +
                             std::to_string(c.seed) + (c.track ? "" : " untracked");
    if (!c.track) {
      EXPECT_GT(worst, 0.05) << what;
    } else {
      EXPECT_LT(worst, c.seed > 0 ? 0.03 : 0.01) << what;
    }
  }
}

TEST(PmsmCli, motor_R_ref_adds_the_winding_temperature) {
  const pmsm_test::Run& run = log_run();
  TempDir dir;
  const std::string log = dir.write("log.csv", motor_log(run));
  const auto r = run_drem({"estimate", "pmsm", "--input", log, "--set", "motor.pole_pairs=4",
                           "--set", "motor.R_ref=1.0", "--set", "motor.T_ref=25", "--output",
                           (dir / "est.csv").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto cols = read_columns(read_file(dir / "est.csv"));
  ASSERT_EQ(cols["T_winding"].size(), cols["R"].size());
  // The motor's R is 1.2 Ohm: 0.2 / 3.93e-3 = 50.9 K above the 25 deg C of 1 Ohm.
  EXPECT_NEAR(cols["T_winding"].back(), 25 + 0.2 / 3.93e-3, 0.1);
  for (std::size_t k = 0; k < cols["R"].size(); k += 997) {
    EXPECT_NEAR(cols["T_winding"][k], 25 + (cols["R"][k] / 1.0 - 1) / 3.93e-3, 1e-6);
  }
}

}  // namespace

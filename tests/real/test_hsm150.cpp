// The mechanical model on the HSM150 servo rig (../shared/data/real/hsm150, docs/real-data.md):
// four runs of torque steps, measured torque, 1 kHz, 2500-line encoder. Catalogue J = 1.2e-4
// kg m^2, B = 7.03e-5 N m s. And the MATLAB .mat input on the original file of one run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "real_data.hpp"
#include "run_drem.hpp"

namespace {

using dremtest::run_drem;

constexpr double J_cat = 1.2e-4;
constexpr double B_cat = 7.03e-5;
const char* const runs[] = {"idf_pos_0.06_1", "idf_pos_0.065_1", "idf_neg_0.04_1",
                            "idf_neg_0.045_1"};
const std::string mat_columns = "t,theta_ref,theta,omega,torque_in,torque_meas,current";

dremtest::Table estimate(const std::vector<std::string>& args) {
  const auto r = run_drem(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dremtest::parse_csv_text(r.out);
}

// Defaults, measured torque: the target is j within 15 % and f within 10 % of the catalogue
// at the end of each run. Measured (scripts/real-data): j -11.1, -0.8, -10.7, +12.1 %; f -0.1,
// -7.4, +6.1, +1.4 %. The bounds are those measurements' largest magnitudes, rounded up by 0.4
// (j) and 0.1 (f) percentage points.
TEST(Hsm150, defaults_end_each_run_within_12_5_percent_in_j_and_7_5_percent_in_f) {
  DREM_REQUIRE_REAL_DATA(dir);
  std::vector<double> js;
  for (const char* run : runs) {
    SCOPED_TRACE(run);
    const auto e = estimate({"estimate", "mechanical", "--input",
                             (dir / "hsm150" / (std::string(run) + ".csv")).string(), "--set",
                             "columns.torque=torque_meas"});
    ASSERT_EQ(e.rows(), 20000u);
    const double j = e["j"].back(), f = e["f"].back();
    EXPECT_LE(std::abs(j / J_cat - 1.0), 0.125) << "j = " << j;
    EXPECT_LE(std::abs(f / B_cat - 1.0), 0.075) << "f = " << f;
    EXPECT_EQ(e["converged"].back(), 1.0);
    js.push_back(j);
  }
  // Run-to-run spread of j: measured 1.066e-4 .. 1.345e-4.
  double lo = js[0], hi = js[0];
  for (double j : js) lo = std::min(lo, j), hi = std::max(hi, j);
  EXPECT_LE((hi - lo) / J_cat, 0.24);
}

// Each run turns one way: with friction = "coulomb", f_c sign(theta') + tau_L is one constant, so
// f_c and tau_L are flagged as not determined (and said on stderr), f_c stays at its prior 0, and
// j, f and that constant are the viscous model's (the ridge of the sign column keeps them).
TEST(Hsm150, coulomb_model_on_one_way_runs_flags_f_c_and_tau_L_and_keeps_j_and_f) {
  DREM_REQUIRE_REAL_DATA(dir);
  for (const char* run : runs) {
    SCOPED_TRACE(run);
    const std::string in = (dir / "hsm150" / (std::string(run) + ".csv")).string();
    const auto r = run_drem({"estimate", "mechanical", "--input", in, "--set",
                             "columns.torque=torque_meas", "--set", "friction=\"coulomb\""});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("the data do not determine f_c, tau_L: the axis moved one way only"),
              std::string::npos)
        << r.err;
    const auto c = dremtest::parse_csv_text(r.out);
    const auto v =
        estimate({"estimate", "mechanical", "--input", in, "--set", "columns.torque=torque_meas"});
    EXPECT_NEAR(c["j"].back(), v["j"].back(), 1e-9 * v["j"].back());
    EXPECT_NEAR(c["f"].back(), v["f"].back(), 1e-9 * v["f"].back());
    EXPECT_NEAR(c["tau_L"].back(), v["tau_L"].back(), 1e-9 * std::abs(v["tau_L"].back()));
    EXPECT_EQ(c["f_c"].back(), 0.0);
    EXPECT_EQ(c["f_c_identified"].back(), 0.0);
    EXPECT_EQ(c["tau_L_identified"].back(), 0.0);
    EXPECT_EQ(c["j_identified"].back(), 1.0);
  }
}

// The quantised encoder is what the default betas are for: the PMSM stage 2's 50, 75, 100 end
// idf_neg_0.04_1 with j 27.8 % low (measured), outside the 15 % the defaults meet.
TEST(Hsm150, faster_filters_lose_j_to_the_encoder_quantisation) {
  DREM_REQUIRE_REAL_DATA(dir);
  const auto e = estimate({"estimate", "mechanical", "--input",
                           (dir / "hsm150" / "idf_neg_0.04_1.csv").string(), "--set",
                           "columns.torque=torque_meas", "--set", "preset=default"});
  EXPECT_LT(e["j"].back() / J_cat - 1.0, -0.25);
}

// The original .mat against the CSV of the same run: the CSV holds 9 significant digits, so
// every value read from the .mat equals the CSV's within half a unit of the 9th digit
// (measured: 4.99e-9 relative at most), and the estimates at the end agree to 1e-6 (measured
// 1.3e-7 on j).
TEST(Hsm150, the_mat_file_gives_the_csv_values_and_estimates) {
  DREM_REQUIRE_REAL_DATA(dir);
  const std::string mat = (dir / "hsm150" / "idf_pos_0.06_1.mat").string();
  const std::string csv = (dir / "hsm150" / "idf_pos_0.06_1.csv").string();
  const std::string echo =
      "columns=[\"theta_ref\",\"theta\",\"omega\",\"torque_in\",\"torque_meas\",\"current\"]";
  const auto a = estimate({"estimate", "echo", "--input", mat, "--mat-variable", "data",
                           "--mat-columns", mat_columns, "--set", echo});
  const auto b = estimate({"estimate", "echo", "--input", csv, "--set", echo});
  ASSERT_EQ(a.rows(), 20000u);
  ASSERT_EQ(a.rows(), b.rows());
  for (const auto& name : b.names) {
    SCOPED_TRACE(name);
    double worst = 0.0;
    for (std::size_t i = 0; i < b.rows(); ++i) {
      const double d = std::abs(a[name][i] - b[name][i]);
      worst = std::max(worst, d - 5e-9 * std::abs(b[name][i]));
    }
    EXPECT_LE(worst, 1e-14);
  }
  const auto ea = estimate({"estimate", "mechanical", "--input", mat, "--mat-columns", mat_columns,
                            "--set", "columns.torque=torque_meas"});
  const auto eb =
      estimate({"estimate", "mechanical", "--input", csv, "--set", "columns.torque=torque_meas"});
  for (const char* k : {"j", "f", "tau_L"}) {
    EXPECT_NEAR(ea[k].back() / eb[k].back(), 1.0, 1e-6) << k;
  }
}

// The variable and its column names may come from the config instead of the command line; the
// file has one matrix (data; J and B are scalars), so the variable may be left out.
TEST(Hsm150, mat_variable_and_columns_from_the_config_or_by_default) {
  DREM_REQUIRE_REAL_DATA(dir);
  const std::string mat = (dir / "hsm150" / "idf_pos_0.06_1.mat").string();
  const auto cli =
      run_drem({"estimate", "mechanical", "--input", mat, "--mat-variable", "data", "--mat-columns",
                mat_columns, "--set", "columns.torque=torque_meas", "--every", "1000"});
  dremtest::TempDir tmp;
  const auto cfg = tmp.path() / "mat.toml";
  std::ofstream(cfg) << "[input]\nmat_variable = \"data\"\nmat_columns = [\"t\", \"theta_ref\", "
                        "\"theta\", \"omega\", \"torque_in\", \"torque_meas\", \"current\"]\n"
                        "[columns]\ntorque = \"torque_meas\"\n";
  const auto from_config = run_drem(
      {"estimate", "mechanical", "--input", mat, "--config", cfg.string(), "--every", "1000"});
  const auto no_variable =
      run_drem({"estimate", "mechanical", "--input", mat, "--mat-columns", mat_columns, "--set",
                "columns.torque=torque_meas", "--every", "1000"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(from_config.exit_code, 0) << from_config.err;
  EXPECT_EQ(no_variable.exit_code, 0) << no_variable.err;
  EXPECT_EQ(from_config.out, cli.out);
  EXPECT_EQ(no_variable.out, cli.out);
}

// A wrong variable or shape: a clear message, exit 2 for what the command line names wrongly,
// exit 3 for a variable that holds no samples; no output rows either way.
TEST(Hsm150, bad_mat_variables_and_shapes_are_clear_errors) {
  DREM_REQUIRE_REAL_DATA(dir);
  const std::string mat = (dir / "hsm150" / "idf_pos_0.06_1.mat").string();
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"estimate", "mechanical", "--input",
                                     mat,        "--set",      "columns.torque=torque_meas"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_drem(args);
  };
  const auto missing = run({"--mat-variable", "samples", "--mat-columns", mat_columns});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no variable 'samples'"), std::string::npos) << missing.err;

  const auto scalar = run({"--mat-variable", "J", "--mat-columns", mat_columns});
  EXPECT_EQ(scalar.exit_code, 3);
  EXPECT_NE(scalar.err.find("idf_pos_0.06_1.mat:J: expected a real numeric matrix"),
            std::string::npos)
      << scalar.err;
  EXPECT_TRUE(scalar.out.empty());

  const auto count = run({"--mat-columns", "t,theta,torque_meas"});
  EXPECT_EQ(count.exit_code, 2);
  EXPECT_NE(count.err.find("is 20000x7, but 3 column names are given"), std::string::npos)
      << count.err;

  const auto unnamed = run({});
  EXPECT_EQ(unnamed.exit_code, 2);
  EXPECT_NE(unnamed.err.find("--mat-columns"), std::string::npos) << unnamed.err;

  const auto twice = run({"--mat-columns", "t,theta,theta,omega,torque_in,torque_meas,current"});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("'theta' is named twice"), std::string::npos) << twice.err;

  const auto no_torque = run_drem({"estimate", "mechanical", "--input", mat, "--mat-columns",
                                   mat_columns});  // columns.torque defaults to "torque"
  EXPECT_EQ(no_torque.exit_code, 3);
  EXPECT_NE(no_torque.err.find("missing column 'torque'"), std::string::npos) << no_torque.err;

  dremtest::TempDir tmp;
  const auto not_mat = tmp.path() / "x.mat";
  std::ofstream(not_mat) << "t,theta,torque\n0,0,0\n";
  const auto garbage = run_drem(
      {"estimate", "mechanical", "--input", not_mat.string(), "--mat-columns", "t,theta,torque"});
  EXPECT_EQ(garbage.exit_code, 2);
  EXPECT_NE(garbage.err.find("cannot open it as a MATLAB .mat file"), std::string::npos)
      << garbage.err;
}

// The mechanical model's keys are the PMSM stage 2's (one parser): bad values are reported by
// key before any data are read.
TEST(Hsm150, mechanical_keys_are_checked_by_name) {
  DREM_REQUIRE_REAL_DATA(dir);
  const std::string csv = (dir / "hsm150" / "idf_pos_0.06_1.csv").string();
  const auto fails = [&](const std::string& set, const std::string& key) {
    const auto r = run_drem({"estimate", "mechanical", "--input", csv, "--set",
                             "columns.torque=torque_meas", "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find("'" + key + "'"), std::string::npos) << set << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << set;
  };
  fails("betas=[50, 50, 75]", "betas");
  fails("prior=[1, 2]", "prior");
  fails("gamma=-1", "gamma");
  fails("theta_hold=\"linear\"", "theta_hold");
  fails("preset=\"fast\"", "preset");
  fails("columns.torque=\"t\"", "columns.torque");
  fails("gama=5", "gama");
}

}  // namespace

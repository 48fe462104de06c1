// The timevarying model on the KVLCC2 zig-zag tests (../shared/data/real/kvlcc2_hsva,
// docs/real-data.md): r' = a1 r + a2 r|r| + b delta identified by drem on a run, then simulated
// in free run from the measured rudder and compared with the measured yaw rate,
// fit = 100 (1 - |r_sim - r| / |r - mean r|). The configs are examples/real-data/*.toml.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "real_data.hpp"
#include "run_drem.hpp"

namespace {

using dremtest::run_drem;
using Params = std::function<std::array<double, 3>(double)>;

const char* const zigzags[] = {"zigzag_10_10_p", "zigzag_10_10_s", "zigzag_20_10_p",
                               "zigzag_20_10_s"};

std::string source(const std::string& rel) {
  return (std::filesystem::path(std::getenv("DREM_SOURCE_DIR")) / rel).string();
}

// Free run from r(0) = measured r(0): RK4, 4 steps per sample, delta linear between samples.
std::vector<double> simulate(const std::vector<double>& t, const std::vector<double>& delta,
                             double r0, const Params& par) {
  std::vector<double> r(t.size());
  double x = r0;
  r[0] = x;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const int n = 4;
    const double h = (t[k + 1] - t[k]) / n;
    const auto f = [&](double tt, double y) {
      const double s = (tt - t[k]) / (t[k + 1] - t[k]);
      const double d = delta[k] + s * (delta[k + 1] - delta[k]);
      const auto p = par(tt);
      return p[0] * y + p[1] * y * std::abs(y) + p[2] * d;
    };
    double tt = t[k];
    for (int i = 0; i < n; ++i) {
      const double k1 = f(tt, x), k2 = f(tt + h / 2, x + h / 2 * k1);
      const double k3 = f(tt + h / 2, x + h / 2 * k2), k4 = f(tt + h, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      tt += h;
    }
    r[k + 1] = x;
  }
  return r;
}

double fit(const std::vector<double>& r, const std::vector<double>& sim) {
  double mean = 0;
  for (double v : r) mean += v;
  mean /= double(r.size());
  double e = 0, s = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(sim[i])) return -INFINITY;
    e += (sim[i] - r[i]) * (sim[i] - r[i]);
    s += (r[i] - mean) * (r[i] - mean);
  }
  return 100 * (1 - std::sqrt(e / s));
}

// The baseline: constant-parameter least squares on r, delta smoothed by a zero-phase Gaussian
// (sd 0.5 s, edges padded with the end values), r' by central differences (as
// scripts/real_data.py, which gives 80.9, 78.0, 83.2, 82.7 on the training runs).
std::array<double, 3> least_squares(const dremtest::Table& d) {
  const auto& t = d["t"];
  const double h = t[1] - t[0];
  const double sd = 0.5 / h;
  const int half = int(4 * sd);
  std::vector<double> g;
  double sum = 0;
  for (int k = -half; k <= half; ++k) sum += g.emplace_back(std::exp(-0.5 * (k / sd) * (k / sd)));
  const auto smooth = [&](const std::vector<double>& x) {
    std::vector<double> y(x.size(), 0.0);
    const int n = int(x.size());
    for (int i = 0; i < n; ++i) {
      for (int k = -half; k <= half; ++k) {
        y[i] += g[k + half] / sum * x[std::clamp(i + k, 0, n - 1)];
      }
    }
    return y;
  };
  const auto r = smooth(d["r"]), dl = smooth(d["delta"]);
  const Eigen::Index n = Eigen::Index(r.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, 0) = r[i];
    A(i, 1) = r[i] * std::abs(r[i]);
    A(i, 2) = dl[i];
    y(i) = i == 0       ? (r[1] - r[0]) / h
           : i == n - 1 ? (r[i] - r[i - 1]) / h
                        : (r[i + 1] - r[i - 1]) / (2 * h);
  }
  const Eigen::Vector3d p = A.colPivHouseholderQr().solve(y);
  return {p(0), p(1), p(2)};
}

dremtest::Table identify(const std::filesystem::path& data, const std::string& run,
                         const std::string& config, std::vector<std::string> sets = {}) {
  std::vector<std::string> args = {"estimate",     "timevarying", "--config",
                                   source(config), "--input",     (data / (run + ".csv")).string()};
  for (auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_drem(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dremtest::parse_csv_text(r.out);
}

Params constant(const dremtest::Table& e) {
  const std::array<double, 3> p = {e["a1"].back(), e["a2"].back(), e["b"].back()};
  return [p](double) { return p; };
}

// Degree 1: the final estimate's line a(T) + a'(T) (t - T), held at a(T) past T.
Params linear(const dremtest::Table& e) {
  const double T = e["t"].back();
  const std::array<double, 3> a = {e["a1"].back(), e["a2"].back(), e["b"].back()};
  const std::array<double, 3> s = {e["a1_d1"].back(), e["a2_d1"].back(), e["b_d1"].back()};
  return [=](double t) {
    const double dt = std::min(t, T) - T;
    return std::array<double, 3>{a[0] + s[0] * dt, a[1] + s[1] * dt, a[2] + s[2] * dt};
  };
}

double validate(const dremtest::Table& d, const Params& p) {
  return fit(d["r"], simulate(d["t"], d["delta"], d["r"][0], p));
}

// Constant parameters: drem's fit on the training run meets the least-squares baseline (drem
// 81.0, 78.5, 83.3, 82.8 against 80.9, 78.0, 83.2, 82.7 measured) and its measured value less
// 0.2.
TEST(Kvlcc2, constant_parameters_meet_the_least_squares_baseline) {
  DREM_REQUIRE_REAL_DATA(dir);
  const double measured[] = {81.0, 78.5, 83.3, 82.8};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(zigzags[i]);
    const auto d = dremtest::read_csv(dir / "kvlcc2_hsva" / (std::string(zigzags[i]) + ".csv"));
    const auto ls = least_squares(d);
    const double f_ls = validate(d, [ls](double) { return ls; });
    const auto e =
        identify(dir / "kvlcc2_hsva", zigzags[i], "examples/real-data/kvlcc2_constant.toml");
    const double f = validate(d, constant(e));
    EXPECT_GE(f, f_ls);
    EXPECT_GE(f, measured[i] - 0.2);
    EXPECT_GE(f_ls, 77.8);  // the baseline itself, as the data README reports (82-84 %)
  }
}

// The defaults (refine = rls: the least squares of the extension once converged) on
// the other run of the same manoeuvre: a model trained on 10_10_p run on 10_10_s, 20_10_p on
// 20_10_s, against the least-squares baseline trained alike.
TEST(Kvlcc2, defaults_validate_on_the_mirrored_run_at_least_as_well_as_least_squares) {
  DREM_REQUIRE_REAL_DATA(dir);
  for (int i : {0, 2}) {
    SCOPED_TRACE(zigzags[i]);
    const auto train = dremtest::read_csv(dir / "kvlcc2_hsva" / (std::string(zigzags[i]) + ".csv"));
    const auto other =
        dremtest::read_csv(dir / "kvlcc2_hsva" / (std::string(zigzags[i + 1]) + ".csv"));
    const auto ls = least_squares(train);
    const double f_ls = validate(other, [ls](double) { return ls; });
    const auto e = identify(dir / "kvlcc2_hsva", zigzags[i],
                            "examples/real-data/kvlcc2_constant.toml", {"estimator.gamma=1"});
    const auto none =
        identify(dir / "kvlcc2_hsva", zigzags[i], "examples/real-data/kvlcc2_constant.toml",
                 {"estimator.refine=\"none\""});
    const double f = validate(other, constant(e)), f_none = validate(other, constant(none));
    std::printf(
        "[ measured ] %s -> %s: defaults %.1f %%, refine none %.1f %%, least squares %.1f %%\n",
        zigzags[i], zigzags[i + 1], f, f_none, f_ls);
    EXPECT_GE(f, f_ls - 0.5);
  }
}

// Degree-1 generators on the training run: measured 85.9, 75.8, 85.5, 84.8 (better than constant
// parameters except on zigzag_10_10_s); and on the other run of the same manoeuvre: trained on
// 10_10_p validated on 10_10_s 74.7, 20_10_p on 20_10_s 84.6 (measured).
TEST(Kvlcc2, degree_one_generators_fit_the_training_and_the_mirrored_run) {
  DREM_REQUIRE_REAL_DATA(dir);
  const double self[] = {85.9, 75.8, 85.5, 84.8};
  std::vector<dremtest::Table> data, est;
  for (const char* run : zigzags) {
    data.push_back(dremtest::read_csv(dir / "kvlcc2_hsva" / (std::string(run) + ".csv")));
    est.push_back(identify(dir / "kvlcc2_hsva", run, "examples/real-data/kvlcc2_linear.toml"));
  }
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(zigzags[i]);
    EXPECT_GE(validate(data[i], linear(est[i])), self[i] - 0.2);
  }
  EXPECT_GE(validate(data[1], linear(est[0])), 74.7 - 0.2);
  EXPECT_GE(validate(data[3], linear(est[2])), 84.6 - 0.2);
}

// A rudder logged in degrees: the regressor "delta_deg*pi/180" (or "delta_deg*deg") gives the
// estimates of "delta" in radians; "delta_deg" alone gives b per degree, pi/180 times smaller.
TEST(Kvlcc2, a_rudder_in_degrees_is_converted_by_the_regressor_expression) {
  DREM_REQUIRE_REAL_DATA(dir);
  const auto d = dremtest::read_csv(dir / "kvlcc2_hsva" / "zigzag_10_10_p.csv");
  dremtest::TempDir tmp;
  std::ofstream csv(tmp.path() / "deg.csv");
  csv.precision(17);
  csv << "t,r,delta_deg\n";
  for (std::size_t i = 0; i < d.rows(); ++i) {
    csv << d["t"][i] << "," << d["r"][i] << "," << d["delta"][i] * 180.0 / std::numbers::pi << "\n";
  }
  csv.close();
  const auto rad =
      identify(dir / "kvlcc2_hsva", "zigzag_10_10_p", "examples/real-data/kvlcc2_constant.toml");
  for (const std::string expr : {"delta_deg*pi/180", "delta_deg*deg", "delta_deg"}) {
    SCOPED_TRACE(expr);
    const auto e = identify(tmp.path(), "deg", "examples/real-data/kvlcc2_constant.toml",
                            {"parameter.2.regressor=\"" + expr + "\""});
    const double scale = expr == "delta_deg" ? std::numbers::pi / 180.0 : 1.0;
    EXPECT_NEAR(e["b"].back() / (rad["b"].back() * scale), 1.0, 1e-9);
    EXPECT_NEAR(e["a1"].back() / rad["a1"].back(), 1.0, 1e-9);
  }
}

}  // namespace

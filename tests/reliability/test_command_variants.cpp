// Every model through `drem estimate` in each of its configuration choices (presets, extensions,
// refinements, holds, friction models, the salient motor, generators, clocks, gains), on short
// records in closed form: each run exits 0, writes one row per input row, and its last row is
// finite. In the sanitizer build (ASan, UBSan, Eigen's and drem's assertions on) this is where the
// models' code runs in every variant the command offers; the models' accuracy suites
// (tests/models) run in the release build (docs/testing.md).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "run_drem.hpp"
#include "synthetic.hpp"

namespace {

using dremtest::run_drem;
using dremtest::TempDir;

struct Variant {
  std::vector<std::string> sets;  // --set KEY=VALUE each
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, sep)) out.push_back(field);
  return out;
}

// A record written to NAME in dir: the header, then row(k) (t and the inputs) for k = 0 ..
// rows - 1, in order, at full precision.
template <typename Row>
std::string record(const TempDir& dir, const std::string& name, const std::string& header,
                   std::size_t rows, Row row) {
  std::ostringstream csv;
  csv.precision(17);
  csv << header << '\n';
  for (std::size_t k = 0; k < rows; ++k) {
    const auto values = row(k);
    for (std::size_t i = 0; i < values.size(); ++i) csv << (i ? "," : "") << values[i];
    csv << '\n';
  }
  return dir.write(name, csv.str());
}

// Runs `drem estimate MODEL --input IN [--config CFG] --set ...` for each variant and checks the
// exit code, the row count and that the last row's every field is a finite number, except that
// the statistics (the error bars NAME_sd and the model fit `fit`) may be NaN where the record
// does not define them (an extension without error bars; residual and noise both 0 on exact
// data).
void run_variants(const std::string& model, const std::string& in, std::size_t rows,
                  const std::string& config, const std::vector<Variant>& variants,
                  const std::vector<std::string>& base = {}) {
  for (const Variant& v : variants) {
    std::vector<std::string> args{"estimate", model, "--input", in};
    if (!config.empty()) {
      args.push_back("--config");
      args.push_back(config);
    }
    std::string what = model;
    for (const std::string& s : base) {
      args.push_back("--set");
      args.push_back(s);
    }
    for (const std::string& s : v.sets) {
      args.push_back("--set");
      args.push_back(s);
      what += " " + s;
    }
    SCOPED_TRACE(what);
    const auto r = run_drem(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = split(r.out, '\n');
    ASSERT_EQ(lines.size(), rows + 1) << r.err;
    const auto header = split(lines.front(), ',');
    const auto last = split(lines.back(), ',');
    ASSERT_EQ(last.size(), header.size());
    for (std::size_t k = 0; k < header.size(); ++k) {
      const std::string& name = header[k];
      const double x = std::strtod(last[k].c_str(), nullptr);
      const bool statistic =
          name == "fit" || (name.size() > 3 && name.compare(name.size() - 3, 3, "_sd") == 0);
      if (statistic && std::isnan(x)) continue;
      EXPECT_TRUE(std::isfinite(x)) << "column " << name << " = " << last[k];
    }
  }
}

TEST(CommandVariants, mechanical_runs_in_every_choice_of_its_keys) {
  TempDir dir;
  const dremtest::Motion m;
  const std::size_t rows = 3000;  // 3 s at 1 kHz
  const std::string in = record(dir, "axis.csv", "t,theta,torque", rows, [&](std::size_t k) {
    const double t = 1e-3 * double(k);
    return std::array{t, dremtest::wrapped(m.theta(t)), m.torque(t)};
  });
  run_variants("mechanical", in, rows, "",
               {{{}},
                {{"preset=default"}},
                {{"preset=paper"}},
                {{"friction=coulomb"}},
                {{"friction=asymmetric"}},
                {{"extension=normal_equations"}},
                {{"refine=rls"}},
                {{"friction=asymmetric", "refine=rls"}},
                {{"theta_hold=zero_order", "torque_hold=zero_order"}},
                {{"equilibrated=false"}}});
}

TEST(CommandVariants, pmsm_runs_in_every_choice_of_its_keys) {
  TempDir dir;
  dremtest::Motion m;
  m.j = 6e-5;
  m.f = 2e-4;
  m.tau = 0.02;
  const double R = 1.2, L = 2e-3, lam = 0.02, np = 4;
  const std::size_t rows = 6000;  // 0.3 s at 20 kHz
  const std::string in =
      record(dir, "drive.csv", "t,theta,i_alpha,i_beta,u_alpha,u_beta", rows, [&](std::size_t k) {
        const double t = double(k) / 20e3;
        const auto s = dremtest::pmsm_signals(m, t, R, L, lam, np);
        return std::array{t, dremtest::wrapped(m.theta(t)), s.ia, s.ib, s.ua, s.ub};
      });
  run_variants("pmsm", in, rows, "",
               {{{}},
                {{"preset=paper"}},
                {{"motor.salient=true"}},
                {{"motor.salient=true", "stage1.refine=rls"}},
                {{"stage1.extension=normal_equations", "stage2.extension=normal_equations"}},
                {{"stage1.refine=rls", "stage2.refine=rls"}},
                {{"stage2.friction=coulomb"}},
                {{"stage2.friction=asymmetric"}},
                {{"stage2.torque=estimated_flux"}},
                {{"stage1.track_drift=true"}},
                {{"motor.R_ref=1.2"}},
                {{"motor.clarke=amplitude"}},
                {{"compensation.delay_periods=1"}},
                {{"stage1.voltage_hold=first_order", "stage1.current_hold=zero_order",
                  "stage1.angle_hold=zero_order", "stage2.theta_hold=zero_order",
                  "stage2.torque_hold=zero_order"}},
                {{"stage1.equilibrated=false", "stage1.normalized=false",
                  "stage2.equilibrated=false", "stage2.normalized=false"}}},
               {"motor.pole_pairs=4"});
}

TEST(CommandVariants, chirp_runs_in_every_choice_of_its_keys) {
  TempDir dir;
  const std::size_t rows = 4000;  // 20 s at 200 Hz
  const std::string in = record(dir, "chirp.csv", "t,y", rows, [](std::size_t k) {
    const double t = 0.01 + double(k) / 200.0;
    return std::array{t, 2.0 * std::sin(3.0 * std::pow(t, 1.5) + 0.4)};
  });
  run_variants("chirp", in, rows, "",
               {{{}},
                {{"estimator.preset=paper"}},
                {{"estimator.clock=tau"}},
                {{"estimator.refine=none"}},
                {{"estimator.normalized=false"}},
                {{"estimator.nodes=2"}},
                {{"estimator.decorrelate=false"}}},
               {"signal.n=1.5"});
}

TEST(CommandVariants, timevarying_runs_in_every_choice_of_its_keys) {
  TempDir dir;
  // y' = a(t) y + b(t) u with a = -1 - 0.1 t, b = 2 + 0.2 t, integrated by RK4 at 1 kHz.
  auto u = [](double t) { return std::sin(2 * t) + 0.5 * std::sin(5 * t); };
  auto f = [&](double t, double y) { return (-1 - 0.1 * t) * y + (2 + 0.2 * t) * u(t); };
  const std::size_t rows = 5000;  // 5 s at 1 kHz
  const double h = 1e-3;
  double y = 0.5;
  const std::string in = record(dir, "plant.csv", "t,y,u", rows, [&](std::size_t k) {
    const double t = h * double(k);
    const std::array row{t, y, u(t)};
    const double k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                 k4 = f(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    return row;
  });
  const std::string polynomial = dir.write("polynomial.toml", R"toml(
[[parameter]]
name = "a"
regressor = "y"
degree = 1
[[parameter]]
name = "b"
regressor = "u"
degree = 1
)toml");
  run_variants("timevarying", in, rows, polynomial,
               {{{}},
                {{"estimator.preset=paper"}},
                {{"estimator.extension=none", "estimator.refine=none"}},
                {{"estimator.extension=normal_equations", "estimator.refine=none"}},
                {{"estimator.refine=none"}},
                {{"estimator.normalization=peak"}},
                {{"estimator.normalized=false"}},
                {{"estimator.initial_error=false"}}});
  const std::string others = dir.write("generators.toml", R"toml(
[model]
held = ["u"]
[[parameter]]
name = "a"
regressor = "y"
generator = "sinusoid"
omega = 0.5
[[parameter]]
name = "b"
regressor = "u"
generator = "exponential"
rate = 0.1
offset = false
)toml");
  run_variants("timevarying", in, rows, others, {{{}}, {{"estimator.preset=paper"}}});
}

}  // namespace

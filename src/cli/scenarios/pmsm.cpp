// Scenario `pmsm`: [Pyrkin2023]'s simulation (scenarios/pmsm.toml). The paper's motor under
// field-oriented control (PI speed and current loops, i_d* = a sin(w t) injection, speed
// reference, load step), measurement noise and voltage scale, sampled by the drive simulator
// (include/drem/sim/pmsm_drive.hpp), and the PMSM estimator on the samples. Figures: the paper's
// figure (speed; norms of both stages' errors, log scale) and the relative error of each estimate.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "compare_records.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/sim/pmsm_drive.hpp"
#include "models/pmsm.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

const std::vector<ConfigKey>& scenario_keys() {
  static std::vector<std::string> storage;
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k = {
        {"duration", "number", "1.0", "simulated time [s]"},
        {"rate", "number", "100000", "control and sampling rate [Hz]"},
        {"every", "integer", "10", "write every N-th sample (the estimator sees all of them)"},
        {"motor.R", "number", "8.875", "stator resistance [Ohm]"},
        {"motor.L", "number", "0.04003", "stator inductance [H]"},
        {"motor.lambda_m", "number", "0.2086", "magnet flux linkage [Wb]"},
        {"motor.pole_pairs", "integer", "5", "pole pairs"},
        {"motor.j", "number", "6e-5", "rotor inertia [kg m^2]"},
        {"motor.f", "number", "0.05", "viscous friction [N m s]"},
        {"control.speed_kp", "number", "0.0528", "speed PI kp [A s/rad]"},
        {"control.speed_ki", "number", "23.6871", "speed PI ki [A/rad]"},
        {"control.current_kp", "number", "0.1601", "current PI kp [V/A]"},
        {"control.current_ki", "number", "35.5", "current PI ki [V/(A s)]"},
        {"control.decoupling", "boolean", "false", "dq decoupling feed-forward"},
        {"control.speed_reference", "number", "15", "speed reference [rad/s]"},
        {"control.injection_amplitude", "number", "0.5", "i_d* = a sin(w t): a [A]"},
        {"control.injection_frequency", "number", "50", "w [rad/s]"},
        {"load.torque", "number", "0.1", "load torque [N m]"},
        {"load.time", "number", "0.1", "applied from [s]"},
        {"noise.current", "number", "0.05", "uniform noise +-a on each current [A]"},
        {"noise.voltage", "number", "0.1", "uniform noise +-b on each voltage [V]"},
        {"noise.voltage_scale", "number", "0.99", "the estimator sees s u"},
        {"noise.seed", "integer", "1", "seed of the noise"},
        {"angle_wrapped", "boolean", "false", "report the angle wrapped to [0, 2 pi)"},
    };
    for (const auto& e : pmsm_keys::prefixed("estimator.", storage)) k.push_back(e);
    return k;
  }();
  return keys;
}

constexpr const char* kNames[6] = {"R", "L", "lambda_m", "j", "f", "tau_L"};

class PmsmScenario final : public Simulation {
 public:
  PmsmScenario(dremlib::sim::DriveConfig drive, dremlib::pmsm::Config<double> est, double duration,
               long every, double load)
      : drive_(std::move(drive)), est_(est), duration_(duration), every_(every), load_(load) {}

  std::vector<std::string> columns() const override {
    std::vector<std::string> c = {"omega", "omega_ref"};
    for (const char* n : kNames) {
      c.push_back(std::string(n) + "_true");
      c.push_back(n);
    }
    for (const char* n : {"eta1_error", "eta2_error", "stage1_w", "stage2_w", "stage1_converged",
                          "stage2_converged"}) {
      c.push_back(n);
    }
    return c;
  }

  std::vector<ParameterSpec> parameters() const override {
    std::vector<ParameterSpec> p;
    for (const char* n : kNames) {
      ParameterSpec s{.name = n, .true_column = std::string(n) + "_true", .estimate_column = n};
      if (std::string(n) == "tau_L") s.scale = std::abs(load_);  // the true load starts at 0
      p.push_back(s);
    }
    return p;
  }

  std::vector<Figure> figures() const override {
    Figure paper{.file = "pmsm_paper_figure.png",
                 .title = "Speed and the norms of the estimation errors (the paper's figure)"};
    paper.panels.push_back(
        {.ylabel = "speed [rad/s]",
         .series = {{.column = "omega_ref", .label = "reference", .style = "truth"},
                    {.column = "omega", .label = "omega", .style = "signal"}}});
    paper.panels.push_back(
        {.ylabel = "|eta1_hat - eta1|",
         .log_y = true,
         .series = {{.column = "eta1_error", .label = "(R, L, lambda_m)", .style = "error"}}});
    paper.panels.push_back(
        {.ylabel = "|eta2_hat - eta2|",
         .log_y = true,
         .series = {{.column = "eta2_error", .label = "(j, f, tau_L)", .style = "error"}}});
    Figure rel{.file = "pmsm_relative_errors.png", .title = "Relative error of each estimate"};
    Panel p1{.ylabel = "relative error", .log_y = true};
    Panel p2{.ylabel = "relative error", .log_y = true};
    for (int i = 0; i < 6; ++i) {
      Series s{.column = kNames[i],
               .label = kNames[i],
               .style = "error",
               .minus = std::string(kNames[i]) + "_true",
               .relative = true};
      (i < 3 ? p1 : p2).series.push_back(s);
    }
    rel.panels = {p1, p2};
    return {paper, rel};
  }

  std::shared_ptr<ComparisonRecord> record_comparison(bool noise_free) const override {
    return record_pmsm(drive_, est_, duration_, load_, noise_free);
  }

  void run(RowSink& sink) override {
    dremlib::sim::PmsmDrive drive(drive_);
    dremlib::pmsm::Estimator<double> est(est_);
    const auto& m = drive_.motor;
    std::vector<double> row(columns().size());
    long k = 0;
    const long n = std::lround(duration_ * drive_.control_rate);
    while (k <= n) {
      const dremlib::sim::DriveSample s = drive.step();
      const auto& e = est.update({s.t, s.theta, s.i_alpha, s.i_beta, s.u_alpha, s.u_beta});
      if (k % every_ == 0 || k == n) {
        const double truth[6] = {m.R, m.L, m.lambda_m, m.j, m.f, s.truth.tau_L};
        const double value[6] = {e.R, e.L, e.lambda_m, e.j, e.f, e.tau_L};
        std::size_t c = 0;
        row[c++] = s.truth.omega;
        row[c++] = s.control.omega_ref;
        for (int i = 0; i < 6; ++i) {
          row[c++] = truth[i];
          row[c++] = value[i];
        }
        // The paper's norms; for stage 2 against the load once applied (constant, as estimated).
        const double e2[3] = {e.j - m.j, e.f - m.f, e.tau_L - load_};
        row[c++] = std::sqrt((e.R - m.R) * (e.R - m.R) + (e.L - m.L) * (e.L - m.L) +
                             (e.lambda_m - m.lambda_m) * (e.lambda_m - m.lambda_m));
        row[c++] = std::sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
        row[c++] = e.stage1.w;
        row[c++] = e.stage2.w;
        row[c++] = e.stage1.converged ? 1.0 : 0.0;
        row[c++] = e.stage2.converged ? 1.0 : 0.0;
        sink.row(s.t, row);
      }
      ++k;
    }
  }

 private:
  dremlib::sim::DriveConfig drive_;
  dremlib::pmsm::Config<double> est_;
  double duration_;
  long every_;
  double load_;
};

std::unique_ptr<Simulation> make_pmsm_scenario(ConfigReader& r) {
  const double duration = r.get("duration", 1.0);
  const double rate = r.get("rate", 100e3);
  const auto every = r.get<std::int64_t>("every", 10);
  if (!(duration > 0 && std::isfinite(duration))) {
    r.fail("duration", "must be positive, got " + format_number(duration));
  }
  if (!(rate > 0 && std::isfinite(rate))) {
    r.fail("rate", "must be positive, got " + format_number(rate));
  }
  if (every < 1) r.fail("every", "must be at least 1, got " + std::to_string(every));

  dremlib::sim::DriveConfig d = dremlib::sim::DriveConfig::paper();
  d.control_rate = rate;
  auto& m = d.motor;
  m.R = r.get("motor.R", m.R);
  m.L = r.get("motor.L", m.L);
  m.lambda_m = r.get("motor.lambda_m", m.lambda_m);
  m.pole_pairs = r.get("motor.pole_pairs", m.pole_pairs);
  m.j = r.get("motor.j", m.j);
  m.f = r.get("motor.f", m.f);
  d.foc.speed.kp = r.get("control.speed_kp", d.foc.speed.kp);
  d.foc.speed.ki = r.get("control.speed_ki", d.foc.speed.ki);
  d.foc.current.kp = r.get("control.current_kp", d.foc.current.kp);
  d.foc.current.ki = r.get("control.current_ki", d.foc.current.ki);
  d.foc.decoupling = r.get("control.decoupling", d.foc.decoupling);
  const double w_ref = r.get("control.speed_reference", 15.0);
  const double a = r.get("control.injection_amplitude", 0.5);
  const double w_inj = r.get("control.injection_frequency", 50.0);
  d.foc.speed_reference = [w_ref](double) { return w_ref; };
  d.foc.d_current_reference = [a, w_inj](double t) { return a * std::sin(w_inj * t); };
  const double load = r.get("load.torque", 0.1);
  const double load_time = r.get("load.time", 0.1);
  d.load_torque = [load, load_time](double t) { return t >= load_time ? load : 0.0; };
  d.noise.current = r.get("noise.current", d.noise.current);
  d.noise.voltage = r.get("noise.voltage", d.noise.voltage);
  d.noise.voltage_scale = r.get("noise.voltage_scale", d.noise.voltage_scale);
  d.noise.seed = static_cast<std::uint64_t>(r.get<std::int64_t>("noise.seed", 1));
  d.wrap_angle = r.get("angle_wrapped", false);
  const auto problems = d.validate();
  if (!problems.empty()) {
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "; ") + p;
    r.fail("motor", text);
  }
  const auto est = pmsm_keys::read(r, "estimator.", m.pole_pairs);
  return std::make_unique<PmsmScenario>(std::move(d), est, duration, long(every), load);
}

}  // namespace

const ScenarioAdapter& pmsm_scenario() {
  static const ScenarioAdapter adapter{
      .name = "pmsm",
      .summary = "[Pyrkin2023]'s PMSM drive under FOC, noise, and the two-stage estimator",
      .keys = scenario_keys(),
      .make = make_pmsm_scenario,
  };
  return adapter;
}

}  // namespace dremcli

// Scenario `pmsm`: [Pyrkin2023]'s simulation (scenarios/pmsm.toml). The paper's motor under
// field-oriented control (PI speed and current loops, i_d* = a sin(w t) injection, speed
// reference, load step), measurement noise and voltage scale, sampled by the drive simulator
// (include/drem/sim/pmsm_drive.hpp), and the PMSM estimator on the samples. The motor may have
// Coulomb friction (motor.f_c, motor.f_s) and the speed reference a sinusoid that reverses it, for
// the estimator's stage2.friction = "coulomb" or "asymmetric"; the truth and estimate columns are
// then those of stage 2's friction model. Figures: the paper's figure (speed; norms of both
// stages' errors, log scale) and the relative error of each estimate.
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compare_records.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/sim/pmsm_drive.hpp"
#include "key_table.hpp"
#include "models/columns.hpp"
#include "models/pmsm.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

namespace sim = dremlib::sim;

// What the scenario runs besides the estimator: the paper's drive (sim::DriveConfig::paper()),
// its references and load step as numbers (the library's defaults, sim::FocConfig and
// sim::DriveConfig), the simulated time and how much of it is written.
struct PmsmRun {
  sim::DriveConfig drive = sim::DriveConfig::paper();
  double duration = 1.0;
  std::int64_t every = 10;
  double speed_reference = sim::FocConfig::paper_speed_reference;
  double speed_amplitude = 0.0;  // w* = speed_reference + a sin(w t): a [rad/s]
  double speed_frequency = 5.0;  // w [rad/s]
  double injection_amplitude = sim::FocConfig::paper_injection_amplitude;
  double injection_frequency = sim::FocConfig::paper_injection_frequency;
  double load_torque = sim::DriveConfig::paper_load_torque;
  double load_time = sim::DriveConfig::paper_load_time;
};

// A number of the run.
Key<PmsmRun> number(std::string key, std::string help, double& (*field)(PmsmRun&)) {
  return {std::move(key), "number", std::move(help), "", "", key_io::value<PmsmRun, double>(field)};
}

// An inductance of the motor that defaults to motor.L.
Key<PmsmRun> inductance(std::string key, std::string help,
                        std::optional<double> dremlib::sim::MotorParams::*field) {
  return {std::move(key),
          "number",
          std::move(help),
          "",
          "",
          {[field](ConfigReader& r, const std::string& k, PmsmRun& run) {
             if (const auto v = r.find<double>(k)) run.drive.motor.*field = *v;
           },
           [field](const PmsmRun& run) {
             const auto& v = run.drive.motor.*field;
             return v ? key_io::show_number(*v) : std::string("motor.L");
           },
           ""}};
}

// The scenario's own keys, one table (key_table.hpp): the defaults are PmsmRun{}'s.
const KeyTable<PmsmRun>& run_table() {
  namespace io = key_io;
  using R = PmsmRun;
  static const KeyTable<R> t(
      {
          number("duration", "simulated time [s]", [](R& r) -> double& { return r.duration; }),
          number("rate", "control and sampling rate [Hz]",
                 [](R& r) -> double& { return r.drive.control_rate; }),
          {"every", "integer", "write every N-th sample (the estimator sees all of them)", "", "",
           io::value<R, std::int64_t>([](R& r) -> std::int64_t& { return r.every; })},
          number("motor.R", "stator resistance [Ohm]",
                 [](R& r) -> double& { return r.drive.motor.R; }),
          number("motor.L", "stator inductance [H]",
                 [](R& r) -> double& { return r.drive.motor.L; }),
          inductance("motor.Ld", "d-axis inductance [H] (a salient motor: Ld != Lq)",
                     &dremlib::sim::MotorParams::L_d),
          inductance("motor.Lq", "q-axis inductance [H]", &dremlib::sim::MotorParams::L_q),
          number("motor.lambda_m", "magnet flux linkage [Wb]",
                 [](R& r) -> double& { return r.drive.motor.lambda_m; }),
          {"motor.pole_pairs", "integer", "pole pairs", "", "",
           io::value<R, int>([](R& r) -> int& { return r.drive.motor.pole_pairs; })},
          {"motor.clarke", "string",
           "power (the torque n_p i^T J lambda of the alpha-beta quantities, the paper's) or "
           "amplitude (a three-phase motor in amplitude-invariant alpha-beta: 3/2 of it)",
           "", "",
           io::choice<R, double>([](R& r) -> double& { return r.drive.motor.torque_factor; },
                                 {{"power", 1.0}, {"amplitude", 1.5}})},
          number("motor.R_drift", "R(t) = R (1 + R_drift g(t)): the relative change of R",
                 [](R& r) -> double& { return r.drive.motor.R_drift; }),
          number("motor.lambda_m_drift", "lambda_m(t) = lambda_m (1 + lambda_m_drift g(t))",
                 [](R& r) -> double& { return r.drive.motor.lambda_m_drift; }),
          {"motor.drift_shape", "string",
           "g(t): linear (t / drift_time) or first_order (1 - exp(-t / drift_time))", "", "",
           io::choice<R, bool>([](R& r) -> bool& { return r.drive.motor.drift_first_order; },
                               {{"linear", false}, {"first_order", true}})},
          number("motor.drift_time", "[s]: the linear drift's duration, or the time constant",
                 [](R& r) -> double& { return r.drive.motor.drift_time; }),
          number("motor.j", "rotor inertia [kg m^2]",
                 [](R& r) -> double& { return r.drive.motor.j; }),
          number("motor.f", "viscous friction [N m s]",
                 [](R& r) -> double& { return r.drive.motor.f; }),
          number("motor.f_c",
                 "Coulomb friction [N m] (stuck at zero speed while |T - tau_L| <= f_s)",
                 [](R& r) -> double& { return r.drive.motor.f_c; }),
          {"motor.f_s",
           "number",
           "static (breakaway) friction [N m], >= motor.f_c",
           "",
           "",
           {[](ConfigReader& r, const std::string& key, R& run) {
              if (const auto v = r.find<double>(key)) run.drive.motor.f_s = *v;
            },
            [](const R& run) {
              const auto& f_s = run.drive.motor.f_s;
              return f_s ? io::show_number(*f_s) : std::string("motor.f_c");
            },
            ""}},
          number("control.speed_kp", "speed PI kp [A s/rad]",
                 [](R& r) -> double& { return r.drive.foc.speed.kp; }),
          number("control.speed_ki", "speed PI ki [A/rad]",
                 [](R& r) -> double& { return r.drive.foc.speed.ki; }),
          number("control.current_kp", "current PI kp [V/A]",
                 [](R& r) -> double& { return r.drive.foc.current.kp; }),
          number("control.current_ki", "current PI ki [V/(A s)]",
                 [](R& r) -> double& { return r.drive.foc.current.ki; }),
          number("control.current_limit", "limit on |i_q*| [A] (inf: none)",
                 [](R& r) -> double& { return r.drive.foc.current_limit; }),
          number("control.voltage_limit", "limit on |u_dq| [V] (inf: none)",
                 [](R& r) -> double& { return r.drive.foc.voltage_limit; }),
          {"control.decoupling", "boolean", "dq decoupling feed-forward", "", "",
           io::value<R, bool>([](R& r) -> bool& { return r.drive.foc.decoupling; })},
          number("control.speed_reference", "speed reference [rad/s]",
                 [](R& r) -> double& { return r.speed_reference; }),
          number("control.speed_amplitude",
                 "w* = speed_reference + a sin(w t): a [rad/s] (above speed_reference: reverses)",
                 [](R& r) -> double& { return r.speed_amplitude; }),
          number("control.speed_frequency", "w [rad/s]",
                 [](R& r) -> double& { return r.speed_frequency; }),
          number("control.injection_amplitude", "i_d* = a sin(w t): a [A]",
                 [](R& r) -> double& { return r.injection_amplitude; }),
          number("control.injection_frequency", "w [rad/s]",
                 [](R& r) -> double& { return r.injection_frequency; }),
          number("load.torque", "load torque [N m]", [](R& r) -> double& { return r.load_torque; }),
          number("load.time", "applied from [s]", [](R& r) -> double& { return r.load_time; }),
          number("noise.current", "uniform noise +-a on each current [A]",
                 [](R& r) -> double& { return r.drive.noise.current; }),
          number("noise.voltage", "uniform noise +-b on each voltage [V]",
                 [](R& r) -> double& { return r.drive.noise.voltage; }),
          number("noise.voltage_scale", "the estimator sees s u",
                 [](R& r) -> double& { return r.drive.noise.voltage_scale; }),
          {"noise.seed", "integer", "seed of the noise", "", "",
           io::seed<R>([](R& r) -> std::uint64_t& { return r.drive.noise.seed; })},
          number("drive.vdc", "DC-link voltage [V] (for drive.dead_time)",
                 [](R& r) -> double& { return r.drive.drive.vdc; }),
          number("drive.dead_time",
                 "inverter dead time [s]: each phase off by -sign(i) vdc dead_time / T_pwm",
                 [](R& r) -> double& { return r.drive.drive.dead_time; }),
          {"drive.delay_periods", "integer",
           "control periods from the command to the applied voltage (the log has the command)", "",
           "", io::value<R, int>([](R& r) -> int& { return r.drive.drive.delay_periods; })},
          {"drive.encoder_counts", "integer",
           "incremental encoder counts per revolution (0: exact)", "", "",
           io::value<R, long>([](R& r) -> long& { return r.drive.drive.encoder_counts; })},
          number("drive.encoder_offset", "the encoder's zero to the d-axis [electrical rad]",
                 [](R& r) -> double& { return r.drive.drive.encoder_offset; }),
          number("drive.current_offset", "offset of phase a's current sensor [A]",
                 [](R& r) -> double& { return r.drive.drive.current_offset; }),
          number("drive.current_gain_error", "relative gain error of the current sensors",
                 [](R& r) -> double& { return r.drive.drive.current_gain_error; }),
          {"drive.adc_bits", "integer", "current ADC resolution [bits] (0: none)", "", "",
           io::value<R, int>([](R& r) -> int& { return r.drive.drive.adc_bits; })},
          number("drive.adc_range", "the current ADC's full scale +-range [A]",
                 [](R& r) -> double& { return r.drive.drive.adc_range; }),
          {"angle_wrapped", "boolean", "report the angle wrapped to [0, 2 pi)", "", "",
           io::value<R, bool>([](R& r) -> bool& { return r.drive.wrap_angle; })},
      },
      R{});
  return t;
}

// The scenario's keys, then the estimator's under "estimator." (as `drem estimate pmsm`).
const std::vector<ConfigKey>& scenario_keys() {
  static std::vector<std::string> storage;
  static const std::vector<ConfigKey> keys =
      joined(run_table().docs(), pmsm_keys::prefixed("estimator.", storage));
  return keys;
}

// The estimated parameters: stage 1's, then stage 2's friction model's (columns.hpp).
std::vector<std::string> parameter_names(dremlib::mechanical::Friction friction, bool salient) {
  std::vector<std::string> n = columns::stage1_parameters(salient);
  for (auto& p : columns::stage2_parameters(friction)) n.push_back(std::move(p));
  return n;
}

class PmsmScenario final : public Simulation {
 public:
  PmsmScenario(dremlib::sim::DriveConfig drive, dremlib::pmsm::Config<double> est, double duration,
               long every, double load)
      : drive_(std::move(drive)),
        est_(est),
        duration_(duration),
        every_(every),
        load_(load),
        names_(parameter_names(est.stage2.friction, est.salient)),
        first2_(est.salient ? 4 : 3) {}

  std::vector<std::string> columns() const override {
    std::vector<std::string> c = {"omega", "omega_ref"};
    for (const auto& n : names_) {
      c.push_back(n + "_true");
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
    for (const auto& n : names_) {
      ParameterSpec s{.name = n, .true_column = n + "_true", .estimate_column = n};
      if (n == "tau_L") s.scale = std::abs(load_);           // the true load starts at 0
      if (n == "f_c" && drive_.motor.f_c == 0) s.scale = 1;  // absolute [N m]
      p.push_back(s);
    }
    return p;
  }

  std::vector<Figure> figures() const override {
    Figure paper{
        .file = "pmsm_paper_figure.png",
        .title = est_.salient
                     ? "Speed and the norms of the estimation errors (the paper's figure "
                       "for a salient motor)"
                     : "Speed and the norms of the estimation errors (the paper's figure)"};
    paper.panels.push_back(
        {.ylabel = "speed [rad/s]",
         .series = {{.column = "omega_ref", .label = "reference", .style = "truth"},
                    {.column = "omega", .label = "omega", .style = "signal"}}});
    paper.panels.push_back(
        {.ylabel = "|eta1_hat - eta1|",
         .log_y = true,
         .series = {{.column = "eta1_error",
                     .label = est_.salient ? "(R, Ld, Lq, lambda_m)" : "(R, L, lambda_m)",
                     .style = "error"}}});
    paper.panels.push_back(
        {.ylabel = "|eta2_hat - eta2|",
         .log_y = true,
         .series = {{.column = "eta2_error", .label = "(j, f, tau_L)", .style = "error"}}});
    Figure rel{.file = "pmsm_relative_errors.png", .title = "Relative error of each estimate"};
    Panel p1{.ylabel = "relative error", .log_y = true};
    Panel p2{.ylabel = "relative error", .log_y = true};
    for (std::size_t i = 0; i < names_.size(); ++i) {
      const std::string& n = names_[i];
      Series s{.column = n,
               .label = n,
               .style = "error",
               .minus = n + "_true",
               .relative = !(n == "f_c" && drive_.motor.f_c == 0)};
      (i < first2_ ? p1 : p2).series.push_back(s);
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
    const auto friction = est_.stage2.friction;
    const std::size_t np = names_.size();
    std::vector<double> row(columns().size()), truth(np), value(np);
    // The true stage 2 as the estimate reads it (columns::parameters_row): one viscous f is both
    // directions'.
    struct {
      double j, f, f_pos, f_neg, f_c, tau_L;
    } stage2{m.j, m.f, m.f, m.f, m.f_c, 0.0};
    const bool salient = est_.salient;
    std::size_t t1 = 0;
    truth[t1++] = m.R;
    if (salient) {
      truth[t1++] = m.ld();
      truth[t1++] = m.lq();
    } else {
      truth[t1++] = m.L;
    }
    truth[t1++] = m.lambda_m;
    long k = 0;
    const long n = std::lround(duration_ * drive_.control_rate);
    while (k <= n) {
      const dremlib::sim::DriveSample s = drive.step();
      const auto& e = est.update({s.t, s.theta, s.i_alpha, s.i_beta, s.u_alpha, s.u_beta});
      if (k % every_ == 0 || k == n) {
        stage2.tau_L = s.truth.tau_L;
        truth[0] = s.truth.R;  // R and lambda_m at t_k (motor.R_drift, motor.lambda_m_drift)
        truth[t1 - 1] = s.truth.lambda_m;
        columns::parameters_row(stage2, friction, truth, t1);
        const std::size_t v = columns::stage1_row(e, salient, value, 0);
        columns::parameters_row(e, friction, value, v);
        std::size_t c = 0;
        row[c++] = s.truth.omega;
        row[c++] = s.control.omega_ref;
        for (std::size_t i = 0; i < np; ++i) {
          row[c++] = truth[i];
          row[c++] = value[i];
        }
        // The paper's norms; for stage 2 against the load once applied (constant, as estimated).
        const double e2[3] = {e.j - m.j, e.f - m.f, e.tau_L - load_};
        double e1 = 0;  // the norm of stage 1's error
        for (std::size_t i = 0; i < t1; ++i) e1 += (value[i] - truth[i]) * (value[i] - truth[i]);
        row[c++] = std::sqrt(e1);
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
  std::vector<std::string> names_;
  std::size_t first2_;  // the first of stage 2's parameters in names_
};

std::unique_ptr<Simulation> make_pmsm_scenario(ConfigReader& r) {
  PmsmRun run;
  run_table().read(r, "", run);
  const double duration = run.duration;
  const double rate = run.drive.control_rate;
  const std::int64_t every = run.every;
  if (!(duration > 0 && std::isfinite(duration))) {
    r.fail("duration", "must be positive, got " + format_number(duration));
  }
  if (!(rate > 0 && std::isfinite(rate))) {
    r.fail("rate", "must be positive, got " + format_number(rate));
  }
  if (every < 1) r.fail("every", "must be at least 1, got " + std::to_string(every));

  sim::DriveConfig d = run.drive;
  const auto& m = d.motor;
  const double w_ref = run.speed_reference;
  const double a_w = run.speed_amplitude;
  const double w_w = run.speed_frequency;
  const double a = run.injection_amplitude;
  const double w_inj = run.injection_frequency;
  if (!(std::isfinite(a_w) && std::isfinite(w_w))) {
    r.fail("control.speed_amplitude", "and control.speed_frequency must be finite");
  }
  if (a_w == 0) {
    d.foc.speed_reference = [w_ref](double) { return w_ref; };
  } else {
    d.foc.speed_reference = [w_ref, a_w, w_w](double t) { return w_ref + a_w * std::sin(w_w * t); };
  }
  d.foc.d_current_reference = [a, w_inj](double t) { return a * std::sin(w_inj * t); };
  const double load = run.load_torque;
  const double load_time = run.load_time;
  d.load_torque = [load, load_time](double t) { return t >= load_time ? load : 0.0; };
  const auto problems = d.validate();
  if (!problems.empty()) {
    // Named by the first problem's field where it is a key of the scenario's (drive.delay_periods,
    // motor.drift_time), else by the motor's table.
    std::string text;
    for (const auto& p : problems) text += (text.empty() ? "" : "; ") + p;
    const std::string field = problems.front().substr(0, problems.front().find(' '));
    const bool is_key = field.starts_with("drive.") || field.starts_with("motor.R") ||
                        field.starts_with("motor.lambda_m") || field.starts_with("motor.drift");
    r.fail(is_key ? field : std::string("motor"), text);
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

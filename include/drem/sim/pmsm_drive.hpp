// Closed-loop PMSM drive: the motor (pmsm_plant.hpp), a digital FOC (foc.hpp) and an inverter
// that holds the voltage between control instants, with measurement noise as the estimator sees it.
//
// The paper's simulation ([Pyrkin2023], simulation section) and its independent reference
// figures ([Ref-Pyrkin2023]; docs/references.md).
//
// Timing (zero-order hold, as a PWM inverter):
//     t_k = k / f_c,  k = 0, 1, 2, ...
//     at t_k: measure x(t_k); run the controller; u(t) = u_k for t in [t_k, t_{k+1})
//     on [t_k, t_{k+1}]: integrate the plant with u_k and tau_L(t) by adaptive Dormand-Prince 5(4)
//                        (Boost.Odeint runge_kutta_dopri5, restarted every interval; see
//                        adaptive_integrator.hpp), tolerances abs/rel 1e-10 by default.
// tau_L(t) is evaluated at the integration times; at the interval end it is taken from the left,
// so a load step on the control grid (the paper's step at 0.1 s) costs nothing, and one elsewhere
// is resolved by the step-size control.
// A motor with Coulomb friction (MotorParams::f_c, f_s; pmsm_plant.hpp) is integrated with the
// friction's slip direction held and switched at the instants the integrator locates
// (AdaptiveIntegrator::integrate_until, to adjacent doubles): where the speed reaches zero the
// rotor sticks if |T - tau_L| <= f_s and slips on at once the way of T - tau_L otherwise; stuck, it
// breaks away where |T - tau_L| reaches f_s (Karnopp's rule, as sim/axis.hpp). Without Coulomb
// friction (f_c = f_s = 0, the default) the plant and its integration are the paper's, unchanged.
//
// One DriveSample per control instant t_k, with the sampling convention of every estimator here:
//     theta, i_alpha, i_beta  the plant state AT t_k (noise added, angle wrapped if asked)
//     u_alpha, u_beta         the voltage APPLIED OVER [t_k, t_{k+1}), as the estimator sees it
// Measurement model ([Pyrkin2023]: a = 0.05 A, b = 0.1 V, s = 0.99):
//     i_meas = i(t_k) + n_i,             n_i ~ U(-a, a) per component
//     u_meas = s u_k + n_u,              n_u ~ U(-b, b) per component
//     theta_meas = theta(t_k)            (or theta(t_k) mod 2 pi in [0, 2 pi), an encoder)
// drawn from a seeded std::mt19937_64 (noise.hpp) in the order i_alpha, i_beta, u_alpha, u_beta,
// four draws per instant, so runs are reproducible. The controller reads the measured currents by
// default (CurrentFeedback::kTrue to give it the truth) and the true speed by default
// (SpeedFeedback::kAngleDifference: the backward difference of the measured angle, 0 at k = 0).
//
// Units: s, rad (mechanical), rad/s, A, V, N m. Host only (std::function, exceptions), though
// step() allocates nothing after construction (tests/sim/test_drive_no_allocation.cpp).
//
// Use:
//     dremlib::sim::PmsmDrive drive(dremlib::sim::DriveConfig::paper());
//     while (drive.t() < 1.0) { const auto s = drive.step(); /* s.t, s.theta, s.i_alpha, ... */ }
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "drem/models/pmsm/dead_time.hpp"
#include "drem/sim/adaptive_integrator.hpp"
#include "drem/sim/clarke_park.hpp"
#include "drem/sim/foc.hpp"
#include "drem/sim/noise.hpp"
#include "drem/sim/pmsm_plant.hpp"

namespace dremlib::sim {

enum class CurrentFeedback {
  kMeasured,  ///< the controller reads the noisy measured currents (a real drive)
  kTrue,      ///< the controller reads the true currents
};

enum class SpeedFeedback {
  kTrue,             ///< the controller reads the true speed
  kAngleDifference,  ///< (theta_k - theta_{k-1}) f_c from the measured angle
};

/// Uniform measurement noise and the systematic voltage error the estimator sees.
struct MeasurementNoise {
  double current = 0.0;        ///< amplitude a of U(-a, a) on each current [A]
  double voltage = 0.0;        ///< amplitude b of U(-b, b) on each reported voltage [V]
  double voltage_scale = 1.0;  ///< s in u_meas = s u + n_u
  std::uint64_t seed = 1;      ///< seed of the std::mt19937_64

  /// The paper's noise: +-0.05 A, +-0.1 V, voltage scaled by 0.99.
  static MeasurementNoise paper() { return {0.05, 0.1, 0.99, 1}; }

  /// Problems, one line each, naming the field ("current must ..."); empty when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    if (!(std::isfinite(current) && current >= 0.0)) {
      problems.push_back("current must be finite and >= 0");
    }
    if (!(std::isfinite(voltage) && voltage >= 0.0)) {
      problems.push_back("voltage must be finite and >= 0");
    }
    if (!std::isfinite(voltage_scale)) problems.push_back("voltage_scale not finite");
    return problems;
  }
};

/// The drive's own imperfections, each off by default (docs/pmsm.md has the error each causes).
/// With all off the drive is the ideal one above, bit for bit.
///   dead time:  each phase's applied voltage is off by -sign(i_x) vdc dead_time / T_pwm (the
///               PWM period T_pwm is the control period), x = a, b, c of the amplitude-invariant
///               Clarke transform, the sign of the current at t_k;
///   delay:      the voltage applied over [t_k, t_{k+1}) is the command of t_{k - delay_periods}
///               (0 before the first); the estimator is told the command, as a drive logs it;
///   encoder:    theta_meas = floor(theta N / 2 pi) 2 pi / N + encoder_offset / n_p (N counts per
///               revolution; the offset of its zero to the d-axis in electrical rad);
///   current sensors on phases a and b: i_x,meas = (1 + current_gain_error) (i_x + offset_x),
///               offset_a = current_offset, offset_b = 0, quantised to 2 adc_range / 2^adc_bits
///               (noise.current added before them); i_alpha = i_a, i_beta = (i_a + 2 i_b) / sqrt 3.
struct DriveImperfections {
  static constexpr int max_delay = 8;
  double vdc = 0.0;                 ///< DC-link voltage [V] (the dead time's voltage error)
  double dead_time = 0.0;           ///< inverter dead time [s]
  int delay_periods = 0;            ///< periods from command to applied voltage, 0..max_delay
  long encoder_counts = 0;          ///< counts per revolution (0: the exact angle)
  double encoder_offset = 0.0;      ///< the encoder's zero to the d-axis [electrical rad]
  double current_offset = 0.0;      ///< offset of phase a's current sensor [A]
  double current_gain_error = 0.0;  ///< relative gain error of both current sensors
  int adc_bits = 0;                 ///< current ADC resolution (0: none)
  double adc_range = 0.0;           ///< the current ADC's full scale +-adc_range [A]

  bool dead_time_on() const { return dead_time > 0.0 && vdc > 0.0; }
  bool sensors_on() const {
    return current_offset != 0.0 || current_gain_error != 0.0 || adc_bits > 0;
  }

  /// Problems, one line each, naming the field; empty when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    const auto nonnegative = [&problems](double v, const char* name) {
      if (!(std::isfinite(v) && v >= 0.0)) problems.push_back(std::string(name) + " must be >= 0");
    };
    nonnegative(vdc, "vdc");
    nonnegative(dead_time, "dead_time");
    if (delay_periods < 0 || delay_periods > max_delay) {
      problems.push_back("delay_periods must be 0 to " + std::to_string(max_delay));
    }
    if (encoder_counts < 0) problems.push_back("encoder_counts must be >= 0");
    if (!std::isfinite(encoder_offset)) problems.push_back("encoder_offset must be finite");
    if (!std::isfinite(current_offset)) problems.push_back("current_offset must be finite");
    if (!(std::isfinite(current_gain_error) && current_gain_error > -1.0)) {
      problems.push_back("current_gain_error must be finite and > -1");
    }
    if (adc_bits < 0 || adc_bits > 32) problems.push_back("adc_bits must be 0 to 32");
    if (adc_bits > 0 && !(std::isfinite(adc_range) && adc_range > 0.0)) {
      problems.push_back("adc_range must be > 0 with adc_bits");
    }
    return problems;
  }
};

struct DriveConfig {
  MotorParams motor;  ///< the true motor
  FocConfig foc;      ///< controller gains, references, limits
  /// Motor parameters the controller believes (n_p; L, lam_m for decoupling); default: motor.
  std::optional<MotorParams> controller_model;
  double control_rate = 20e3;  ///< f_c [Hz]: controller, inverter update and sampling rate
  /// The paper's load step: 0.1 N m from t = 0.1 s.
  static constexpr double paper_load_torque = 0.1;  ///< [N m]
  static constexpr double paper_load_time = 0.1;    ///< [s]
  /// tau_L(t) [N m]; the paper's step by default.
  std::function<double(double)> load_torque = [](double t) {
    return t >= paper_load_time ? paper_load_torque : 0.0;
  };
  PmsmState initial_state;   ///< x(0); at rest, zero current by default
  MeasurementNoise noise;    ///< none by default
  DriveImperfections drive;  ///< inverter and sensor imperfections, none by default
  bool wrap_angle = false;   ///< report theta mod 2 pi in [0, 2 pi) (the truth stays unwrapped)
  CurrentFeedback current_feedback = CurrentFeedback::kMeasured;
  SpeedFeedback speed_feedback = SpeedFeedback::kTrue;
  IntegratorConfig integrator;  ///< dopri5 tolerances

  /// [Pyrkin2023]'s simulation: its motor, controller, load and noise, sampled at 100 kHz.
  static DriveConfig paper() {
    DriveConfig c;
    c.control_rate = 100e3;
    c.noise = MeasurementNoise::paper();
    return c;
  }

  /// Problems with the configuration, one line each, naming the field (a member's as
  /// "motor.R must ..."); empty when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    const auto append = [&problems](const std::vector<std::string>& more, const char* member) {
      for (const auto& p : more) problems.push_back(member + ("." + p));
    };
    append(motor.validate(), "motor");
    append(foc.validate(), "foc");
    if (controller_model) append(controller_model->validate(), "controller_model");
    append(integrator.validate(), "integrator");
    if (!(std::isfinite(control_rate) && control_rate > 0.0)) {
      problems.push_back("control_rate must be finite and > 0");
    }
    if (!load_torque) problems.push_back("load_torque is empty");
    append(noise.validate(), "noise");
    append(drive.validate(), "drive");
    const PmsmState& x = initial_state;
    if (!(std::isfinite(x.theta) && std::isfinite(x.omega) && std::isfinite(x.i_alpha) &&
          std::isfinite(x.i_beta))) {
      problems.push_back("initial_state must be finite");
    }
    return problems;
  }
};

/// The true signals at t_k (what no estimator sees), for checking estimates.
struct DriveTruth {
  double theta = 0.0;    ///< unwrapped mechanical angle [rad]
  double omega = 0.0;    ///< [rad/s]
  double i_alpha = 0.0;  ///< [A]
  double i_beta = 0.0;
  double u_alpha = 0.0;  ///< voltage applied over [t_k, t_{k+1}) [V]
  double u_beta = 0.0;
  double tau_L = 0.0;   ///< load torque at t_k [N m]
  double torque = 0.0;  ///< electromagnetic torque at t_k [N m]
  // The motor's parameters (constant here; carried so that a consumer needs nothing else).
  double R = 0.0;
  double L = 0.0;    ///< L, or (L_d + L_q) / 2 of a salient motor
  double L_d = 0.0;  ///< L of a surface motor
  double L_q = 0.0;
  double lambda_m = 0.0;
  double j = 0.0;
  double f = 0.0;
  double f_c = 0.0;
};

/// One control instant t_k: the measurements an estimator gets, the truth, the controller's view.
struct DriveSample {
  double t = 0.0;        ///< t_k [s]
  double theta = 0.0;    ///< measured mechanical angle at t_k [rad]
  double i_alpha = 0.0;  ///< measured currents at t_k [A]
  double i_beta = 0.0;
  double u_alpha = 0.0;  ///< measured voltage, held over [t_k, t_{k+1}) [V]
  double u_beta = 0.0;
  DriveTruth truth;
  FocOutput control;  ///< references and dq quantities of the controller at t_k
};

class PmsmDrive {
 public:
  using State = PmsmPlant::State;

  /// Throws std::invalid_argument listing cfg.validate()'s problems if there are any.
  explicit PmsmDrive(DriveConfig cfg)
      : cfg_(checked(std::move(cfg))),
        plant_(cfg_.motor),
        foc_(cfg_.foc, cfg_.controller_model.value_or(cfg_.motor), 1.0 / cfg_.control_rate),
        integrator_(cfg_.integrator),
        noise_(cfg_.noise.seed),
        x_(PmsmPlant::to_state(cfg_.initial_state)) {
    const double w = x_[PmsmPlant::kOmega];
    slip_ = w > 0.0 ? 1 : w < 0.0 ? -1 : at_rest(cfg_.load_torque(0.0));
  }

  /// Time of the next control instant, t_k = k / f_c [s]; the plant state is at this time.
  double t() const { return instant(k_); }
  /// Index k of the next control instant.
  std::size_t k() const { return k_; }
  /// Control period h = 1 / f_c [s].
  double period() const { return 1.0 / cfg_.control_rate; }
  /// The plant state at t().
  PmsmState state() const { return PmsmPlant::from_state(x_); }

  /// Measures at t_k, runs the controller, integrates the plant over [t_k, t_{k+1}] with the
  /// held voltage, and returns the sample of t_k (afterwards t() = t_{k+1}).
  DriveSample step() {
    const double tk = t();
    const double tk1 = instant(k_ + 1);
    const MotorParams& m = cfg_.motor;

    DriveSample s;
    s.t = tk;
    DriveTruth& tr = s.truth;
    tr.theta = x_[PmsmPlant::kTheta];
    tr.omega = x_[PmsmPlant::kOmega];
    tr.i_alpha = x_[PmsmPlant::kIAlpha];
    tr.i_beta = x_[PmsmPlant::kIBeta];
    tr.tau_L = cfg_.load_torque(tk);
    tr.torque = plant_.electromagnetic_torque(x_, tk);
    tr.R = m.R_at(tk);
    tr.L = m.mean_inductance();
    tr.L_d = m.ld();
    tr.L_q = m.lq();
    tr.lambda_m = m.lambda_m_at(tk);
    tr.j = m.j;
    tr.f = m.f;
    tr.f_c = m.f_c;

    // Sensors.
    const DriveImperfections& dv = cfg_.drive;
    s.i_alpha = tr.i_alpha + noise_(cfg_.noise.current);
    s.i_beta = tr.i_beta + noise_(cfg_.noise.current);
    if (dv.sensors_on()) current_sensors(s.i_alpha, s.i_beta);
    double theta_meas = tr.theta;
    if (dv.encoder_counts > 0 || dv.encoder_offset != 0.0) theta_meas = encoder(tr.theta);
    s.theta = cfg_.wrap_angle ? wrap_two_pi(theta_meas) : theta_meas;

    // Controller.
    FocMeasurement meas;
    meas.t = tk;
    meas.theta = s.theta;
    const bool true_current = cfg_.current_feedback == CurrentFeedback::kTrue;
    meas.i_alpha = true_current ? tr.i_alpha : s.i_alpha;
    meas.i_beta = true_current ? tr.i_beta : s.i_beta;
    if (cfg_.speed_feedback == SpeedFeedback::kTrue) {
      meas.omega = tr.omega;
    } else {
      meas.omega = k_ == 0 ? 0.0
                           : std::remainder(s.theta - previous_theta_, 2.0 * std::numbers::pi) *
                                 cfg_.control_rate;
    }
    previous_theta_ = s.theta;
    s.control = foc_.update(meas);
    tr.u_alpha = s.control.u_alpha;
    tr.u_beta = s.control.u_beta;
    if (dv.delay_periods > 0) delayed(tr.u_alpha, tr.u_beta);
    if (dv.dead_time_on()) dead_time(tr.i_alpha, tr.i_beta, tr.u_alpha, tr.u_beta);

    // What the estimator is told about the voltage: the command.
    s.u_alpha = cfg_.noise.voltage_scale * s.control.u_alpha + noise_(cfg_.noise.voltage);
    s.u_beta = cfg_.noise.voltage_scale * s.control.u_beta + noise_(cfg_.noise.voltage);

    // Inverter holds u_k over [t_k, t_{k+1}); the plant evolves.
    const double t_left = std::nextafter(tk1, tk);
    const double ua = tr.u_alpha;
    const double ub = tr.u_beta;
    if (m.has_coulomb_friction()) {
      integrate_with_friction(ua, ub, t_left, tk, tk1);
    } else {
      const auto rhs = [this, ua, ub, t_left](const State& x, State& dxdt, double t) {
        plant_.derivative(x, {ua, ub, load(t, t_left), t}, dxdt);
      };
      integrator_.integrate(rhs, x_, tk, tk1);
    }
    ++k_;
    return s;
  }

  /// The direction the rotor slips, +1 or -1, or 0 while it is stuck (Coulomb friction only).
  int slip() const { return slip_; }

  /// Steps while t() < t_end, handing each sample to on_sample(const DriveSample&); returns the
  /// number of steps. Afterwards t() is the first control instant >= t_end.
  template <class OnSample>
  std::size_t run(double t_end, OnSample&& on_sample) {
    std::size_t n = 0;
    while (t() < t_end) {
      on_sample(step());
      ++n;
    }
    return n;
  }

  /// Steps while t() < t_end and returns the samples.
  std::vector<DriveSample> record(double t_end) {
    std::vector<DriveSample> out;
    run(t_end, [&out](const DriveSample& s) { out.push_back(s); });
    return out;
  }

  const DriveConfig& config() const { return cfg_; }
  const PmsmPlant& plant() const { return plant_; }
  const FocController& controller() const { return foc_; }
  const AdaptiveIntegrator<State>& integrator() const { return integrator_; }

  /// theta mod 2 pi in [0, 2 pi).
  static double wrap_two_pi(double theta) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double w = std::fmod(theta, kTwoPi);
    if (w < 0.0) w += kTwoPi;
    if (w >= kTwoPi) w = 0.0;  // -tiny + 2 pi rounds to 2 pi
    return w;
  }

 private:
  static DriveConfig checked(DriveConfig cfg) {
    const auto problems = cfg.validate();
    if (!problems.empty()) {
      std::string msg = "dremlib::sim::DriveConfig:";
      for (const auto& p : problems) msg += "\n  " + p;
      throw std::invalid_argument(msg);
    }
    return cfg;
  }

  double instant(std::size_t k) const { return static_cast<double>(k) / cfg_.control_rate; }

  /// tau_L(t), taken from the left at the interval's end t_left.
  double load(double t, double t_left) const { return cfg_.load_torque(t < t_left ? t : t_left); }

  // The current sensors of phases a and b (DriveImperfections).
  void current_sensors(double& i_alpha, double& i_beta) const {
    const DriveImperfections& dv = cfg_.drive;
    const double g = 1.0 + dv.current_gain_error;
    const Abc phase = inverse_clarke({i_alpha, i_beta});
    double a = g * (phase.a + dv.current_offset);
    double b = g * phase.b;
    if (dv.adc_bits > 0) {
      const double lsb = 2.0 * dv.adc_range / std::ldexp(1.0, dv.adc_bits);
      const auto quantise = [&](double x) {
        return std::clamp(std::round(x / lsb) * lsb, -dv.adc_range, dv.adc_range);
      };
      a = quantise(a);
      b = quantise(b);
    }
    const AlphaBeta ab = clarke({a, b, -a - b});
    i_alpha = ab.alpha;
    i_beta = ab.beta;
  }

  double encoder(double theta) const {
    const DriveImperfections& dv = cfg_.drive;
    double th = theta;
    if (dv.encoder_counts > 0) {
      const double count = 2.0 * std::numbers::pi / static_cast<double>(dv.encoder_counts);
      th = std::floor(theta / count) * count;
    }
    return th + dv.encoder_offset / cfg_.motor.pole_pairs;
  }

  // The command of delay_periods periods ago (0 before the first).
  void delayed(double& u_alpha, double& u_beta) {
    const std::size_t n = history_.size();
    history_[k_ % n] = {u_alpha, u_beta};
    const auto d = static_cast<std::size_t>(cfg_.drive.delay_periods);
    if (k_ < d) {
      u_alpha = u_beta = 0.0;
      return;
    }
    const auto& u = history_[(k_ - d) % n];
    u_alpha = u[0];
    u_beta = u[1];
  }

  // The dead time's voltage error from the phase currents' signs at t_k (the estimator's
  // compensation models it alike).
  void dead_time(double i_alpha, double i_beta, double& u_alpha, double& u_beta) const {
    const DriveImperfections& dv = cfg_.drive;
    const auto e =
        pmsm::dead_time_error(i_alpha, i_beta, dv.vdc * dv.dead_time * cfg_.control_rate);
    u_alpha += e[0];
    u_beta += e[1];
  }

  /// Karnopp's rule at zero speed, from the state x_: stuck (0) while |T - tau_L| <= f_s, else
  /// slipping the way of T - tau_L.
  int at_rest(double tau_L, double t = 0.0) const {
    const double net = plant_.electromagnetic_torque(x_, t) - tau_L;
    if (!(std::abs(net) > cfg_.motor.static_friction())) return 0;
    return net > 0.0 ? 1 : -1;
  }

  /// [t0, t1] with the held voltage, the slip direction switched at every zero of the speed and
  /// every breakaway, each located by the integrator.
  void integrate_with_friction(double ua, double ub, double t_left, double t0, double t1) {
    constexpr int max_switches = 1000;  // in one control interval: a chattering model
    const double f_s = cfg_.motor.static_friction();
    double t = t0;
    for (int switches = 0; t < t1; ++switches) {
      if (switches > max_switches) {
        throw std::runtime_error("dremlib::sim::PmsmDrive: the friction switched more than " +
                                 std::to_string(max_switches) +
                                 " times in the interval at t = " + std::to_string(t0));
      }
      const int slip = slip_;
      const auto rhs = [this, ua, ub, t_left, slip](const State& x, State& dxdt, double ts) {
        plant_.derivative(x, {ua, ub, load(ts, t_left), ts}, dxdt, slip);
      };
      // Slipping: the speed reaches zero; stuck: |T - tau_L| reaches f_s.
      const auto event = [this, t_left, slip, f_s](const State& x, double ts) {
        if (slip != 0) return slip * x[PmsmPlant::kOmega];
        return f_s - std::abs(plant_.electromagnetic_torque(x, ts) - load(ts, t_left));
      };
      const auto stop = integrator_.integrate_until(rhs, x_, t, t1, event);
      t = stop.t;
      if (!stop.event) break;
      if (slip != 0) {
        x_[PmsmPlant::kOmega] = 0.0;
        slip_ = at_rest(load(t, t_left), t);
      } else {
        slip_ = plant_.electromagnetic_torque(x_, t) - load(t, t_left) > 0.0 ? 1 : -1;
      }
    }
  }

  DriveConfig cfg_;
  PmsmPlant plant_;
  FocController foc_;
  AdaptiveIntegrator<State> integrator_;
  UniformNoise noise_;
  State x_;
  std::size_t k_ = 0;
  double previous_theta_ = 0.0;
  int slip_ = 0;
  std::array<std::array<double, 2>, DriveImperfections::max_delay + 1> history_{};
};

}  // namespace dremlib::sim

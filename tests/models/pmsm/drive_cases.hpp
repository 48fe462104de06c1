// Drive runs shared by the PMSM tests and figures: the paper's scenario ([Pyrkin2023]) and motors
// of other sizes under a varying speed reference, recorded once per process and reused.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "drem/models/pmsm/pmsm.hpp"
#include "drem/sim/foc_tuning.hpp"
#include "drem/sim/pmsm_drive.hpp"

namespace pmsm_test {

/// One control instant: what the estimator sees and the truth to grade it against.
struct Row {
  double t, theta, i_alpha, i_beta, u_alpha, u_beta;
  double omega, tau_L;
};

struct Run {
  dremlib::sim::MotorParams motor;
  double tau_L = 0.0;  ///< the load torque once applied
  double rate = 0.0;
  std::vector<Row> rows;
};

inline Run record(const dremlib::sim::DriveConfig& cfg, double t_end, double tau_L) {
  dremlib::sim::PmsmDrive drive(cfg);
  Run r;
  r.motor = cfg.motor;
  r.tau_L = tau_L;
  r.rate = cfg.control_rate;
  r.rows.reserve(static_cast<std::size_t>(t_end * cfg.control_rate) + 2);
  drive.run(t_end, [&r](const dremlib::sim::DriveSample& s) {
    r.rows.push_back(
        {s.t, s.theta, s.i_alpha, s.i_beta, s.u_alpha, s.u_beta, s.truth.omega, s.truth.tau_L});
  });
  return r;
}

/// The paper's scenario ([Pyrkin2023]) to t_end at `rate`, with or without its noise.
inline dremlib::sim::DriveConfig paper_drive(bool noise, double rate = 100e3) {
  dremlib::sim::DriveConfig c = dremlib::sim::DriveConfig::paper();
  c.control_rate = rate;
  if (!noise) c.noise = {};
  return c;
}

/// Recorded once per (noise, rate) and kept for the process: the paper's run to 1 s.
inline const Run& paper_run(bool noise, double rate = 100e3) {
  static std::map<std::pair<bool, double>, Run> cache;
  const auto key = std::make_pair(noise, rate);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, record(paper_drive(noise, rate), 1.0, 0.1)).first;
  return it->second;
}

/// A motor the estimator was not tuned for, driven through a varying speed reference.
struct MotorCase {
  const char* name;
  dremlib::sim::MotorParams motor;
  double speed;           ///< mean speed reference [rad/s] (0.7 w0 +- 0.3 w0 at speed_hz)
  double injection;       ///< i_d* amplitude [A]
  double omega_inj;       ///< i_d* angular frequency [rad/s]
  double load;            ///< load torque from 0.05 s [N m]
  double speed_hz = 2.0;  ///< frequency of the speed reference's variation [Hz]
};

/// The motors of the tests and docs: the second motor of the simulator tests, and the two ends of
/// the range the model is meant for (0.05 Ohm / 20 uH and 10 Ohm / 50 mH).
inline std::vector<MotorCase> other_motors() {
  using dremlib::sim::MotorParams;
  return {
      {"1.2 Ohm, 3.5 mH, 4 pp", MotorParams{1.2, 3.5e-3, 0.05, 4, 1e-4, 1e-3}, 100.0, 1.0, 300.0,
       0.05},
      {"0.05 Ohm, 20 uH, 7 pp", MotorParams{0.05, 20e-6, 0.005, 7, 2e-5, 1e-5}, 150.0, 2.0, 600.0,
       0.02},
      {"10 Ohm, 50 mH, 2 pp", MotorParams{10.0, 50e-3, 0.3, 2, 5e-4, 5e-3}, 50.0, 0.5, 200.0, 0.5},
  };
}

/// FOC tuned for the motor at the control rate (foc_tuning.hpp), speed reference
/// w0 min(1, t / 0.05) (0.7 + 0.3 sin(2 pi f_w t)), i_d* = a sin(w_inj t), load from 0.05 s.
inline dremlib::sim::DriveConfig motor_drive(const MotorCase& c, double rate) {
  dremlib::sim::DriveConfig d;
  d.motor = c.motor;
  d.control_rate = rate;
  const auto g = dremlib::sim::gains_for_control_rate(c.motor, rate);
  d.foc.speed = g.speed;
  d.foc.current = g.current;
  const double w0 = c.speed, a = c.injection, wi = c.omega_inj, load = c.load, fw = c.speed_hz;
  d.foc.speed_reference = [w0, fw](double t) {
    return w0 * std::min(1.0, t / 0.05) * (0.7 + 0.3 * std::sin(2.0 * std::numbers::pi * fw * t));
  };
  d.foc.d_current_reference = [a, wi](double t) { return a * std::sin(wi * t); };
  d.load_torque = [load](double t) { return t >= 0.05 ? load : 0.0; };
  return d;
}

inline const Run& motor_run(int index, double rate = 20e3, double t_end = 1.0) {
  static std::map<std::tuple<int, double, double>, Run> cache;
  const auto key = std::make_tuple(index, rate, t_end);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const MotorCase c = other_motors()[static_cast<std::size_t>(index)];
    it = cache.emplace(key, record(motor_drive(c, rate), t_end, c.load)).first;
  }
  return it->second;
}

template <typename S>
dremlib::pmsm::Sample<S> sample(const Row& r) {
  return {r.t, S(r.theta), S(r.i_alpha), S(r.i_beta), S(r.u_alpha), S(r.u_beta)};
}

/// Relative errors of the six estimates against the run's truth.
struct Errors {
  double e[6] = {0, 0, 0, 0, 0, 0};  // R, L, lambda_m, j, f, tau_L
  double stage1() const { return std::max({e[0], e[1], e[2]}); }
  double stage2() const { return std::max({e[3], e[4], e[5]}); }
  void take_max(const Errors& o) {
    for (int i = 0; i < 6; ++i) e[i] = std::max(e[i], o.e[i]);
  }
};

template <typename E>
Errors errors(const E& est, const Run& run) {
  const auto& m = run.motor;
  const double truth[6] = {m.R, m.L, m.lambda_m, m.j, m.f, run.tau_L};
  const double v[6] = {double(est.R), double(est.L), double(est.lambda_m),
                       double(est.j), double(est.f), double(est.tau_L)};
  Errors out;
  for (int i = 0; i < 6; ++i) out.e[i] = std::abs(v[i] - truth[i]) / truth[i];
  return out;
}

/// Signed relative errors (estimate / truth - 1), for reports.
template <typename E>
Errors signed_errors(const E& est, const Run& run) {
  const auto& m = run.motor;
  const double truth[6] = {m.R, m.L, m.lambda_m, m.j, m.f, run.tau_L};
  const double v[6] = {double(est.R), double(est.L), double(est.lambda_m),
                       double(est.j), double(est.f), double(est.tau_L)};
  Errors out;
  for (int i = 0; i < 6; ++i) out.e[i] = v[i] / truth[i] - 1.0;
  return out;
}

/// What a run of an estimator gives: the largest errors of each stage after given times, the
/// errors at the end, when each stage first reported convergence.
struct Outcome {
  Errors max_after1, max_after2, final, final_signed;
  double converged1 = -1, converged2 = -1;
  long skipped = 0;  // estimator steps refused (non-finite Delta or Z), both stages
};

template <typename S, typename Cfg>
Outcome evaluate(const Cfg& cfg, const Run& run, double from1, double from2) {
  dremlib::pmsm::Estimator<S> est(cfg);
  Outcome o;
  for (const Row& r : run.rows) {
    const auto& e = est.update(sample<S>(r));
    const Errors err = errors(e, run);
    if (r.t >= from1) {
      for (int i = 0; i < 3; ++i) o.max_after1.e[i] = std::max(o.max_after1.e[i], err.e[i]);
    }
    if (r.t >= from2) {
      for (int i = 3; i < 6; ++i) o.max_after2.e[i] = std::max(o.max_after2.e[i], err.e[i]);
    }
    if (o.converged1 < 0 && e.stage1.converged) o.converged1 = r.t;
    if (o.converged2 < 0 && e.stage2.converged) o.converged2 = r.t;
    o.final = err;
    o.final_signed = signed_errors(e, run);
    o.skipped = e.stage1.skipped + e.stage2.skipped;
  }
  return o;
}

template <typename S>
dremlib::pmsm::Config<S> defaults(int pole_pairs) {
  dremlib::pmsm::Config<S> c;
  c.pole_pairs = pole_pairs;
  return c;
}

}  // namespace pmsm_test

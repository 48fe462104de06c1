// bench/model_workloads.hpp: one update() of each model, warmed up, on samples recorded from the
// simulators of the papers' examples (include/drem/sim).
//
// Each model is measured twice on the same samples: MODEL_update with the paper's settings
// (Paper = true) and MODEL_update_defaults with the library's defaults (Paper = false: the
// model's Config{}, which is preset "default" of `drem estimate MODEL` where it has presets).
//
// Each workload records a run once, feeds the estimator the first part (warm-up: past every start
// time, so that all the work of a steady-state update is done), then replays a window of the
// rest for as long as the benchmark asks: at each wrap the time stamps go on increasing by the
// window's length, so the estimator sees one jump in its signals per window. The cost of an
// update does not depend on the values it is given (no data-dependent loops), so the replay
// measures the steady state; the jump only makes the estimates wrong, which a benchmark ignores.
// The timevarying model takes float time stamps in its float build, which could not go on
// growing for millions of samples without h losing its digits: the float workload restarts
// (reset()) at each wrap instead, so one update in 5000 is a restart, which recomputes the filter
// coefficients (about 10 % of its figure). The chirp with the paper's settings restarts at each
// wrap too (ChirpUpdate); the chirp's defaults, whose refinement fits the signal itself, run a
// long noisy record as recorded instead (ChirpDefaultsUpdate).
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "drem/models/chirp/estimator.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/pmsm/pmsm.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "drem/sim/axis.hpp"
#include "drem/sim/chirp.hpp"
#include "drem/sim/noise.hpp"
#include "drem/sim/nomoto.hpp"
#include "drem/sim/pmsm_drive.hpp"

namespace dremlib::bench {

/// A window of recorded samples replayed with time going on.
template <typename Sample>
class Replay {
 public:
  Replay() = default;
  Replay(std::vector<Sample> window, double period) : w_(std::move(window)), period_(period) {}
  /// The next sample, its time moved on by the windows already replayed.
  Sample next() {
    Sample s = w_[k_];
    s.t = static_cast<decltype(s.t)>(static_cast<double>(s.t) + offset_);
    advance();
    return s;
  }
  /// The next sample as recorded; wrapped() tells when the window starts again.
  const Sample& next_as_recorded() {
    const Sample& s = w_[k_];
    advance();
    return s;
  }
  bool at_start() const { return k_ == 0; }

 private:
  void advance() {
    if (++k_ == w_.size()) {
      k_ = 0;
      offset_ += period_;
    }
  }
  std::vector<Sample> w_;
  double period_ = 0.0;
  std::size_t k_ = 0;
  double offset_ = 0.0;
};

/// The paper's noisy drive at 100 kHz ([Pyrkin2023]'s simulation) for one model: each drive
/// sample becomes the model's by to_sample(const sim::DriveSample&); those before 0.41 s (past
/// stage 2's start at 0.4 s) go to warm(sample), those of [0.41, 0.45) are the replayed window.
template <typename Sample, typename ToSample, typename Warm>
Replay<Sample> paper_drive_window(ToSample to_sample, Warm warm) {
  sim::PmsmDrive drive(sim::DriveConfig::paper());
  std::vector<Sample> window;
  while (drive.t() < 0.45 - 0.5e-5) {
    const auto d = drive.step();
    if (d.t < 0.41 - 0.5e-5) {
      warm(to_sample(d));
    } else {
      window.push_back(to_sample(d));
    }
  }
  const double period = static_cast<double>(window.size()) / 100e3;
  return Replay<Sample>(std::move(window), period);
}

/// How a PmsmUpdate workload runs the estimator: update(), only its interrupt half
/// (update_filters: what a drive's interrupt runs), or both halves in turn.
enum class PmsmHalves { whole, filters, both };

/// pmsm_update: both stages with the paper's settings (Config::paper()) on the paper's noisy drive
/// at 100 kHz ([Pyrkin2023]); warm-up to 0.41 s (stage 2 starts at 0.4 s), replay of [0.41, 0.45).
/// Paper = false: the defaults (Config{}, what `drem estimate pmsm` runs) on the same samples;
/// Salient: the defaults with motor.salient = true (stage 1 estimates R, Ld, Lq, lambda_m), on the
/// same samples; Drift: and stage1.track_drift = true. Halves: update() or its halves.
template <typename S, bool Paper = true, bool Salient = false, bool Drift = false,
          PmsmHalves Halves = PmsmHalves::whole>
class PmsmUpdate {
 public:
  PmsmUpdate() : est_(make_config()) {
    replay_ = paper_drive_window<pmsm::Sample<S>>(
        [](const sim::DriveSample& d) {
          return pmsm::Sample<S>{d.t,         S(d.theta),   S(d.i_alpha),
                                 S(d.i_beta), S(d.u_alpha), S(d.u_beta)};
        },
        [this](const pmsm::Sample<S>& s) { run(s); });
  }
  void step() { run(replay_.next()); }
  S value() const { return est_.estimate().R; }

 private:
  static pmsm::Config<S> make_config() {
    const int np = sim::DriveConfig::paper().motor.pole_pairs;
    if (Paper) return pmsm::Config<S>::paper(np);
    pmsm::Config<S> c;  // the defaults, which `drem estimate pmsm` uses
    c.pole_pairs = np;
    c.salient = Salient;
    c.stage1.track_drift = Drift;
    return c;
  }
  void run(const pmsm::Sample<S>& s) {
    if constexpr (Halves == PmsmHalves::whole) {
      est_.update(s);
    } else {
      est_.update_filters(s);
      if constexpr (Halves == PmsmHalves::both) est_.update_estimate();
    }
  }
  pmsm::Estimator<S> est_;
  Replay<pmsm::Sample<S>> replay_;
};

/// mechanical_update: the mechanical model ([Pyrkin2023]'s stage 2 on its own) with the paper's
/// stage-2 settings (Config::paper()) on the paper's drive at 100 kHz: its measured angle and its
/// electromagnetic torque; warm-up to 0.41 s (the paper's stage 2 starts at 0.4 s), replay of
/// [0.41, 0.45). Paper = false: the defaults (Config{}, `drem estimate mechanical --set
/// preset=default`) on the same samples.
template <typename S, bool Paper = true>
class MechanicalUpdate {
 public:
  MechanicalUpdate() : est_(Paper ? mechanical::Config<S>::paper() : mechanical::Config<S>{}) {
    replay_ = paper_drive_window<mechanical::Sample<S>>(
        [](const sim::DriveSample& d) {
          return mechanical::Sample<S>{d.t, S(d.theta), S(d.truth.torque)};
        },
        [this](const mechanical::Sample<S>& s) { est_.update(s); });
  }
  void step() { est_.update(replay_.next()); }
  S value() const { return est_.estimate().j; }

 private:
  mechanical::Estimator<S> est_;
  Replay<mechanical::Sample<S>> replay_;
};

/// mechanical_update_FRICTION: the mechanical model with its defaults (Config{}) and one friction
/// model on a simulated axis that reverses 43 times in 20 s (sim/axis.hpp: j = 2e-4,
/// f = 1.2e-3, f_c = 0.02, tau_L = 0.008, driven by sim::reversing_torque)
/// at 1 kHz: warm-up over [0, 10) s, replay of [10, 20) s. The viscous model on the same samples
/// is the reference of the friction models' cost. ErrorBars = false turns the error bars'
/// per-sample part off (`Config::drem.error_bars`; callgrind only: `*_no_error_bars`).
template <typename S, mechanical::Friction F, bool ErrorBars = true>
class AxisUpdate {
 public:
  AxisUpdate() : est_(config()) {
    const auto rec = sim::simulate_axis({}, sim::reversing_torque, 1e3, 20.0 - 1e-3);
    std::vector<mechanical::Sample<S>> window;
    for (const auto& r : rec) {
      const mechanical::Sample<S> s{r.t, S(r.theta), S(r.torque)};
      if (r.t < 10.0 - 0.5e-3) {
        est_.update(s);
      } else {
        window.push_back(s);
      }
    }
    const double period = static_cast<double>(window.size()) / 1e3;
    replay_ = Replay<mechanical::Sample<S>>(std::move(window), period);
  }
  void step() { est_.update(replay_.next()); }
  S value() const { return est_.estimate().j; }

 private:
  static mechanical::Config<S> config() {
    mechanical::Config<S> c;
    c.friction = F;
    c.drem.error_bars = ErrorBars;
    return c;
  }
  mechanical::Estimator<S> est_;
  Replay<mechanical::Sample<S>> replay_;
};

/// chirp_update: the paper's example ([Korotina2020]: n = 3, A = 1.5, w0 = 2.1, from t0 = 1 s at
/// 10 kHz) with the paper's settings in the paper's coordinates (Config::paper(): n, t0, a, gamma
/// and prior; no decorrelation, no re-anchoring; the quadrature stays drem's 8 nodes, the paper
/// being in continuous time); warm-up to 4 s, replay of [4, 8). Without re-anchoring the
/// regressor grows with t, so this workload restarts at each wrap (reset(): the window's first
/// sample becomes the anchor) and replays the window as recorded; one update in 40000 is a
/// restart.
template <typename S>
class ChirpUpdate {
 public:
  using Estimator = chirp::Estimator<S, double>;
  ChirpUpdate() : est_(make_config()) {
    const sim::PowerLawChirp sig{};
    std::vector<typename Estimator::Sample> window;
    for (long k = 0; k < 70000; ++k) {
      const long double t = 1.0L + static_cast<long double>(k) / 10000.0L;
      const typename Estimator::Sample s{static_cast<double>(t), S(sig.value(t))};
      if (k < 30000) {
        est_.update(s);
      } else {
        window.push_back(s);
      }
    }
    replay_ = Replay<typename Estimator::Sample>(std::move(window), 4.0);
  }
  void step() {
    if (replay_.at_start()) est_.reset();
    est_.update(replay_.next_as_recorded());
  }
  S value() const { return est_.estimate().A; }

 private:
  static typename Estimator::Config make_config() {
    auto c = Estimator::Config::paper();
    c.decorrelate = false;
    c.reanchor = S(0);
    return c;
  }
  Estimator est_;
  Replay<typename Estimator::Sample> replay_;
};

/// chirp_update_defaults: the defaults (Config{}, what `drem estimate chirp` runs: the normalised
/// gain and the refinement on the signal model) on the paper's example with white noise of 1 % of
/// A, at 10 kHz: warm-up to 4.5 s (the refinement running), then the samples of [4.5, 14.5) s as
/// recorded. The refinement fits the signal itself, so a replay with time moved on would lose its
/// lock; at the end of the record the estimator restarts and runs the warm-up again inside the
/// measured loop, once per 100000 updates (under 5 % of the figure). OnDemand: update_state() at
/// every sample and recovered() at every 1000th (chirp_update_state_defaults), for a caller that
/// reads the estimate at 10 Hz.
template <typename S, bool OnDemand = false>
class ChirpDefaultsUpdate {
 public:
  using Estimator = chirp::Estimator<S, double>;
  ChirpDefaultsUpdate() {
    const sim::PowerLawChirp sig{};
    sim::GaussianNoise noise(1);
    for (long k = 0; k < 135001; ++k) {
      const long double t = 1.0L + static_cast<long double>(k) / 10000.0L;
      samples_.push_back({static_cast<double>(t), S(sig.value(t) + noise(0.015))});
    }
    warm_up();
  }
  void step() {
    if (k_ == samples_.size()) warm_up();
    if constexpr (OnDemand) {
      est_.update_state(samples_[k_++]);
      if (k_ % 1000 == 0) est_.recovered();
    } else {
      est_.update(samples_[k_++]);
    }
  }
  S value() const { return est_.estimate().A; }

 private:
  static constexpr std::size_t warm_samples = 35000;
  void warm_up() {
    est_.reset();
    for (k_ = 0; k_ < warm_samples; ++k_) est_.update(samples_[k_]);
  }
  Estimator est_;
  std::vector<typename Estimator::Sample> samples_;
  std::size_t k_ = 0;
};

/// timevarying_update: the Nomoto example ([Dang2021], scenarios/nomoto.toml) with the paper's
/// settings at 1 kHz; warm-up to 5 s, replay of [5, 10). Paper = false: the same parameters with
/// the default settings (Settings{}, what `drem estimate timevarying` runs when [estimator] is
/// left out) on the same samples.
template <typename S, bool Paper = true>
class TimevaryingUpdate {
 public:
  TimevaryingUpdate() : est_(make_config()) {
    const sim::NomotoRun run;  // a = -0.5 t, b = -0.2 t, u = 15, f = y|y|, 10 s at 1 kHz
    std::vector<timevarying::Sample<S>> window;
    for (const auto& r : sim::simulate_nomoto(run)) {
      timevarying::Sample<S> s;
      s.t = r.t;
      s.y = S(r.y_measured);
      s.f[0] = S(r.y_measured * std::abs(r.y_measured));
      s.f[1] = S(r.u);
      if (r.t < 5.0 - 0.5e-3) {
        est_.update(s);
      } else {
        window.push_back(s);
      }
    }
    const double period = static_cast<double>(window.size()) / 1000.0;
    replay_ = Replay<timevarying::Sample<S>>(std::move(window), period);
  }
  void step() {
    if constexpr (std::is_same_v<S, double>) {
      est_.update(replay_.next());
    } else {
      if (replay_.at_start()) est_.reset();
      est_.update(replay_.next_as_recorded());
    }
  }
  S value() const { return est_.estimate().value(0); }

 private:
  static timevarying::Config<S> make_config() {
    auto c = timevarying::Config<S>::paper();  // a, b linear in t; f = (y|y|, u)
    if (!Paper) c.estimator = timevarying::Settings<S>{};
    return c;
  }
  timevarying::Estimator<S> est_;
  Replay<timevarying::Sample<S>> replay_;
};

/// Scaling: the mechanical model ([Pyrkin2023]'s stage 2, defaults) at 10 kHz on a rotor driven
/// by a closed-form torque, after `warm` samples: the cost of an update must not depend on how long
/// the record has run (time stamps t_k = k / 10 kHz grow, the angle grows without bound).
template <typename S>
class MechanicalAfter {
 public:
  explicit MechanicalAfter(long warm) {
    for (long k = 0; k < warm; ++k) est_.update(sample(k));
    k_ = warm;
  }
  void step() { est_.update(sample(k_++)); }
  S value() const { return est_.estimate().j; }

 private:
  // omega = 50 + 10 sin(3 t): theta = 50 t - (10/3) cos(3 t); T = j theta'' + f theta' + tau_L.
  static mechanical::Sample<S> sample(long k) {
    const double t = static_cast<double>(k) / 1e4;
    const double theta = 50.0 * t - 10.0 / 3.0 * std::cos(3.0 * t);
    const double omega = 50.0 + 10.0 * std::sin(3.0 * t), alpha = 30.0 * std::cos(3.0 * t);
    return {t, S(theta), S(1.2e-4 * alpha + 7e-5 * omega + 0.02)};
  }
  mechanical::Estimator<S> est_;
  long k_ = 0;
};

}  // namespace dremlib::bench

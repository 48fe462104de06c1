// drem/models/mechanical/estimator.hpp: online estimation of inertia j, viscous friction f and a
// constant load torque tau_L from an angle and a torque signal ([Pyrkin2023]'s stage 2).
//
// Model ([Pyrkin2023] eq. 1, second line):   j theta'' = -f theta' + T - tau_L,   T the torque.
// For each beta (eq. 12; the paper's eq. 13 prints (p+alpha)^2 in psi_2, a typo):
//     psi(beta) = 1/(p+beta)^2[T]
//     phi(beta) = [p^2/(p+beta)^2[theta], p/(p+beta)^2[theta], 1/(p+beta)^2[1]]
//     psi = phi eta,   eta = (j, f, tau_L)      (the order the regression fixes)
// stacked over k >= 3 betas and multiplied by mu(t) (eq. 13), made square (normal equations, eq. 7,
// or the Kreisselmeier accumulation), mixed (eq. 8) and estimated in finite time (eqs. 9-10, 14):
// see estimator/drem_stage.hpp.
//
// Filters (signal/lag_chain.hpp, stepped in increment form into compensated states): per beta one
// chain 1/(p+beta), 1/(p+beta)^2 on the three channels (theta, 1, T), each step the exact
// solution for each channel's declared hold (first-order by default for theta and T),
// p^j/(p+beta)^2 formed from the chain states without a numeric derivative. Initial state: the
// machine at rest before the first sample (theta constant, T = 0, the step 1(t) starting at the
// first sample), which makes the regression exact from the first sample when the rotor starts at
// rest, whatever the angle. Otherwise an initial-condition transient (1 + beta t) e^{-beta t}
// decays; the automatic start waits 15 time constants of the slowest beta.
//
// The angle may arrive wrapped to [0, 2 pi) (an encoder): only its unwrapped increments are used
// (signal/angle_increment.hpp). The angle chain is kept relative to the newest sample: after each
// step the constant theta_k is taken out of it, its states shifted by the exact steady state of
// that constant, (theta_k / beta, theta_k / beta^2), which leaves every output p^j/(p+beta)^2,
// j >= 1, unchanged (the exact discretisation has the continuous fixed point). So the chain never
// holds the absolute angle: no cancellation of large numbers in p^2/(p+beta)^2 = v - 2 beta x_1
// + beta^2 x_2, whatever the angle has grown to, which keeps float accurate on long runs.
//
// Timing: time stamps are of type Time, double by default for every model (a float clock loses the
// step length within seconds; float is for a target that must); h = t_k - t_{k-1} with the
// rounding of the stamps taken out (signal/step_clock.hpp), so uniform sampling computes the
// filters' exponentials a handful of times per run instead of at every sample.
//
// Sample {t, theta, torque}; a sample with a non-finite value or a t not after the previous one is
// rejected (reported in Estimate::status, counted in Estimate::rejected) and the state is kept; a
// step the estimator refused (Delta or Z not finite) is SampleStatus::out_of_range, counted in
// Estimate::skipped.
// All memory is taken at construction; update() allocates nothing and throws nothing.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "drem/common.hpp"
#include "drem/estimator/drem_stage.hpp"
#include "drem/models/mechanical/config.hpp"
#include "drem/models/mechanical/sample_status.hpp"
#include "drem/signal/angle_increment.hpp"
#include "drem/signal/lag_chain.hpp"
#include "drem/signal/step_clock.hpp"

namespace dremlib::mechanical {

template <Real S, Real Time = double>
struct Sample {
  Time t = Time(0);  ///< [s]
  S theta = S(0);    ///< mechanical angle [rad], wrapped to [0, 2 pi) or continuous
  S torque = S(0);   ///< torque acting on the rotor [N m] (or any unit: j, f, tau_L follow it)
};

template <Real S, Real Time = double>
struct Estimate {
  Time t = Time(0);
  S j = S(0);           ///< inertia [kg m^2]
  S f = S(0);           ///< viscous friction [N m s]
  S tau_L = S(0);       ///< load torque [N m]
  S w = S(1);           ///< the largest w_i of the finite-time estimator (1 before any excitation)
  S delta = S(0);       ///< Delta = det M of the newest sample
  bool active = false;  ///< data enter the estimator (t past the start)
  bool converged = false;  ///< every w_i < rho: the estimate is exact for exact data
  SampleStatus status = SampleStatus::first;
  long rejected = 0;  ///< samples rejected so far
  long skipped = 0;   ///< estimator steps refused for a non-finite Delta or Z (overflow)
};

template <Real S, int MaxBetas = 4, Real Time = double>
class Estimator {
 public:
  using Config = mechanical::Config<S, MaxBetas>;
  using Sample = mechanical::Sample<S, Time>;
  using Estimate = mechanical::Estimate<S, Time>;
  /// Extension, mixing and the finite-time estimator of (j, f, tau_L), one row per beta.
  using Stage = DremStage<S, MaxBetas>;
  using Rows = typename Stage::Rows;
  using Column = typename Stage::Column;
  using Vec3 = Vector<S, 3>;

  explicit Estimator(const Config& cfg = Config{}) : cfg_(cfg), problems_(cfg.validate()) {
    if (!problems_.ok()) return;
    k_ = cfg_.betas.size();
    const Hold th = cfg_.theta_hold;
    for (int b = 0; b < k_; ++b) chain_[b] = Chain(cfg_.betas[b], {th, th, cfg_.torque_hold});
    drem_ = Stage(cfg_.drem);
    start_after_ = cfg_.drem.start_time(cfg_.betas.smallest());
    phi_.setZero(k_, 3);
    psi_.setZero(k_);
    reset();
  }

  /// Back to the state after construction.
  void reset() {
    started_ = false;
    deferred_ = false;
    origin_ = Time(0);
    clock_.reset();
    est_ = Estimate{};
    if (!problems_.ok()) {
      est_.status = SampleStatus::invalid_config;
      return;
    }
    drem_.reset();
    est_.j = cfg_.drem.prior(0);
    est_.f = cfg_.drem.prior(1);
    est_.tau_L = cfg_.drem.prior(2);
  }

  /// Keeps data out of the estimator until set_origin() (the PMSM model waits for its flux).
  void defer_start() { deferred_ = true; }
  /// The start is counted from t (instead of the first sample).
  void set_origin(Time t) {
    deferred_ = false;
    origin_ = t;
  }

  const Estimate& update(const Sample& s) { return update(s, S(-1)); }

  /// The same with the step h of this sample already taken out of the stamps by a StepClock on
  /// the same time stamps (the PMSM model's, so that it is computed once); h <= 0: computed here.
  const Estimate& update(const Sample& s, S h_given) {
    if (!problems_.ok()) {
      est_.status = SampleStatus::invalid_config;
      return est_;
    }
    if (!(std::isfinite(s.t) && std::isfinite(s.theta) && std::isfinite(s.torque))) {
      return reject(SampleStatus::rejected_non_finite);
    }
    if (!started_) {
      start(s);
      return est_;
    }
    const Time dt = s.t - t_prev_;
    if (!(dt > Time(0))) return reject(SampleStatus::rejected_time);
    const S h = h_given > S(0) ? h_given : clock_.step(t_prev_, s.t);

    // The chain is relative to theta_{k-1}: its input goes from 0 to the increment.
    const S d = angle_.next(s.theta);
    const typename Chain::Signal v(d, S(1), s.torque);
    for (int b = 0; b < k_; ++b) chain_[b].step(v, h);
    rereference(d);
    t_prev_ = s.t;
    form_rows(s.t);
    const bool stepped = drem_.step(phi_, psi_, h);
    publish(s.t, stepped ? SampleStatus::accepted : SampleStatus::out_of_range);
    return est_;
  }

  const Estimate& estimate() const { return est_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }
  /// The stacked regression of the newest sample, mu(t) included: psi = phi eta.
  const Rows& phi() const { return phi_; }
  const Column& psi() const { return psi_; }
  /// Seconds after the origin (first sample) at which data start to enter.
  S start_after() const { return start_after_; }
  const Stage& drem() const { return drem_; }

 private:
  void start(const Sample& s) {
    started_ = true;
    t_prev_ = s.t;
    if (!deferred_) origin_ = s.t;
    angle_.first(s.theta);
    for (int b = 0; b < k_; ++b) {
      // At rest before the first sample: theta constant (relative to itself 0, steady state 0),
      // no torque, and the step 1(t) starting now.
      chain_[b].reset(typename Chain::Signal(S(0), S(1), s.torque));
    }
    form_rows(s.t);
    drem_.first(phi_, psi_);
    publish(s.t, SampleStatus::first);
  }

  const Estimate& reject(SampleStatus why) {
    ++est_.rejected;
    est_.status = why;
    return est_;
  }

  // Subtracts the constant c from every chain's angle channel: the steady state of a constant c is
  // (c / beta, c / beta^2), so the outputs p/(p+beta)^2 and p^2/(p+beta)^2 do not change.
  void rereference(S c) {
    for (int b = 0; b < k_; ++b) chain_[b].shift(0, c);
  }

  bool active(Time t) const { return !deferred_ && t - origin_ >= Time(start_after_); }

  void form_rows(Time t) {
    const S mu = active(t) ? cfg_.drem.mu : S(0);
    for (int b = 0; b < k_; ++b) {
      const auto& ch = chain_[b];
      phi_(b, 0) = mu * ch.output(2, 2, 0);  // p^2/(p+beta)^2 [theta]
      phi_(b, 1) = mu * ch.output(1, 2, 0);  // p/(p+beta)^2 [theta]
      phi_(b, 2) = mu * ch.state(2, 1);      // 1/(p+beta)^2 [1]
      psi_(b) = mu * ch.state(2, 2);         // 1/(p+beta)^2 [T]
    }
  }

  void publish(Time t, SampleStatus status) {
    est_.t = t;
    est_.status = status;
    const Vec3& th = drem_.theta();
    est_.j = th(0);
    est_.f = th(1);
    est_.tau_L = th(2);
    est_.w = drem_.w();
    est_.delta = drem_.delta();
    est_.active = active(t);
    est_.converged = drem_.converged();
    est_.skipped = drem_.skipped();
  }

  Config cfg_;
  Problems problems_;
  int k_ = 0;
  using Chain = LagChain<S, 2, 3>;  // channels (theta relative to the last sample, 1, T)
  Chain chain_[MaxBetas];
  Stage drem_;
  AngleIncrement<S> angle_;
  Rows phi_;
  Column psi_;
  Estimate est_;
  S start_after_ = S(0);
  StepClock<S, Time> clock_;
  Time t_prev_ = Time(0);
  Time origin_ = Time(0);
  bool started_ = false;
  bool deferred_ = false;
};

}  // namespace dremlib::mechanical

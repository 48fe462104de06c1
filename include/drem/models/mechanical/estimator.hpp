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
// Coulomb and asymmetric friction (config.hpp) add the channels sign(theta') (held piecewise
// constant, switched at each reversal's estimated instant: direction.hpp, LagChain::add_step) and,
// for the asymmetric model, the positive part of the motion. Near a reversal and while the axis
// stands, samples get zero weight (Config::reversal_guard); Estimate::guarded counts them.
//
// FrictionEstimator<S, MaxBetas, F> is the estimator of one friction model; Estimator<S, MaxBetas>
// holds the one that Config::friction names (the memory of the largest).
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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <variant>

#include <Eigen/Cholesky>

#include "drem/common.hpp"

// One call per sample: everything it calls inlined into it (the friction models made it large
// enough that GCC outlines the stage's products otherwise).
#ifndef DREM_HOT
#if defined(__GNUC__) && !defined(__clang__)
#define DREM_HOT [[gnu::flatten]]
#else
#define DREM_HOT
#endif
#endif
#include "drem/estimator/drem_stage.hpp"
#include "drem/models/mechanical/config.hpp"
#include "drem/models/mechanical/direction.hpp"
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
  S f = S(0);           ///< viscous friction [N m s] (asymmetric: the mean of f_pos and f_neg)
  S f_pos = S(0);       ///< viscous friction while theta' > 0 (f unless asymmetric)
  S f_neg = S(0);       ///< viscous friction while theta' < 0 (f unless asymmetric)
  S f_c = S(0);         ///< Coulomb friction [N m] (0 for the viscous model)
  S tau_L = S(0);       ///< load torque [N m]
  S w = S(1);           ///< the largest w_i of the finite-time estimator (1 before any excitation)
  S delta = S(0);       ///< Delta = det M of the newest sample
  bool active = false;  ///< data enter the estimator (t past the start)
  bool converged = false;  ///< every w_i < rho: the estimate is exact for exact data
  SampleStatus status = SampleStatus::first;
  long rejected = 0;  ///< samples rejected so far
  long skipped = 0;   ///< estimator steps refused for a non-finite Delta or Z (overflow)
  int direction = 0;  ///< detected direction of motion, -1, 0 (not moved yet) or +1 (not viscous)
  bool guarded = false;      ///< this sample had zero weight (near a reversal or standing)
  long reversals = 0;        ///< reversals detected so far
  long guarded_samples = 0;  ///< samples of the active phase given zero weight so far
  /// theta is the extension's least-squares solution (DremSettings::refine = rls, converged).
  bool refined = false;
};

/// The error bars of an Estimate (FrictionEstimator::error_bars(), on demand): the standard
/// deviation of each of its fields of the same name, and noise_sd, the standard deviation of
/// white torque noise that explains the residuals (noise on the angle included, as the torque
/// noise that would leave the same residual). NaN before the estimate has been certified over two
/// error-bar blocks, or with the instantaneous extension. They describe spread, not bias
/// (DremStage::covariance).
template <Real S>
struct ErrorBars {
  static constexpr S nan = std::numeric_limits<S>::quiet_NaN();
  S j = nan, f = nan, f_pos = nan, f_neg = nan, f_c = nan, tau_L = nan;
  S noise_sd = nan;
  /// noise_sd against the torque's own sample-to-sample noise, sqrt(mean (T_k - 2 T_(k-1) +
  /// T_(k-2))^2 / 6) over the certified samples (white noise of sd sigma gives 6 sigma^2; a
  /// torque smooth at the sample rate adds nothing): about 1 where the residual is the torque's
  /// white noise, above where the model leaves what that noise does not explain (a friction law
  /// it lacks, a load that changes, noise on the angle) or the noise is not white.
  S fit = nan;
  /// noise_sd against the RMS torque over the same samples (the residual's share of the signal).
  S relative_noise = nan;
};

/// The fit above which the model is said not to explain the data (drem estimate's warning), and
/// the share of the torque below which a residual is left alone: on exact data the sampled
/// regression's own error and the coulomb model's reversals leave up to 2 % of it (4.7 % with
/// noise of 1 % of the torque), which a torque without noise makes a large fit
/// (docs/mechanical.md).
inline constexpr double poor_fit = 2.0;
inline constexpr double fit_floor = 0.1;

/// Whether the data determine each parameter, in the model's order (first parameter_count()).
using Identified = std::array<bool, 5>;

/// Rows of the friction models' ridge (see FrictionEstimator::form_rows): one per coefficient
/// whose regressor vanishes when the axis moves one way only.
constexpr int ridge_rows(Friction f) {
  return f == Friction::viscous ? 0 : f == Friction::coulomb ? 1 : 3;
}

/// The estimator of one friction model.
template <Real S, int MaxBetas, Friction F, Real Time = double>
class FrictionEstimator {
 public:
  using Sample = mechanical::Sample<S, Time>;
  using Estimate = mechanical::Estimate<S, Time>;
  static constexpr int Q = parameter_count(F);
  static constexpr int channels = F == Friction::viscous ? 3 : F == Friction::coulomb ? 4 : 5;
  using Config = mechanical::Config<S, MaxBetas>;
  /// Extension, mixing and the finite-time estimator of the Q unknowns, one row per beta.
  using Stage = DremStage<S, MaxBetas + ridge_rows(F), Q>;
  using Rows = typename Stage::Rows;
  using Column = typename Stage::Column;
  using Theta = typename Stage::Theta;
  using Square = typename Stage::Square;

  /// Variance inflation above which a parameter counts as not identified: diag((D M D)^-1) with
  /// D = diag(M_ii^-1/2) is 1 for orthogonal regressors and 1 / (1 - R_i^2) in general, R_i the
  /// multiple correlation of regressor i with the others (1e6: R_i^2 > 1 - 1e-6).
  static constexpr double max_inflation = 1e6;

  explicit FrictionEstimator(const Config& cfg = Config{}) : cfg_(cfg), problems_(cfg.validate()) {
    if (!problems_.ok()) return;
    k_ = cfg_.betas.size();
    const Hold th = cfg_.theta_hold;
    typename Chain::Holds holds{};
    holds.fill(th);
    holds[2] = cfg_.torque_hold;
    if constexpr (F != Friction::viscous) holds[sign_ch] = Hold::zero_order;
    for (int b = 0; b < k_; ++b) chain_[b] = Chain(cfg_.betas[b], holds);
    drem_ = Stage(stage_settings(), cfg_.betas.smallest());
    start_after_ = cfg_.drem.start_time(cfg_.betas.smallest());
    start_after_time_ = Time(start_after_);
    guard_time_ = Time(cfg_.reversal_guard / cfg_.betas.smallest());
    S fastest = cfg_.betas[0];
    for (int b = 1; b < k_; ++b) fastest = std::max(fastest, cfg_.betas[b]);
    direction_ = Direction<S, Time>(cfg_.direction_hysteresis, Time(S(1) / fastest));
    phi_.setZero(k_ + ridge_rows(F), Q);
    psi_.setZero(k_ + ridge_rows(F));
    reset();
  }

  /// Back to the state after construction.
  void reset() {
    started_ = false;
    deferred_ = false;
    origin_ = Time(0);
    guard_until_ = -std::numeric_limits<Time>::infinity();
    first_direction_ = 0;
    seen_pos_ = seen_neg_ = false;
    torques_ = 0;
    roughness_ = torque_power_ = 0.0;
    roughness_count_ = 0;
    clock_.reset();
    est_ = Estimate{};
    if (!problems_.ok()) {
      est_.status = SampleStatus::invalid_config;
      return;
    }
    drem_.reset();
    publish_theta(drem_.theta());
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
  DREM_HOT const Estimate& update(const Sample& s, S h_given);

  /// update(s, h_given) in two halves, for a model that runs them in different contexts
  /// (pmsm::Estimator::update_filters and update_estimate; DremStage::extend and advance). The
  /// first: the checks, the direction, the chains, the rows and the extension. It returns the
  /// extension's M, N, or null when the sample ends there (rejected, an invalid configuration:
  /// estimate() says which); `first` says whether it was the first sample. The estimate() it
  /// leaves carries this sample's time, activity, direction and counts, not its parameters.
  DREM_HOT const typename Stage::Extended* filter(const Sample& s, S h_given, bool& first) {
    S h = S(0);
    const Prepared p = prepare(s, h_given, h);
    if (p == Prepared::ended) return nullptr;
    first = p == Prepared::first;
    stamp(s.t);
    return first ? &drem_.extend_first(phi_, psi_) : &drem_.extend(phi_, psi_, h);
  }
  /// The second: mixing and the estimator's step of length h from the extension (m, n) (at the
  /// first sample, mixing only), the parameters and the estimator's report written into `out`
  /// (its other fields left as they are). `first_direction`: first_direction() when filter() ran
  /// (the sign of the constant column's Coulomb term). False when the estimator refused the step.
  bool advance(const Square& m, const Theta& n, S h, bool first, int first_direction,
               Estimate& out) {
    bool ok = true;
    if (first) {
      drem_.advance_first(m, n);
    } else {
      ok = drem_.advance(m, n, h);
    }
    report(out, first_direction);
    return ok;
  }
  /// The direction of the first move (-1, +1; 0 before it): advance()'s first_direction.
  int first_direction() const { return first_direction_; }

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

  /// The error bars of the newest estimate: the stage's covariance of the unknowns mapped to the
  /// parameters (f of the asymmetric model the mean of f_pos and f_neg; tau_L = the constant
  /// column's unknown - f_c sigma_0); noise_sd from each filter row's mean square residual, which
  /// white torque noise of variance sigma^2 sampled every h leaves as sigma^2 h / (4 beta^3)
  /// (the energy of 1/(p+beta)^2's impulse response t e^(-beta t), for beta h << 1), divided by
  /// mu^2. O(Q^3): for a caller that reads them, not for every sample.
  ErrorBars<S> error_bars() const {
    ErrorBars<S> out;
    if (!problems_.ok()) return out;
    Matrix<double, Q, Q> c;
    const auto vif = inflation(drem_.m());  // for the covariance and identified() alike
    if (drem_.covariance(c, vif)) {
      auto sd = [](double v) { return v >= 0.0 ? S(std::sqrt(v)) : ErrorBars<S>::nan; };
      out.j = sd(c(0, 0));
      if constexpr (F == Friction::asymmetric) {
        out.f_pos = sd(c(1, 1));
        out.f_neg = sd(c(2, 2));
        out.f = sd(0.25 * (c(1, 1) + c(2, 2) + 2.0 * c(1, 2)));
      } else {
        out.f = out.f_pos = out.f_neg = sd(c(1, 1));
      }
      constexpr int k = Q - 1;
      if constexpr (F != Friction::viscous) {
        const double s0 = double(first_direction_);
        out.f_c = sd(c(k - 1, k - 1));
        out.tau_L = sd(c(k, k) + s0 * s0 * c(k - 1, k - 1) - 2.0 * s0 * c(k, k - 1));
      } else {
        out.tau_L = sd(c(k, k));
      }
      // A parameter the data do not determine has none: the ridge that holds it at its prior is
      // not information about it.
      if constexpr (F != Friction::viscous) {
        const Identified id = identified(vif);
        if (!id[0]) out.j = ErrorBars<S>::nan;
        if (!id[1]) out.f_pos = ErrorBars<S>::nan;
        if (!id[Q - 2]) out.f_c = ErrorBars<S>::nan;
        if (!id[Q - 1]) out.tau_L = ErrorBars<S>::nan;
        if constexpr (F == Friction::asymmetric) {
          if (!id[2]) out.f_neg = ErrorBars<S>::nan;
          if (!id[1] || !id[2]) out.f = ErrorBars<S>::nan;
        } else {
          out.f = out.f_neg = out.f_pos;
        }
      }
    }
    const double h = double(drem_.residual_step());
    const double mu = double(cfg_.drem.mu);
    double sum = 0.0;
    for (int b = 0; b < k_; ++b) {
      const double beta = double(cfg_.betas[b]);
      sum += double(drem_.residual_power(b)) * 4.0 * beta * beta * beta / h;
    }
    const double var = sum / (double(k_) * mu * mu);
    if (std::isfinite(var) && var >= 0.0) {
      out.noise_sd = S(std::sqrt(var));
      if (roughness_count_ > 0 && roughness_ > 0.0) {
        out.fit = S(std::sqrt(var / (roughness_ / (6.0 * double(roughness_count_)))));
      }
      if (roughness_count_ > 0 && torque_power_ > 0.0) {
        out.relative_noise = S(std::sqrt(var / (torque_power_ / double(roughness_count_))));
      }
    }
    return out;
  }

  /// Which parameters the data so far determine: each needs its regressor not collinear with the
  /// others in the extension's M (variance inflation below max_inflation), and motion of the kind
  /// that shows it: any motion for j and f, both directions for f_c and tau_L (one way only, only
  /// f_c sign + tau_L is seen), each direction for f_pos and f_neg.
  Identified identified() const {
    if (!problems_.ok()) return Identified{};
    return identified(inflation(drem_.m()));
  }

 private:
  Identified identified(const Inflation<Q>& vif) const {
    Identified id{};
    const bool moved = seen_pos_ || seen_neg_ || F == Friction::viscous;
    const bool both = seen_pos_ && seen_neg_;
    for (int i = 0; i < Q; ++i) {
      bool ok = vif.below(i, max_inflation) && moved;
      if constexpr (F != Friction::viscous) {
        if (i == Q - 2 || i == Q - 1) ok = ok && both;  // f_c, tau_L
      }
      if constexpr (F == Friction::asymmetric) {
        if (i == 1) ok = ok && seen_pos_;
        if (i == 2) ok = ok && seen_neg_;
      }
      id[std::size_t(i)] = ok;
    }
    return id;
  }

  static constexpr int sign_ch = 3;        // sign(theta'), zero-order hold
  static constexpr int pos_ch = 4;         // the positive part of the motion (asymmetric)
  using Chain = LagChain<S, 2, channels>;  // (theta relative to the last sample, 1, T[, sign, +])

  DremSettings<S, Q> stage_settings() const {
    const auto& d = cfg_.drem;
    // prior (j, f, tau_L): f for each viscous coefficient, 0 for f_c.
    Theta prior = Theta::Zero();
    prior(0) = d.prior(0);
    for (int i = 1; i < Q - 1; ++i) prior(i) = d.prior(1);
    if constexpr (F != Friction::viscous) prior(Q - 2) = S(0);
    prior(Q - 1) = d.prior(2);
    return d.with_prior(prior);
  }

  enum class Prepared { ended, first, step };
  // update()'s part before the stage: the checks, then the first sample's start or a later one's
  // chains and rows (its step into h). `ended`: rejected or invalid (est_ says which).
  Prepared prepare(const Sample& s, S h_given, S& h) {
    if (!problems_.ok()) {
      est_.status = SampleStatus::invalid_config;
      return Prepared::ended;
    }
    if (!(std::isfinite(s.t) && std::isfinite(s.theta) && std::isfinite(s.torque))) {
      reject(SampleStatus::rejected_non_finite);
      return Prepared::ended;
    }
    if (!started_) {
      start(s);
      return Prepared::first;
    }
    if (!(s.t > t_prev_)) {  // (both finite: t - t_prev > 0)
      reject(SampleStatus::rejected_time);
      return Prepared::ended;
    }
    h = h_given > S(0) ? h_given : clock_.step(t_prev_, s.t);

    // The chain is relative to theta_{k-1}: its input goes from 0 to the increment.
    S d;
    if (cfg_.theta_wrapped) {
      d = angle_.next(s.theta);
    } else {
      d = s.theta - raw_prev_;
      raw_prev_ = s.theta;
    }
    if constexpr (F == Friction::viscous) {
      const typename Chain::Signal v(d, S(1), s.torque);
      for (int b = 0; b < k_; ++b) chain_[b].step(v, h);
      rereference(d);
    } else {
      step_with_friction(s, d, h);
    }
    t_prev_ = s.t;
    form_rows(s.t);
    return Prepared::step;
  }

  void start(const Sample& s) {
    started_ = true;
    torque1_ = s.torque;
    torques_ = 1;
    t_prev_ = s.t;
    raw_prev_ = s.theta;
    if (!deferred_) origin_ = s.t;
    angle_.first(s.theta);
    direction_.reset(s.t);
    for (int b = 0; b < k_; ++b) {
      // At rest before the first sample: theta constant (relative to itself 0, steady state 0),
      // no torque, no motion, and the step 1(t) starting now.
      typename Chain::Signal v = Chain::Signal::Zero();
      v(1) = S(1);
      v(2) = s.torque;
      chain_[b].reset(v);
    }
    form_rows(s.t);
  }

  // The friction models' step: the direction first (its change enters the sign channel at the
  // estimated instant), then the chain, then the guard.
  void step_with_friction(const Sample& s, S d, S h) requires(F != Friction::viscous) {
    const int before = direction_.direction();
    const auto change = direction_.next(s.t, d);
    const int now = direction_.direction();
    if (first_direction_ == 0) first_direction_ = now;
    typename Chain::Signal v;
    v(0) = d;
    v(1) = S(1);
    v(2) = s.torque;
    // sign(theta') - sigma_0, sigma_0 the first direction: held over the step; a change is added
    // below at its instant (the first move from rest changes nothing).
    v(sign_ch) = before == 0 ? S(0) : S(before - first_direction_);
    S dpos = S(0);
    if constexpr (F == Friction::asymmetric) {
      // By the detected direction; before the first move is detected, by the step's own sign.
      dpos = (now > 0 || (now == 0 && d > S(0))) ? d : S(0);
      v(pos_ch) = dpos;
    }
    for (int b = 0; b < k_; ++b) chain_[b].step(v, h);
    if (change.changed) {
      const S tau = S(std::max(Time(0), s.t - change.at));
      if (before != 0) {
        for (int b = 0; b < k_; ++b) chain_[b].add_step(sign_ch, S(now - before), tau);
        ++est_.reversals;
      }
      guard_until_ = std::max(guard_until_, s.t + guard_time_);
    }
    if (direction_.standing(s.t)) guard_until_ = std::max(guard_until_, s.t + guard_time_);
    for (int b = 0; b < k_; ++b) {
      chain_[b].shift(0, d);
      if constexpr (F == Friction::asymmetric) chain_[b].shift(pos_ch, dpos);
    }
  }

  // The torque's second difference into ErrorBars::fit's sums, over the certified samples.
  void roughness(S torque) {
    if (torques_ >= 2 && drem_.converged() && !est_.guarded) {
      const double d2 = double(torque) - 2.0 * double(torque1_) + double(torque2_);
      roughness_ += d2 * d2;
      torque_power_ += double(torque) * double(torque);
      ++roughness_count_;
    }
    torque2_ = torque1_;
    torque1_ = torque;
    torques_ = std::min(torques_ + 1, 2);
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

  bool active(Time t) const { return !deferred_ && t - origin_ >= start_after_time_; }
  bool guarded(Time t) const {
    if constexpr (F == Friction::viscous) {
      return false;
    } else {
      return t < guard_until_ || direction_.direction() == 0;
    }
  }

  void form_rows(Time t) {
    bool on = active_ = active(t);
    if constexpr (F != Friction::viscous) {
      const bool data = on;
      on = on && !guarded(t);
      if (data && !on) ++est_.guarded_samples;
      if (on) {
        seen_pos_ = seen_pos_ || direction_.direction() > 0;
        seen_neg_ = seen_neg_ || direction_.direction() < 0;
      }
      est_.guarded = data && !on;
    }
    const S mu = on ? cfg_.drem.mu : S(0);
    for (int b = 0; b < k_; ++b) {
      const auto& ch = chain_[b];
      phi_(b, 0) = mu * ch.output(2, 2, 0);  // p^2/(p+beta)^2 [theta]
      if constexpr (F == Friction::asymmetric) {
        const S pos = ch.output(1, 2, pos_ch);         // p/(p+beta)^2 [theta+]
        phi_(b, 1) = mu * pos;                         // f_pos
        phi_(b, 2) = mu * (ch.output(1, 2, 0) - pos);  // f_neg: p/(p+beta)^2 [theta-]
      } else {
        phi_(b, 1) = mu * ch.output(1, 2, 0);  // p/(p+beta)^2 [theta]
      }
      if constexpr (F != Friction::viscous) phi_(b, Q - 2) = mu * ch.state(2, sign_ch);
      phi_(b, Q - 1) = mu * ch.state(2, 1);  // 1/(p+beta)^2 [1]
      psi_(b) = mu * ch.state(2, 2);         // 1/(p+beta)^2 [T]
    }
    if constexpr (F != Friction::viscous) ridge();
  }

  // The friction models' regressors of f_c (and of f_pos, f_neg) are exactly zero while the axis
  // has moved one way only: sign(theta') - sigma_0 is 0, and so is the motion of the other
  // direction. A zero column makes M singular and Delta zero, which would stop every unknown. So
  // each such coefficient gets a ridge row, eps (that coefficient - its prior) = 0, with eps 1e-6
  // of the largest entry of a column of the same unit (1/(p+beta)^2[1] for f_c, p/(p+beta)^2
  // [theta] for f_pos, f_neg): while its regressor is zero the coefficient stays at its prior and
  // M is block diagonal, so the others are estimated as by the viscous model; once the data carry
  // it, the ridge biases it by about 1e-12 relative.
  void ridge() {
    S one = S(0), speed = S(0);
    for (int b = 0; b < k_; ++b) {
      one = std::max(one, std::abs(phi_(b, Q - 1)));
      speed = std::max(speed, std::abs(phi_(b, 1)) + std::abs(phi_(b, Q - 3)));
    }
    const S eps = S(1e-6);
    const auto& prior = cfg_.drem.prior;
    int r = k_;
    phi_.row(r).setZero();
    phi_(r, Q - 2) = eps * one;
    psi_(r) = S(0);  // f_c's prior is 0
    if constexpr (F == Friction::asymmetric) {
      for (int c = 1; c <= 2; ++c) {
        ++r;
        phi_.row(r).setZero();
        phi_(r, c) = eps * speed;
        psi_(r) = eps * speed * prior(1);
      }
    }
  }

  // The parameters of th into out; first_direction: sigma_0.
  static void put_theta(Estimate& out, const Theta& th, int first_direction) {
    out.j = th(0);
    if constexpr (F == Friction::asymmetric) {
      out.f_pos = th(1);
      out.f_neg = th(2);
      out.f = (th(1) + th(2)) / S(2);
    } else {
      out.f = out.f_pos = out.f_neg = th(1);
    }
    // The constant column carries tau_L + f_c sigma_0 (sign(theta') - sigma_0 in f_c's column).
    if constexpr (F != Friction::viscous) {
      out.f_c = th(Q - 2);
      out.tau_L = th(Q - 1) - th(Q - 2) * S(first_direction);
    } else {
      out.tau_L = th(Q - 1);
    }
  }
  void publish_theta(const Theta& th) { put_theta(est_, th, first_direction_); }

  // What the stage reports: the parameters, w, Delta, convergence and the counts.
  void report(Estimate& out, int first_direction) const {
    put_theta(out, drem_.theta(), first_direction);
    out.w = drem_.w();
    out.delta = drem_.delta();
    out.converged = drem_.converged();
    out.skipped = drem_.skipped();
    out.refined = drem_.refined();
  }

  // The sample's own part of est_: its time, activity (form_rows()'s) and direction.
  void stamp(Time t) {
    est_.t = t;
    est_.active = active_;
    if constexpr (F != Friction::viscous) est_.direction = direction_.direction();
  }

  void publish(Time t, SampleStatus status) {
    est_.status = status;
    report(est_, first_direction_);
    stamp(t);
  }

  Config cfg_;
  Problems problems_;
  int k_ = 0;
  Chain chain_[MaxBetas];
  Stage drem_;
  AngleIncrement<S> angle_;
  Direction<S, Time> direction_;
  Rows phi_;
  Column psi_;
  Estimate est_;
  S start_after_ = S(0);
  StepClock<S, Time> clock_;
  Time t_prev_ = Time(0);
  Time origin_ = Time(0);
  Time guard_time_ = Time(0);
  Time guard_until_ = Time(0);
  S raw_prev_ = S(0);
  bool started_ = false;
  bool deferred_ = false;
  bool seen_pos_ = false, seen_neg_ = false;
  int first_direction_ = 0;  // sigma_0: the direction of the first move (0 before it)
  // The torque's second differences over the certified samples (ErrorBars::fit).
  S torque1_ = S(0), torque2_ = S(0);
  int torques_ = 0;
  double roughness_ = 0.0, torque_power_ = 0.0;
  long roughness_count_ = 0;
  Time start_after_time_ = Time(0);  // start_after_ as a time, compared with t - origin
  bool active_ = false;              // active() at the newest sample (form_rows)
};

// Out of the class, so that an explicit instantiation declaration (the end of this header) keeps
// it from being instantiated in every translation unit that uses the estimator.
template <Real S, int MaxBetas, Friction F, Real Time>
auto FrictionEstimator<S, MaxBetas, F, Time>::update(const Sample& s, S h_given)
    -> const Estimate& {
  S h = S(0);
  switch (prepare(s, h_given, h)) {
    case Prepared::first:
      drem_.first(phi_, psi_);
      publish(s.t, SampleStatus::first);
      return est_;
    case Prepared::step:
      break;
    default:
      return est_;
  }
  const bool stepped = drem_.step(phi_, psi_, h);
  if (drem_.error_bars_on()) roughness(s.torque);
  publish(s.t, stepped ? SampleStatus::accepted : SampleStatus::out_of_range);
  return est_;
}

/// The estimator of the friction model that Config::friction names.
template <Real S, int MaxBetas = 4, Real Time = double>
class Estimator {
 public:
  using Config = mechanical::Config<S, MaxBetas>;
  using Sample = mechanical::Sample<S, Time>;
  using Estimate = mechanical::Estimate<S, Time>;
  template <Friction F>
  using Of = FrictionEstimator<S, MaxBetas, F, Time>;

  explicit Estimator(const Config& cfg = Config{}) {
    switch (cfg.friction) {
      case Friction::coulomb:
        model_.template emplace<1>(cfg);
        break;
      case Friction::asymmetric:
        model_.template emplace<2>(cfg);
        break;
      default:  // viscous, or an unknown value that validate() reports
        model_.template emplace<0>(cfg);
        break;
    }
  }

  void reset() {
    visit([](auto& m) { m.reset(); });
  }
  void defer_start() {
    visit([](auto& m) { m.defer_start(); });
  }
  void set_origin(Time t) {
    visit([t](auto& m) { m.set_origin(t); });
  }
  const Estimate& update(const Sample& s) { return update(s, S(-1)); }
  const Estimate& update(const Sample& s, S h_given) {
    switch (model_.index()) {
      case 1:
        return std::get_if<1>(&model_)->update(s, h_given);
      case 2:
        return std::get_if<2>(&model_)->update(s, h_given);
      default:
        return std::get_if<0>(&model_)->update(s, h_given);
    }
  }

  /// What filter() hands to advance(): the extension's M, N (the model's leading q x q and q), the
  /// sample's report (estimate() after filter(): time, activity, direction, counts) and sigma_0.
  struct Handover {
    static constexpr int max_q = parameter_count(Friction::asymmetric);
    Matrix<S, max_q, max_q> m = Matrix<S, max_q, max_q>::Zero();
    Vector<S, max_q> n = Vector<S, max_q>::Zero();
    Estimate report;
    int first_direction = 0;
    bool first = false;
    bool extended = false;  ///< the sample reached the extension (not rejected)
  };
  /// FrictionEstimator::filter() of the model in use, into `out`; false when the sample ended
  /// before the extension (out.extended false, estimate() says why).
  bool filter(const Sample& s, S h_given, Handover& out) {
    return visit([&](auto& model) {
      using M = std::decay_t<decltype(model)>;
      constexpr int q = M::Q;
      const auto* e = model.filter(s, h_given, out.first);
      out.report = model.estimate();
      out.first_direction = model.first_direction();
      out.extended = e != nullptr;
      if (e) {
        for (int c = 0; c < q; ++c) {
          for (int r = 0; r < q; ++r) out.m(r, c) = e->m(r, c);
          out.n(c) = e->n(c);
        }
      }
      return out.extended;
    });
  }
  /// FrictionEstimator::advance() of the model in use from a Handover that reached the
  /// extension: out becomes its report with this step's parameters.
  bool advance(const Handover& in, S h, Estimate& out) {
    return visit([&](auto& model) {
      using M = std::decay_t<decltype(model)>;
      constexpr int q = M::Q;
      const typename M::Square m = in.m.template topLeftCorner<q, q>();
      const typename M::Theta n = in.n.template head<q>();
      out = in.report;
      return model.advance(m, n, h, in.first, in.first_direction, out);
    });
  }

  const Estimate& estimate() const {
    return visit([](const auto& m) -> const Estimate& { return m.estimate(); });
  }
  const Problems& problems() const {
    return visit([](const auto& m) -> const Problems& { return m.problems(); });
  }
  bool valid() const { return problems().ok(); }
  const Config& config() const {
    return visit([](const auto& m) -> const Config& { return m.config(); });
  }
  S start_after() const {
    return visit([](const auto& m) { return m.start_after(); });
  }
  Friction friction() const { return Friction(model_.index()); }
  /// Unknowns of the model in use (3, 4 or 5).
  int parameters() const { return parameter_count(friction()); }
  Identified identified() const {
    return visit([](const auto& m) { return m.identified(); });
  }
  /// FrictionEstimator::error_bars() of the model in use.
  ErrorBars<S> error_bars() const {
    return visit([](const auto& m) { return m.error_bars(); });
  }
  /// The estimator of friction model F, null when another is in use.
  template <Friction F>
  const Of<F>* as() const {
    return std::get_if<static_cast<std::size_t>(F)>(&model_);
  }

 private:
  // fn applied to the model in use, for a const or a mutable variant.
  template <typename Variant, typename Fn>
  static decltype(auto) on_model(Variant& v, Fn&& fn) {
    switch (v.index()) {
      case 1:
        return fn(*std::get_if<1>(&v));
      case 2:
        return fn(*std::get_if<2>(&v));
      default:
        return fn(*std::get_if<0>(&v));
    }
  }
  template <typename Fn>
  decltype(auto) visit(Fn&& fn) {
    return on_model(model_, fn);
  }
  template <typename Fn>
  decltype(auto) visit(Fn&& fn) const {
    return on_model(model_, fn);
  }

  std::variant<Of<Friction::viscous>, Of<Friction::coulomb>, Of<Friction::asymmetric>> model_;
};

// The project's own build compiles the common instances once (src/instances/mechanical.cpp) and
// defines DREM_PREBUILT_INSTANCES for its targets, so that each translation unit that uses the
// estimator does not compile the per-sample update again (docs/testing.md). Only update() is
// declared, the one member out of the class: the members defined in the class are inline and
// compiled where they are used all the same, and an instance of the whole class would compile
// the interrupt split's halves (filter, advance) for every friction model, which only the PMSM
// split calls. A translation unit built without exceptions (the no-exceptions checks) compiles
// its own, as any user's does.
#if defined(DREM_PREBUILT_INSTANCES) && defined(__cpp_exceptions)
extern template auto FrictionEstimator<double, 4, Friction::viscous, double>::update(const Sample&,
                                                                                     double)
    -> const Estimate&;
extern template auto FrictionEstimator<double, 4, Friction::coulomb, double>::update(const Sample&,
                                                                                     double)
    -> const Estimate&;
extern template auto FrictionEstimator<double, 4, Friction::asymmetric, double>::update(
    const Sample&, double) -> const Estimate&;
extern template auto FrictionEstimator<float, 4, Friction::viscous, double>::update(const Sample&,
                                                                                    float)
    -> const Estimate&;
extern template auto FrictionEstimator<float, 4, Friction::coulomb, double>::update(const Sample&,
                                                                                    float)
    -> const Estimate&;
extern template auto FrictionEstimator<float, 4, Friction::asymmetric, double>::update(
    const Sample&, float) -> const Estimate&;
#endif

}  // namespace dremlib::mechanical

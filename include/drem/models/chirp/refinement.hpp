// drem/models/chirp/refinement.hpp: the chirp's refinement on the signal model itself
// (Config::refine = Refine::rls; docs/chirp.md), started from the finite-time estimate.
//
// The finite-time estimate (estimator.hpp) is certified but uses the record through a double
// integral of the data, which under noise leaves it far above the Cramér-Rao bound
// (cramer_rao.hpp). The refinement fits y_k = A sin(w0 (tau_k - tau_r) + phi_r) + v_k,
// tau = t^n, by recursive Gauss-Newton with growing memory: recursive least squares on the model
// linearised at the current estimate (an extended Kalman filter without process noise), whose
// estimate is the least-squares fit of all samples since its start, efficient in white noise.
// phi_r is the phase at the reference tau_r, which moves with the data (below); the phase at
// t = 0 is phi = phi_r - w0 tau_r.
//
// It converges only from inside its basin: the phase error |w0 error| (tau - tau_r) must stay
// well below pi while the fit is linearised. So it starts in two steps:
//   1. warm-up: from the finite-time estimate at its start (start()), the linearised normal
//      equations F = sum g g^T, b = sum g e (g the gradient of the model, e the residual) are
//      accumulated without moving the linearisation point, over `warmup_periods` periods of
//      the signal in tau, short enough that a start within a few percent of w0 keeps the phase
//      error small;
//   2. the Gauss-Newton step d = F^-1 b is taken if it stays inside the basin: its phase change
//      over the warm-up |d_w0| (tau - tau_r) + |d_phi_r| at most pi/4, and the residual after it
//      at most a quarter of the signal's power. Otherwise the start failed (status failed; the
//      estimator starts again from its next estimate).
// Then every sample is one recursive step: with P = F^-1 (in units of the noise's variance),
//   k = P g / (1 + g^T P g),  theta += k e,  P -= k g^T P.
// Lock is watched by the residual power against the signal's, each averaged over about
// `warmup_periods` periods: above a quarter, the phase has slipped and the refinement stops
// (status failed).
//
// Error bars: the noise variance is the mean of e^2 / (1 + g^T P g) (each innovation's own
// variance in units of the noise), and the covariance of the estimate sigma^2 P: the least
// squares' covariance for white noise on y, the only noise this model has (y enters unfiltered).
// They describe spread, not a bias of the model.
//
// The reference tau_r moves to the current sample once tau - tau_r exceeds `rereference_periods`
// periods: phi_r <- phi_r + w0 (tau - tau_r), P <- J P J^T (exact), so the numbers stay of the
// size of the data's.
//
// Fixed size, no heap; the phase (w0 (tau - tau_r) + phi_r, up to 1e6 rad on long records) in
// Time, the rest in S.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "drem/common.hpp"

namespace dremlib::chirp {

/// What the refinement is doing.
enum class RefineStatus {
  off,         ///< not started (refine none, or the finite-time estimate not settled yet)
  warming_up,  ///< accumulating the warm-up's normal equations
  refined,     ///< the estimate is the refinement's
  failed,      ///< the last start left the basin or lost lock; starts again when settled
};

inline const char* to_string(RefineStatus s) {
  switch (s) {
    case RefineStatus::off:
      return "off";
    case RefineStatus::warming_up:
      return "warming_up";
    case RefineStatus::refined:
      return "refined";
    case RefineStatus::failed:
      return "failed";
  }
  return "?";
}

template <Real S, Real Time = double>
class ChirpRefinement {
 public:
  using Vec3 = Vector<S, 3>;
  using Mat3 = Matrix<S, 3, 3>;

  /// The estimator starts the refinement once the finite-time estimate's share of its initial
  /// error left (Estimate::w) is at most start_w, well before it is settled: the earlier the
  /// start, the more of the record the fit uses, and the warm-up's test decides whether the start
  /// was inside the basin.
  static constexpr S start_w = S(1e-2);
  /// Warm-up length, lock window and re-referencing in periods of the signal (in tau).
  static constexpr S warmup_periods = S(0.5);
  static constexpr S lock_periods = S(2);
  static constexpr S rereference_periods = S(8);
  /// The largest share of the signal's power the residual may keep (warm-up and lock).
  static constexpr S max_residual_share = S(0.25);
  /// Warm-ups, each from the point the last one's step reached, over twice its span: at least
  /// three, and up to six while the last step moved the phase (at the warm-up's end) by more than
  /// significant_steps of its own noise standard deviation plus converged_phase_change, so that
  /// the error the warm-ups leave is the noise's, not the linearisation's (Gauss-Newton converges
  /// quadratically only near the fit; a start with A 45 % off moved the phase by 0.17, 0.08 and
  /// 2.6e-3 rad in its first three).
  static constexpr int min_warmups = 3;
  static constexpr int max_warmups = 6;
  static constexpr S significant_steps = S(10);
  static constexpr S converged_phase_change = S(1e-7);
  /// Each warm-up twice the last one's span, up to this many periods.
  static constexpr S max_warmup_periods = S(2);

  void reset() { *this = ChirpRefinement{}; }

  RefineStatus status() const { return status_; }
  /// Starts (warm-up) taken so far.
  std::uint32_t starts() const { return starts_; }
  bool running() const {
    return status_ == RefineStatus::warming_up || status_ == RefineStatus::refined;
  }
  /// The estimator starts it at this sample (Estimate::w = w): not running and w <= start_w.
  bool starts_at(S w) const { return !running() && w <= start_w; }

  /// Starts the warm-up from an estimate (A, w0 > 0, phase psi = w0 tau + phi at tau).
  void start(S A, S w0, Time psi, Time tau) {
    if (!(A > S(0) && w0 > S(0)) || !std::isfinite(A) || !std::isfinite(w0) ||
        !std::isfinite(psi)) {
      return;
    }
    a_ = A;
    w_ = Time(w0);
    phi_r_ = wrap(psi);
    tau_r_ = tau;
    tau_start_ = tau;
    f_.setZero();
    b_.setZero();
    ee_ = yy_ = S(0);
    count_ = 0;
    e2_ = y2_ = S(0);
    noise_sum_ = S(0);
    noise_count_ = 0;
    warmups_done_ = 0;
    warmup_span_ = warmup_periods;
    status_ = RefineStatus::warming_up;
    ++starts_;
  }

  /// One sample (tau = t^n, y); a no-op unless running().
  void update(Time tau, S y) {
    if (!running()) return;
    const Time dtau = tau - tau_r_;
    const Time psi = w_ * dtau + phi_r_;
    const S s = S(std::sin(psi)), c = S(std::cos(psi));
    const S e = y - a_ * s;
    const Vec3 g(s, a_ * S(dtau) * c, a_ * c);
    const S period = S(2) * std::numbers::pi_v<S> / S(w_);
    if (status_ == RefineStatus::warming_up) {
      f_.noalias() += g * g.transpose();
      b_ += g * e;
      ee_ += e * e;
      yy_ += y * y;
      ++count_;
      if (S(tau - tau_start_) >= warmup_span_ * period && count_ >= 8) finish_warmup(tau);
      return;
    }
    // The recursive step.
    const Vec3 pg = p_ * g;
    const S sk = S(1) + g.dot(pg);
    const Vec3 k = pg / sk;
    a_ += k(0) * e;
    w_ += Time(k(1) * e);
    phi_r_ += Time(k(2) * e);
    p_.noalias() -= k * pg.transpose();
    p_ = S(0.5) * (p_ + p_.transpose()).eval();
    noise_sum_ += e * e / sk;
    ++noise_count_;
    // Lock: residual against signal power, averaged over about lock_periods periods.
    const S step = S(tau - last_tau_);
    last_tau_ = tau;
    const S keep = std::exp(-step / (lock_periods * period));
    e2_ = keep * e2_ + (S(1) - keep) * e * e;
    y2_ = keep * y2_ + (S(1) - keep) * y * y;
    if (!(e2_ <= max_residual_share * y2_) || !(a_ > S(0)) || !std::isfinite(S(w_))) {
      status_ = RefineStatus::failed;
      return;
    }
    if (S(dtau) >= rereference_periods * period) rereference(tau);
  }

  /// The estimate (valid when status() is refined): amplitude, w0 and the phase at t = 0 in
  /// [0, 2 pi).
  S A() const { return a_; }
  S omega0() const { return S(w_); }
  S phi() const { return S(wrap(phi_r_ - w_ * tau_r_)); }

  /// The noise's standard deviation from the innovations (NaN before two of them).
  S noise_sd() const {
    if (noise_count_ < 2) return std::numeric_limits<S>::quiet_NaN();
    return std::sqrt(noise_sum_ / S(noise_count_));
  }
  /// Standard deviations of A, w0 and phi (at t = 0).
  Vec3 sd() const {
    const S sigma = noise_sd();
    const S tr = S(tau_r_);
    const S var_phi = p_(2, 2) - S(2) * tr * p_(1, 2) + tr * tr * p_(1, 1);
    return sigma *
           Vec3(std::sqrt(p_(0, 0)), std::sqrt(p_(1, 1)), std::sqrt(std::max(var_phi, S(0))));
  }

 private:
  static Time wrap(Time x) {
    constexpr Time two_pi = Time(2) * std::numbers::pi_v<Time>;
    Time r = x - two_pi * std::floor(x / two_pi);
    if (r < Time(0)) r += two_pi;
    if (r >= two_pi) r -= two_pi;
    return std::isfinite(r) ? r : Time(0);
  }

  void finish_warmup(Time tau) {
    // F = D C D with a unit-diagonal C: the step and P = F^-1 whatever the parameters' scales.
    Vec3 d;
    for (int i = 0; i < 3; ++i) d(i) = f_(i, i) > S(0) ? S(1) / std::sqrt(f_(i, i)) : S(0);
    const Mat3 c = d.asDiagonal() * f_ * d.asDiagonal();
    const Eigen::LDLT<Mat3> ldlt(c);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > S(1e-6)).all() ||
        !(d.array() > S(0)).all()) {
      status_ = RefineStatus::failed;
      return;
    }
    const S span = S(tau - tau_r_);
    if (warmups_done_ == 0) {  // the first: amplitude and phase alone, linearly
      first_warmup(tau, span);
      return;
    }
    const Vec3 step = d.asDiagonal() * ldlt.solve(d.asDiagonal() * b_);
    const S residual = ee_ - b_.dot(step);  // the linearised fit's residual after the step
    const S phase_change = std::abs(step(1)) * span + std::abs(step(2));
    const bool inside = phase_change <= std::numbers::pi_v<S> / 4;
    if (!inside || !(residual <= max_residual_share * yy_) || !step.allFinite()) {
      status_ = RefineStatus::failed;
      return;
    }
    a_ += step(0);
    w_ += Time(step(1));
    phi_r_ += Time(step(2));
    // The step's phase change against the noise's share of it: its standard deviation from the
    // warm-up's residual, sigma^2 = residual / (count - 3), and F^-1.
    // The phase moved most at one end of the warm-up: by d_phi at its start, d_phi + span d_w0 at
    // its end; each against its standard deviation from the residual and F^-1.
    // F^-1 = D C^-1 D, column by column: a solve for a matrix of right-hand sides goes through
    // Eigen's blocked triangular solver, which references the heap (the embedded link refuses it).
    Mat3 f_inv;
    for (int i = 0; i < 3; ++i) {
      f_inv.col(i) = d.asDiagonal() * ldlt.solve(Vec3(d(i) * Vec3::Unit(i)));
    }
    const S noise_var = std::max(residual, S(0)) / S(count_ - 3);
    const S var_end = f_inv(2, 2) + S(2) * span * f_inv(1, 2) + span * span * f_inv(1, 1);
    const S significant =
        significant_steps * std::sqrt(noise_var * std::max({f_inv(2, 2), var_end, S(0)}));
    const S moved = std::max(std::abs(step(2)), std::abs(step(2) + span * step(1)));
    ++warmups_done_;
    if (warmups_done_ < min_warmups ||
        (warmups_done_ < max_warmups && moved > significant + converged_phase_change)) {
      phi_r_ = wrap(phi_r_ + w_ * (tau - tau_r_));
      next_warmup(tau);
      return;
    }

    p_ = f_inv;  // P = F^-1, already formed for the test above
    p_ = S(0.5) * (p_ + p_.transpose()).eval();
    noise_sum_ = std::max(residual, S(0));
    noise_count_ = count_ > 3 ? count_ - 3 : 0;
    e2_ = std::max(residual, S(0)) / S(count_);
    y2_ = yy_ / S(count_);
    last_tau_ = tau;
    status_ = a_ > S(0) ? RefineStatus::refined : RefineStatus::failed;
  }

  // The first warm-up fits y = alpha sin psi0 + beta cos psi0 at the start's w0, linear in
  // (alpha, beta): exact whatever the start's amplitude and phase, which Gauss-Newton in
  // (A, w0, phi) would carry into its w0 step (the w0 and phi columns scale with A). From F and b
  // of the linearisation at (A, w0, phi_r): sum s^2 = F00, sum s c = F02 / A, sum c^2 = F22 / A^2,
  // sum s y = b0 + A F00, sum c y = b2 / A + F02.
  void first_warmup(Time tau, S span) {
    const S a = a_;
    const S ss = f_(0, 0), sc = f_(0, 2) / a, cc = f_(2, 2) / (a * a);
    const S sy = b_(0) + a * f_(0, 0), cy = b_(2) / a + f_(0, 2);
    const S det = ss * cc - sc * sc;
    const S alpha = (cc * sy - sc * cy) / det, beta = (ss * cy - sc * sy) / det;
    const S residual = yy_ - alpha * sy - beta * cy;
    if (!(det > S(1e-6) * ss * cc) || !std::isfinite(alpha) || !std::isfinite(beta) ||
        !(residual <= max_residual_share * yy_)) {
      status_ = RefineStatus::failed;
      return;
    }
    a_ = std::sqrt(alpha * alpha + beta * beta);
    phi_r_ = wrap(phi_r_ + Time(std::atan2(beta, alpha)) + w_ * Time(span));
    ++warmups_done_;
    next_warmup(tau);
  }

  // The next warm-up from the point reached, over twice the span (at most max_warmup_periods).
  void next_warmup(Time tau) {
    tau_r_ = tau_start_ = tau;
    f_.setZero();
    b_.setZero();
    ee_ = yy_ = S(0);
    count_ = 0;
    warmup_span_ = std::min(S(2) * warmup_span_, max_warmup_periods);
  }

  void rereference(Time tau) {
    const Time dtau = tau - tau_r_;
    phi_r_ = wrap(phi_r_ + w_ * dtau);
    tau_r_ = tau;
    // phi_r' = phi_r + w0 dtau: J = [1 0 0; 0 1 0; 0 dtau 1], P <- J P J^T.
    Mat3 j = Mat3::Identity();
    j(2, 1) = S(dtau);
    p_ = j * p_ * j.transpose();
    p_ = S(0.5) * (p_ + p_.transpose()).eval();
  }

  RefineStatus status_ = RefineStatus::off;
  std::uint32_t starts_ = 0;
  S a_ = S(0);
  Time w_ = Time(0), phi_r_ = Time(0), tau_r_ = Time(0), tau_start_ = Time(0), last_tau_ = Time(0);
  Mat3 f_ = Mat3::Zero(), p_ = Mat3::Zero();
  Vec3 b_ = Vec3::Zero();
  S ee_ = S(0), yy_ = S(0), e2_ = S(0), y2_ = S(0), noise_sum_ = S(0);
  std::int64_t count_ = 0, noise_count_ = 0;
  int warmups_done_ = 0;
  S warmup_span_ = warmup_periods;
};

}  // namespace dremlib::chirp

// drem/models/chirp/estimator.hpp: amplitude, frequency and phase of y = A sin(w0 t^n + phi)
// ([Korotina2020]; tags: docs/references.md) by DREM, from samples of y.
//
// Chain, per sample (t_k, y_k), step h = t_k - t_{k-1} (or tau_k - tau_{k-1}, Config::clock):
//   regressor.hpp   mu = (1, (tau - tau_a)/kappa, -I2) from two running integrals (eq. 8-9)
//   m = T mu        T unit lower triangular: a change of coordinates (below); T = I at the start
//   Kreisselmeier   [Psi | N]' = -a [Psi | N] + [m m^T | m y]  (eq. 13), first-order hold on the
//                   products, exact per step (so Psi theta = N holds exactly whenever y = m^T theta
//                   holds at the samples: the accuracy is all in m); only the 6 + 3 distinct
//                   entries are filtered (Psi is symmetric: the same numbers, PackedKreisselmeier)
//   mix             Delta = det Psi, Z = adj(Psi) N = Delta theta~  (eq. 14), mix_symmetric() of
//                   mixing.hpp: the cofactors with the 6 distinct ones of a symmetric Psi formed
//                   once
//   Gradient        th_i <- c th_i + (1 - c) Z_i / Delta, c = exp(-gamma_i Delta^2 h)  (eq. 15)
//   recovery        x'(t_a) = T^T th (the scaled state at the anchor, regressor.hpp), moved to
//                   the newest sample, x = x(t_k) = Phi' x'(t_a) (scaled), then w0 = sqrt|x3|
//                   (eq. 11), A = sqrt(x1^2 + x2^2 / (n^2 t^(2n-2) x3)) (eq. 12, which holds at
//                   any t, with proj max(omega_min^2, x3) when omega_min > 0), and the phase,
//                   which the paper does not give: the signal's phase at t_k is
//                   psi = w0 t_k^n + phi = atan2(y(t_k), y'(t_k) / (w0 n t_k^(n-1))), so
//                   phi = psi - w0 t_k^n wrapped to [0, 2 pi) (signal/fast_math.hpp: to an ulp,
//                   std::atan2 for the edge cases; A by sqrt of the sum of squares where these
//                   cannot overflow or underflow, std::hypot elsewhere).
// Estimate::theta is x(t_a) = (y, y', w0^2) at the anchor t_a (eq. 6): the paper's theta while
// t_a = t0.
//
// Two exact changes of coordinates keep the numbers well conditioned on long records. Neither
// changes Delta, and with equal gains (the paper's) neither changes the estimates at all in
// exact arithmetic: the gradient step is then th <- c th + (1 - c) Psi^-1 N, linear in the
// coordinates, and det of each change is 1. They only change the rounding.
//  - Re-anchoring. With a fixed anchor, m grows like t^n and Psi like t^(2n) while Delta grows
//    only like t^(2n-2) (t >> 1/a), so det and adj cancel ever more digits, and every error of
//    the integrals reaches x(t0) through the lever arm tau - tau0. Once settled, and then every
//    `reanchor` seconds, the anchor moves to the current sample t_k: since mu_old = Phi'^T mu_new,
//    setting T <- T Phi'^T and restarting the integrals leaves m, Psi, N and the gradient
//    untouched.
//  - Decorrelation (Config::decorrelate). m3 = mu3 is close to the ramp -th2 mu2 / th3, nearly
//    collinear with m2, so cond(Psi) ~ (omega * memory)^2 (float fails on the paper's example by
//    t = 5 s). Whenever two columns of Psi have a correlation above 1/2, Psi = L D L^T is
//    factored (L unit lower triangular) and the coordinates change by R = L^-1:
//      T <- R T,  [Psi | N] <- [R Psi R^T | R N] (= [D | L^-1 N]),  th <- L^T th,
//    so that m3 becomes close to y/w0^2 and m2 a centred ramp. The gradient restarts from the
//    moved estimate (core Gradient); with different gains this would change its dynamics, so
//    validate() asks for equal gains.
//
// settled: the gradient's w_i = exp(-gamma_i int Delta^2) is the share of the initial error of
// th_i still left (exact without noise); settled means max_i w_i <= settle_w. At a change of
// coordinates the gradient restarts with w = 1, so the reported w is the product of its w and the
// w at every restart (exact for equal gains: all w_i are then equal).
//
// Refinement (Config::refine = Refine::rls; refinement.hpp): once w <= 1e-2, the least-squares
// fit of the signal model y = A sin(w0 t^n + phi) itself, by recursive Gauss-Newton from the
// finite-time estimate, after a warm-up that decides whether the start lies inside its basin.
// While Estimate::refined, A, omega0 and phi are its estimate, with A_sd, omega0_sd, phi_sd and
// noise_sd; theta, delta, w and settled stay the finite-time estimator's, so the certificate
// keeps its meaning. Estimate::refine_status says when it did not start or lost lock.
//
// Estimate::status (estimator/sample_status.hpp): first for the first sample taken (the extension
// starts, no gradient step), accepted, or out_of_range when the gradient refused a non-finite
// Delta or Z. Rejected samples (state unchanged): t or y not finite, t < t0, t not greater than
// the previous t, and any sample of an estimator whose configuration is invalid.
//
// Time stamps are of type Time, double by default for every model (Estimator<float>: float
// arithmetic, double time stamps; Estimator<float, float> for a target without double), see
// docs/chirp.md on float.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>

#include "drem/common.hpp"
#include "drem/estimator/gradient.hpp"
#include "drem/estimator/sample_status.hpp"
#include "drem/models/chirp/config.hpp"
#include "drem/models/chirp/refinement.hpp"
#include "drem/models/chirp/regressor.hpp"
#include "drem/regression/kreisselmeier.hpp"
#include "drem/regression/mixing.hpp"
#include "drem/signal/fast_math.hpp"
#include "drem/signal/step_clock.hpp"

namespace dremlib::chirp {

/// One measurement: the signal y at time t.
template <Real S, Real Time = double>
struct Sample {
  Time t = Time(0);
  S y = S(0);
};

/// What became of the last sample given to update(): the core's SampleStatus
/// (estimator/sample_status.hpp), under the name Status too.
using dremlib::SampleStatus;
using Status = dremlib::SampleStatus;
using dremlib::taken;
using dremlib::to_string;

template <Real S, Real Time = double>
struct Estimate {
  using Vec3 = Vector<S, 3>;
  Time t = Time(0);  ///< time of the last accepted sample (t0 before the first)
  S A = S(0);        ///< amplitude
  S omega0 = S(0);   ///< sqrt|th3|
  S phi = S(0);      ///< phase in [0, 2 pi)
  /// x(anchor) = (y, y', omega0^2) at t = anchor (the paper's theta while anchor = t0).
  Vec3 theta = Vec3::Zero();
  Time anchor = Time(0);
  S delta = S(0);  ///< det Psi after the last sample
  S w = S(1);      ///< share of the initial error still left (see the header)
  bool settled = false;
  SampleStatus status = SampleStatus::first;
  std::size_t samples = 0;         ///< samples taken
  std::size_t reanchors = 0;       ///< anchor moves so far
  std::size_t decorrelations = 0;  ///< changes of coordinates by L^-1 so far
  /// With Config::refine = rls (refinement.hpp): true while A, omega0 and phi are the
  /// refinement's; its status and starts; the standard deviations of A, omega0, phi and the
  /// noise's from its residuals (NaN unless refined).
  bool refined = false;
  RefineStatus refine_status = RefineStatus::off;
  std::uint32_t refine_starts = 0;
  S A_sd = std::numeric_limits<S>::quiet_NaN();
  S omega0_sd = std::numeric_limits<S>::quiet_NaN();
  S phi_sd = std::numeric_limits<S>::quiet_NaN();
  S noise_sd = std::numeric_limits<S>::quiet_NaN();
};

template <Real S, Real Time = double>
class Estimator {
 public:
  using Config = chirp::Config<S>;
  using Sample = chirp::Sample<S, Time>;
  using Estimate = chirp::Estimate<S, Time>;
  using Vec3 = Vector<S, 3>;
  using Mat3 = Matrix<S, 3, 3>;
  using Augmented = Matrix<S, 3, 4>;  // [Psi | N]
  /// The 6 + 3 distinct entries of [Psi | N] (Psi is symmetric), as the extension filters them:
  /// (Psi00, Psi10, Psi20, Psi11, Psi21, Psi22, N0, N1, N2) (PackedKreisselmeier).
  using Packed = typename PackedKreisselmeier<S, 3>::Packed;

  Estimator() : Estimator(Config{}) {}
  /// Takes all memory here; validate() is run once and its problems kept.
  explicit Estimator(const Config& cfg)
      : cfg_(cfg),
        problems_(cfg.validate()),
        reg_(Time(problems_.ok() ? cfg.n : S(3)), Time(problems_.ok() ? cfg.t0 : S(1)),
             problems_.ok() ? cfg.nodes : 2),
        ext_(problems_.ok() ? cfg.a : S(1), Hold::first_order) {
    gcfg_ = typename Gradient<S, 3>::Config(3);
    gcfg_.gamma = cfg.gamma;
    gcfg_.scaling.normalized = cfg.normalized;
    reset();
  }

  void reset() {
    reg_.reset();
    clock_.reset();
    ext_.reset(Packed::Zero(), Vec3::Zero(), S(0));
    gcfg_.theta0 = cfg_.prior;
    grad_ = Gradient<S, 3>(gcfg_);
    t_ = Mat3::Identity();
    w_carry_ = S(1);
    started_ = false;
    est_ = Estimate{};
    est_.t = est_.anchor = Time(cfg_.t0);
    anchor_tau_ = std::pow(Time(cfg_.t0), Time(cfg_.n));
    anchor_scale_ = S(1);
    refinement_.reset();
    recover();
    pending_ = false;
  }

  /// Takes one sample; no allocation, no throw. A rejected sample leaves the state unchanged and
  /// says why in status.
  const Estimate& update(const Sample& s) {
    const Taken k = take(s);
    if (k == Taken::none) return est_;
    recover();
    if (k == Taken::stepped && cfg_.refine == Refine::rls) refine(s.y);
    return est_;
  }

  /// update() without the recovery of A, omega0, phi, theta, w and settled from the state, for a
  /// caller that reads them rarely (opt-in; update() is unchanged). The state advances exactly as
  /// update()'s, the refinement included (it recovers the finite-time estimate at the sample it
  /// starts from, which it needs); estimate() then holds the sample's t, status, samples and
  /// delta, and the recovered fields of the last recovery, until recovered(). Returns the
  /// sample's status.
  SampleStatus update_state(const Sample& s) {
    const Taken k = take(s);
    if (k != Taken::none) pending_ = true;
    if (k == Taken::stepped && cfg_.refine == Refine::rls) {
      est_.w = w_now();  // what the refinement's start looks at, as recover() sets it
      if (refinement_.starts_at(est_.w)) {
        recover();
        pending_ = false;
      }
      refine(s.y);
    }
    return est_.status;
  }

  /// The estimate at the newest sample, recovered now where update_state() left it due: bit for
  /// bit what update() returns at the same sample.
  const Estimate& recovered() {
    if (pending_) {
      recover();
      if (est_.refined) publish_refinement();
      pending_ = false;
    }
    return est_;
  }

  const Estimate& estimate() const { return est_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }
  const Regressor<S, Time>& regressor() const { return reg_; }
  /// The gradient, in the current coordinates (its theta is T^-T x'(anchor)).
  const Gradient<S, 3>& gradient() const { return grad_; }
  /// The current change of coordinates m = T mu (unit lower triangular).
  const Mat3& coordinates() const { return t_; }
  /// [Psi | N] in the current coordinates.
  Augmented extension() const {
    Augmented a;
    a.template leftCols<3>() = Ext::psi(ext_.value());
    a.col(3) = ext_.value().template tail<3>();
    return a;
  }

 private:
  using Ext = PackedKreisselmeier<S, 3>;
  static constexpr S max_correlation = S(0.5);

  /// accepted, or why the sample is rejected (the state then stays as it is).
  SampleStatus admit(const Sample& s) const {
    if (!problems_.ok()) return SampleStatus::invalid_config;
    if (!std::isfinite(s.t) || !std::isfinite(s.y)) return SampleStatus::rejected_non_finite;
    if (s.t < Time(cfg_.t0)) return SampleStatus::rejected_before_t0;
    if (started_ && !(s.t > reg_.t())) return SampleStatus::rejected_time;
    return SampleStatus::accepted;
  }

  /// What became of a sample in take(): not taken, the first (the extension starts), or a step.
  enum class Taken { none, first, stepped };

  /// The sample's state update, all of update() but the recovery and the refinement.
  Taken take(const Sample& s) {
    if (const SampleStatus why = admit(s); why != SampleStatus::accepted) {
      est_.status = why;
      return Taken::none;
    }

    // The step in t with the stamps' rounding taken out (signal/step_clock.hpp); in tau the steps
    // differ anyway.
    const S h_t = started_ && cfg_.clock == Clock::t ? clock_.step(reg_.t(), s.t) : S(0);
    reg_.push(s.t, s.y);
    m_ = coordinates_times(reg_.mu());
    est_.t = s.t;
    ++est_.samples;
    est_.status = SampleStatus::accepted;
    if (!started_) {
      started_ = true;
      est_.status = SampleStatus::first;
      ext_.reset(m_, s.y);
      set_anchor();
      return Taken::first;
    }
    const S h = cfg_.clock == Clock::t ? h_t : S(reg_.last_gap());
    const Packed& e = ext_.step(m_, s.y, h);
    Vec3 z;
    const S delta = mix_symmetric(e, z);
    if (!grad_.update(delta, z, h)) est_.status = SampleStatus::out_of_range;
    est_.delta = delta;
    if (cfg_.decorrelate && correlated(e)) decorrelate(Ext::psi(e), s.y);
    if (cfg_.reanchor > S(0) && settled() && s.t - reg_.anchor() >= Time(cfg_.reanchor)) {
      t_ = t_ * reg_.transition().transpose();  // mu_old = Phi'^T mu_new: m is unchanged
      reg_.reanchor();
      set_anchor();
      ++est_.reanchors;
    }
    return Taken::stepped;
  }

  /// m = T mu for the unit lower triangular T (regressor.hpp: mu(0) = 1).
  Vec3 coordinates_times(const Vec3& mu) const {
    return Vec3(mu(0), t_(1, 0) * mu(0) + mu(1), t_(2, 0) * mu(0) + t_(2, 1) * mu(1) + mu(2));
  }

  S w_now() const { return w_carry_ * grad_.w().maxCoeff(); }
  bool settled() const { return w_now() <= cfg_.settle_w; }

  void set_anchor() {
    est_.anchor = reg_.anchor();
    anchor_tau_ = reg_.anchor_tau();
    anchor_scale_ = S(std::pow(reg_.anchor() / Time(cfg_.t0), Time(cfg_.n) - Time(1)));
  }

  /// sqrt(a^2 + b^2): the plain form where the squares can neither overflow nor lose digits to
  /// underflow, std::hypot elsewhere (and for inf, nan).
  static S norm2(S a, S b) {
    const S big = S(0.5) * std::sqrt(std::numeric_limits<S>::max());
    const S small = std::sqrt(std::numeric_limits<S>::min()) / std::numeric_limits<S>::epsilon();
    const S m = std::max(std::abs(a), std::abs(b));
    if (m <= big && m >= small) return std::sqrt(a * a + b * b);
    return std::hypot(a, b);
  }

  S projected(S th3) const {
    return cfg_.omega_min > S(0) ? std::max(cfg_.omega_min * cfg_.omega_min, th3) : std::abs(th3);
  }

  /// True when two columns of Psi (packed) are correlated beyond max_correlation.
  static bool correlated(const Packed& e) {
    const S lim = max_correlation * max_correlation;
    return e(1) * e(1) > lim * e(0) * e(3) || e(2) * e(2) > lim * e(0) * e(5) ||
           e(4) * e(4) > lim * e(3) * e(5);
  }

  /// Psi = L D L^T; when Psi is positive definite, changes the coordinates by L^-1 (see the
  /// header). Called when correlated().
  [[gnu::noinline]] void decorrelate(const Mat3& psi, S y) {
    const S d0 = psi(0, 0);
    if (!(d0 > S(0))) return;
    const S l10 = psi(1, 0) / d0;
    const S l20 = psi(2, 0) / d0;
    const S d1 = psi(1, 1) - l10 * psi(1, 0);
    if (!(d1 > S(0))) return;
    const S e21 = psi(2, 1) - l20 * psi(1, 0);
    const S l21 = e21 / d1;
    const S d2 = psi(2, 2) - l20 * psi(2, 0) - l21 * e21;
    if (!(d2 > S(0)) || !std::isfinite(l21)) return;
    Mat3 r = Mat3::Identity();  // L^-1
    r(1, 0) = -l10;
    r(2, 1) = -l21;
    r(2, 0) = l10 * l21 - l20;
    const Mat3 d = r * psi * r.transpose();
    const Vec3 nn = r * ext_.value().template tail<3>();
    m_ = r * m_;  // the held input, in the new coordinates
    ext_.reset(Ext::pack(d, nn), m_, y);
    const Vec3& th = grad_.theta();  // th <- R^-T th = L^T th
    gcfg_.theta0 = Vec3(th(0) + l10 * th(1) + l20 * th(2), th(1) + l21 * th(2), th(2));
    w_carry_ = w_now();
    grad_ = Gradient<S, 3>(gcfg_);
    t_ = r * t_;
    ++est_.decorrelations;
  }

  // A, omega0 and phi from the state at the newest sample, x'(t_k) = Phi' x'(t_a): the same in
  // exact arithmetic as at the anchor (A^2 = y^2 + (dy/dtau / w0)^2 is constant along the
  // signal), but taken where the data are, not extrapolated back to an anchor that may lie far
  // beyond a short memory.
  void recover() {
    const Vec3& th = grad_.theta();
    const Vec3 xa(th(0) + t_(1, 0) * th(1) + t_(2, 0) * th(2), th(1) + t_(2, 1) * th(2),
                  th(2));                      // scaled state x'(t_a) = T^T th (T unit lower)
    const Vec3 x = reg_.transition_times(xa);  // x'(t_k)
    const S kappa = reg_.kappa();
    const S th3 = projected(x(2));
    const S wp = std::sqrt(th3);
    est_.omega0 = std::sqrt(std::abs(x(2)));
    const S kw = kappa * wp;
    const S q = x(1) / kw;
    est_.A = norm2(x(0), q);
    constexpr Time two_pi = Time(2) * std::numbers::pi_v<Time>;
    // atan2(x0, q) = atan2(x0 kw, x1) for kw > 0: the division is then off the phase's chain.
    const S x0kw = x(0) * kw;
    const Time psi =
        Time(std::isfinite(x0kw) ? fast_atan2(x0kw, x(1)) : fast_atan2(x(0), q));  // w0 t_k^n + phi
    const Time raw = psi - Time(wp) * (anchor_tau_ + reg_.tau_since_anchor());
    constexpr Time inv_two_pi = Time(1) / two_pi;
    Time phi = raw - two_pi * std::floor(raw * inv_two_pi);
    if (phi < Time(0)) phi += two_pi;  // the rounding of raw / (2 pi) at a multiple of 2 pi
    if (phi >= two_pi) phi -= two_pi;
    if (!(phi >= Time(0) && phi < two_pi)) phi = Time(0);
    est_.phi = S(phi);
    est_.theta = Vec3(xa(0), xa(1) * anchor_scale_, xa(2));
    est_.w = w_now();
    est_.settled = est_.samples > 0 && est_.w <= cfg_.settle_w;
  }

  // The refinement (refinement.hpp) on this sample: started from the settled estimate when not
  // running, then its estimate published when it has one.
  void refine(S y) {
    const Time tau = anchor_tau_ + reg_.tau_since_anchor();
    if (refinement_.starts_at(est_.w)) {
      refinement_.start(est_.A, est_.omega0, Time(est_.omega0) * tau + Time(est_.phi), tau);
    }
    refinement_.update(tau, y);
    est_.refine_status = refinement_.status();
    est_.refine_starts = refinement_.starts();
    est_.refined = refinement_.status() == RefineStatus::refined;
    constexpr S nan = std::numeric_limits<S>::quiet_NaN();
    if (!est_.refined) {
      est_.A_sd = est_.omega0_sd = est_.phi_sd = est_.noise_sd = nan;
      return;
    }
    publish_refinement();
  }

  /// The refinement's estimate into est_ (while refined).
  void publish_refinement() {
    est_.A = refinement_.A();
    est_.omega0 = refinement_.omega0();
    est_.phi = refinement_.phi();
    const Vec3 sd = refinement_.sd();
    est_.A_sd = sd(0);
    est_.omega0_sd = sd(1);
    est_.phi_sd = sd(2);
    est_.noise_sd = refinement_.noise_sd();
  }

  Config cfg_;
  Problems problems_;
  Regressor<S, Time> reg_;
  StepClock<S, Time> clock_;
  Ext ext_;
  typename Gradient<S, 3>::Config gcfg_;
  Gradient<S, 3> grad_;
  Mat3 t_ = Mat3::Identity();
  Vec3 m_ = Vec3::Zero();
  S w_carry_ = S(1);
  Time anchor_tau_ = Time(1);
  S anchor_scale_ = S(1);
  bool started_ = false;
  ChirpRefinement<S, Time> refinement_;
  Estimate est_;
  bool pending_ = false;  // update_state() took a sample that recovered() has not recovered
};

}  // namespace dremlib::chirp

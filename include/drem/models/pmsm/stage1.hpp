// drem/models/pmsm/stage1.hpp: stage 1 of [Pyrkin2023], the electrical parameters
// eta_1 = (R, L, lambda_m) of a surface PMSM (its eqs. 4-11; tags: docs/references.md).
//
// From L i' = -R i - lambda_m n_p w J C(theta) + u (eq. 2) and n_p w J C(theta) = d/dt C(theta),
// the filter 1/(p+alpha) gives for each alpha (eqs. 4-5, in drem's column convention):
//     Psi_1 = 1/(p+alpha)[u]                                                     (2 x 1)
//     Phi_1 = [1/(p+alpha)[i], p/(p+alpha)[i], p/(p+alpha)[C(theta)]]            (2 x 3)
//     Psi_1 = Phi_1 eta_1,   C(theta) = (cos n_p theta, sin n_p theta)
// with p/(p+alpha)[x] = x - alpha 1/(p+alpha)[x] (no numeric derivative). The k alphas are stacked
// (2k x 3, eq. 6), multiplied by mu_1(t), every entry filtered by a/(p+a) (the paper's extra
// 50/(p+50)), then extension, mixing and the finite-time estimator (eqs. 7-10,
// estimator/drem_stage.hpp).
//
// Holds: u zero-order (the inverter; the voltage reported at t_k is the one applied over
// [t_k, t_{k+1}), so the step from t_{k-1} to t_k integrates u_{k-1}); i and C(theta)
// first-order by default. Each lag is stepped exactly for its hold
// (signal/lag_chain.hpp). What is left is the O(h^2) error of the line between samples; a parabola
// through three samples does not remove it for the current, whose slope jumps at every sample
// (the inverter's voltage steps there), see docs/pmsm.md.
//
// Initial state: the motor at rest before the first sample (i = 0, u = 0, C(theta) constant, so
// 1/(p+alpha)[C] starts at its steady state C(theta_0)/alpha). The regression is then exact from
// the first sample when the current starts at zero; otherwise the transient L i(0) e^{-alpha t}
// decays, which the automatic start waits out (15 time constants of the slowest filter).
#pragma once

#include <cmath>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/estimator/drem_stage.hpp"
#include "drem/models/pmsm/config.hpp"
#include "drem/signal/elementwise_lag.hpp"
#include "drem/signal/lag_chain.hpp"

namespace dremlib::pmsm {

template <Real S, int MaxAlphas = 4>
class Stage1 {
 public:
  static constexpr int MaxRows = 2 * MaxAlphas;
  using Config = Stage1Config<S, MaxAlphas>;
  using Two = Vector<S, 2>;
  using Vec3 = Vector<S, 3>;
  using Stack = Matrix<S, Eigen::Dynamic, 4, MaxRows, 4>;  // [Phi | Psi]
  /// Extension, mixing and the finite-time estimator of eta_1, two rows per alpha.
  using Stage = DremStage<S, MaxRows>;
  // 1/(p+alpha) of (i_alpha, i_beta, cos, sin, u_alpha, u_beta): one chain per alpha, one
  // exponential for all six channels, each with its own hold.
  using Lag = LagChain<S, 1, 6>;

  Stage1() = default;
  /// A configuration that the model's Config::validate() accepts (checked by DREM_ASSERT).
  explicit Stage1(const Config& cfg) : cfg_(cfg), k_(cfg.alphas.size()) {
    DREM_ASSERT(cfg.alphas.validate("alphas", 2).ok() && std::isfinite(cfg.post_filter) &&
                cfg.post_filter >= S(0) && cfg.drem.validate().ok());
    const Hold ih = cfg_.current_hold, ch = cfg_.angle_hold, vh = cfg_.voltage_hold;
    for (int a = 0; a < k_; ++a) lag_[a] = Lag(cfg_.alphas[a], {ih, ih, ch, ch, vh, vh});
    const S pf = cfg_.post_filter;
    post_ = ElementwiseLag<S, Eigen::Dynamic, 4, MaxRows, 4>(pf, pf, Hold::first_order, 2 * k_, 4);
    drem_ = Stage(cfg_.drem);
    slowest_ = cfg_.alphas.smallest();
    if (pf > S(0) && pf < slowest_) slowest_ = pf;
    start_after_ = cfg_.drem.start_time(slowest_);
    stack_.setZero(2 * k_, 4);
  }

  void reset() { drem_.reset(); }

  /// The first sample: current i, voltage u, C(theta); mu the data gate at this instant.
  void first(const Two& i, const Two& u, const Two& c, S mu) {
    for (int a = 0; a < k_; ++a) {
      typename Lag::States x0 = Lag::States::Zero();
      x0(0, 2) = c(0) / cfg_.alphas[a];
      x0(0, 3) = c(1) / cfg_.alphas[a];
      lag_[a].reset(x0, signal(i, u, c));
    }
    form(mu);
    post_.reset(stack_);
    drem_.first(phi(), psi());
  }

  /// One step of length h to the new sample. Returns false when the estimator refused the step.
  bool step(const Two& i, const Two& u, const Two& c, S mu, S h) {
    const typename Lag::Signal v = signal(i, u, c);
    for (int a = 0; a < k_; ++a) lag_[a].step(v, h);
    form(mu);
    if (cfg_.post_filter > S(0)) post_.step(stack_, h);
    return drem_.step(phi(), psi(), h);
  }

  const Vec3& theta() const { return drem_.theta(); }
  const Stage& drem() const { return drem_; }
  /// The stacked (post-filtered) regression of the newest sample: psi = phi eta_1 (views of the
  /// stack, 2k x 3 and 2k x 1).
  auto phi() const { return regression().template leftCols<3>(); }
  auto psi() const { return regression().col(3); }
  /// Seconds after the first sample at which data enter (mu_1 > 0).
  S start_after() const { return start_after_; }
  /// The slowest pole of the bank and post-filter [rad/s].
  S slowest_pole() const { return slowest_; }

 private:
  static typename Lag::Signal signal(const Two& i, const Two& u, const Two& c) {
    typename Lag::Signal v;
    v << i(0), i(1), c(0), c(1), u(0), u(1);
    return v;
  }
  void form(S mu) {
    for (int a = 0; a < k_; ++a) {
      const S alpha = cfg_.alphas[a];
      const Lag& lag = lag_[a];
      for (int ch = 0; ch < 2; ++ch) {
        const int r = 2 * a + ch;
        const S xi = lag.state(1, ch), xc = lag.state(1, 2 + ch);
        stack_(r, 0) = mu * xi;                                   // 1/(p+alpha)[i]
        stack_(r, 1) = mu * (lag.state(0, ch) - alpha * xi);      // p/(p+alpha)[i]
        stack_(r, 2) = mu * (lag.state(0, 2 + ch) - alpha * xc);  // p/(p+alpha)[C(theta)]
        stack_(r, 3) = mu * lag.state(1, 4 + ch);                 // 1/(p+alpha)[u]
      }
    }
  }
  /// [phi | psi]: the post-filtered stack, or the stack itself without the post-filter.
  const Stack& regression() const { return cfg_.post_filter > S(0) ? post_.value() : stack_; }

  Config cfg_;
  int k_ = 0;
  Lag lag_[MaxAlphas];
  ElementwiseLag<S, Eigen::Dynamic, 4, MaxRows, 4> post_;
  Stage drem_;
  Stack stack_;
  S slowest_ = S(0);
  S start_after_ = S(0);
};

}  // namespace dremlib::pmsm

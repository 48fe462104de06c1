// drem/baselines/kalman.hpp: a Kalman filter on the parameters, a baseline for DREM on the same
// regression Y = Phi theta (r rows per sample, n unknowns).
//
// State-space model of the unknowns, sampled at the regression's samples t_k (h = t_k - t_{k-1}):
//
//   theta_k = F(h) theta_{k-1} + w_k,   w_k ~ N(0, Q),   Q = q I (per sample)
//   Y_k     = Phi_k theta_k + v_k,      v_k ~ N(0, R I)  (R per row)
//
// with F(h) = exp(G h) for a known generator theta' = G theta (estimator/generator.hpp, in closed
// form; [Dang2021]'s parameters that are polynomials or sinusoids in time), F = I for constant
// parameters (G = 0: a random walk, the usual parameter-tracking Kalman filter). F(h) is the exact
// transition of the generator over the step, so with q = 0 and exact data the filter tracks
// theta(t) without lag. Predict: theta <- F theta, P <- F P F^T + Q; correct, row by row (exact for
// the diagonal R): K = P phi^T / (R + phi P phi^T), theta <- theta + K (y - phi theta),
// P <- P - K phi P. Prior: theta0, P0 = p0 I.
//
// With q = 0 and F = I this is recursive least squares with lambda = 1 and P0_rls = p0 / R
// (rls.hpp): the same gains, P_kalman = R P_rls. Only the ratios q / R and p0 / R change the
// estimate. Fixed-size storage; update() neither allocates nor throws; a non-finite sample or
// h <= 0 leaves the state as it was (Estimate::accepted false).
#pragma once

#include <cmath>

#include "drem/baselines/estimate.hpp"
#include "drem/common.hpp"
#include "drem/estimator/generator.hpp"

namespace dremlib::baselines {

template <Real S, int N, int MaxN = N>
struct KalmanConfig {
  using Vec = Vector<S, N, MaxN>;
  Generator<S, N, MaxN> generator;  ///< theta' = G theta; constant(n) for a random walk
  S process_noise = S(0);           ///< q >= 0: Q = q I per sample
  S measurement_noise = S(1);       ///< R > 0, per row
  S initial_covariance = S(1e4);    ///< p0 > 0: P0 = p0 I
  Vec theta0;                       ///< initial estimate

  KalmanConfig() = default;
  /// n constant parameters (random walk).
  explicit KalmanConfig(int n) : generator(Generator<S, N, MaxN>::constant(n)) {
    theta0.setZero(n);
  }
  explicit KalmanConfig(const Generator<S, N, MaxN>& g) : generator(g) { theta0.setZero(g.dim()); }

  int unknowns() const { return generator.dim(); }

  Problems validate() const {
    Problems p = generator.validate();
    p.check(!(process_noise >= S(0) && std::isfinite(process_noise)), "process_noise",
            "must be finite and >= 0");
    p.check(!(measurement_noise > S(0) && std::isfinite(measurement_noise)), "measurement_noise",
            "must be finite and > 0");
    p.check(!(initial_covariance > S(0) && std::isfinite(initial_covariance)), "initial_covariance",
            "must be finite and > 0");
    p.check(theta0.size() != generator.dim() || !theta0.allFinite(), "theta0",
            "needs one finite entry per generator state");
    return p;
  }
};

template <Real S, int N, int MaxN = N>
class Kalman {
 public:
  using Config = KalmanConfig<S, N, MaxN>;
  using Vec = Vector<S, N, MaxN>;
  using Square = Matrix<S, N, N, MaxN, MaxN>;
  using Estimate = baselines::Estimate<S, N, MaxN>;

  Kalman() = default;
  explicit Kalman(const Config& cfg) : cfg_(cfg), problems_(cfg.validate()) { reset(); }

  void reset() {
    if (!problems_.ok()) return;
    const int n = cfg_.unknowns();
    est_.samples = 0;
    est_.accepted = false;
    est_.theta = cfg_.theta0;
    p_.setIdentity(n, n);
    p_ *= cfg_.initial_covariance;
    f_.setIdentity(n, n);
    tmp_.setZero(n, n);
    pphi_.setZero(n);
    h_ = S(-1);
    first_ = true;
  }

  /// One sample: y (r), phi (r x n), h the time since the previous sample (ignored at the first).
  template <typename DY, typename DP>
  const Estimate& update(const Eigen::MatrixBase<DY>& y, const Eigen::MatrixBase<DP>& phi, S h) {
    est_.accepted = false;
    if (!problems_.ok() || !y.allFinite() || !phi.allFinite()) return est_;
    if (!first_ && !(h > S(0) && std::isfinite(h))) return est_;
    if (!first_) predict(h);
    first_ = false;
    Vec& theta = est_.theta;
    for (Eigen::Index r = 0; r < phi.rows(); ++r) {
      correct_by_row(theta, p_, pphi_, phi.row(r), S(y(r)), cfg_.measurement_noise);
    }
    symmetrize(p_);
    ++est_.samples;
    est_.accepted = true;
    return est_;
  }

  const Estimate& estimate() const { return est_; }
  const Vec& theta() const { return est_.theta; }
  const Square& covariance() const { return p_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }

 private:
  void predict(S h) {
    if (!cfg_.generator.is_constant()) {
      if (h != h_) {
        h_ = h;
        cfg_.generator.transition(h, f_);
      }
      est_.theta = (f_ * est_.theta).eval();
      tmp_.noalias() = f_ * p_;
      p_.noalias() = tmp_ * f_.transpose();
    }
    p_.diagonal().array() += cfg_.process_noise;
  }

  Config cfg_;
  Problems problems_;
  Estimate est_;
  Square p_, f_, tmp_;
  Vec pphi_;
  S h_ = S(-1);
  bool first_ = true;
};

}  // namespace dremlib::baselines

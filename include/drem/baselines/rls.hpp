// drem/baselines/rls.hpp: recursive least squares with a forgetting factor, a baseline for DREM on
// the same regression Y = Phi theta (r rows per sample, n unknowns, constant theta).
//
// The convention of MATLAB's recursiveLS (EstimationMethod 'ForgettingFactor'): with the
// forgetting factor lambda in (0, 1], the initial covariance P0 = p0 I (InitialParameterCovariance,
// default 1e4) and the initial estimate theta0 (InitialParameters, default 0), each sample's row
// phi (1 x n) and output y update
//
//   K = P phi^T / (lambda + phi P phi^T),   theta <- theta + K (y - phi theta),
//   P <- (P - K phi P) / lambda.
//
// A sample with r > 1 rows is one update of the matrix form K = P Phi^T (lambda I + Phi P
// Phi^T)^-1, done row by row: the first row with lambda, the others with 1 (equal in exact
// arithmetic, since the information matrix P^-1 <- lambda P^-1 + Phi^T Phi either way), so no r x r
// inverse is formed. theta_k minimises sum_j lambda^(k-j) |Y_j - Phi_j theta|^2 + lambda^k |theta -
// theta0|^2 / p0: with lambda = 1 this is the batch least-squares solution with a prior of weight 1
// / p0. The step length plays no part (forgetting is per sample, as in recursiveLS). P is kept
// symmetric. Fixed-size storage; update() neither allocates nor throws. A sample with a non-finite
// value leaves the state as it was (Estimate::accepted false).
#pragma once

#include <cmath>

#include "drem/baselines/estimate.hpp"
#include "drem/common.hpp"

namespace dremlib::baselines {

template <Real S, int N, int MaxN = N>
struct RlsConfig {
  using Vec = Vector<S, N, MaxN>;
  int n = N == Eigen::Dynamic ? 0 : N;  ///< unknowns
  S forgetting = S(1);                  ///< lambda in (0, 1] (recursiveLS ForgettingFactor)
  S initial_covariance = S(1e4);        ///< p0 > 0: P0 = p0 I (InitialParameterCovariance)
  Vec theta0;                           ///< initial estimate (InitialParameters); zero if empty

  RlsConfig() {
    if (n > 0) theta0.setZero(n);
  }
  explicit RlsConfig(int unknowns) : n(unknowns) { theta0.setZero(n); }

  Problems validate() const {
    Problems p;
    p.check(n < 1 || n > MaxN || (N != Eigen::Dynamic && n != N), "n",
            "the number of unknowns must be between 1 and the capacity");
    p.check(!(forgetting > S(0) && forgetting <= S(1)), "forgetting", "must be in (0, 1]");
    p.check(!(initial_covariance > S(0) && std::isfinite(initial_covariance)), "initial_covariance",
            "must be finite and > 0");
    p.check(theta0.size() != n || !theta0.allFinite(), "theta0", "needs n finite entries");
    return p;
  }
};

template <Real S, int N, int MaxN = N>
class Rls {
 public:
  using Config = RlsConfig<S, N, MaxN>;
  using Vec = Vector<S, N, MaxN>;
  using Row = Matrix<S, 1, N, 1, MaxN>;
  using Square = Matrix<S, N, N, MaxN, MaxN>;
  using Estimate = baselines::Estimate<S, N, MaxN>;

  Rls() = default;
  explicit Rls(const Config& cfg) : cfg_(cfg), problems_(cfg.validate()) { reset(); }

  void reset() {
    if (!problems_.ok()) return;
    est_.samples = 0;
    est_.accepted = false;
    est_.theta = cfg_.theta0;
    p_.setIdentity(cfg_.n, cfg_.n);
    p_ *= cfg_.initial_covariance;
    pphi_.setZero(cfg_.n);
  }

  /// One sample: y (r) and phi (r x n). h is not used (forgetting is per sample).
  template <typename DY, typename DP>
  const Estimate& update(const Eigen::MatrixBase<DY>& y, const Eigen::MatrixBase<DP>& phi,
                         S /*h*/ = S(0)) {
    est_.accepted = false;
    if (!problems_.ok() || !y.allFinite() || !phi.allFinite()) return est_;
    Vec& theta = est_.theta;
    for (Eigen::Index r = 0; r < phi.rows(); ++r) {
      const S lambda = r == 0 ? cfg_.forgetting : S(1);
      correct_by_row(theta, p_, pphi_, phi.row(r), S(y(r)), lambda);
      if (lambda != S(1)) p_ /= lambda;
    }
    if (phi.rows() == 0 && cfg_.forgetting != S(1)) p_ /= cfg_.forgetting;
    symmetrize(p_);
    ++est_.samples;
    est_.accepted = true;
    return est_;
  }

  const Estimate& estimate() const { return est_; }
  const Vec& theta() const { return est_.theta; }
  /// The covariance P (P^-1 is the forgetting-weighted information matrix).
  const Square& covariance() const { return p_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  Problems problems_;
  Estimate est_;
  Vec pphi_;
  Square p_;
};

}  // namespace dremlib::baselines

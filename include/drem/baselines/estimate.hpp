// drem/baselines/estimate.hpp: what every baseline estimator reports after a sample, and the
// correction by one measurement row that RLS and the Kalman filter share.
#pragma once

#include "drem/common.hpp"

namespace dremlib::baselines {

template <Real S, int N, int MaxN = N>
struct Estimate {
  Vector<S, N, MaxN> theta;  ///< the estimate of the regression's unknowns
  long samples = 0;          ///< samples taken
  bool accepted = false;     ///< whether update() took the last sample
};

/// The correction by one scalar measurement y = phi theta + v (phi a row of n), shared by RLS
/// (r = lambda, then P /= lambda) and the Kalman filter (r = R):
///   K = P phi^T / (r + phi P phi^T),  theta <- theta + K (y - phi theta),  P <- P - K phi P.
/// pphi (n) is workspace; nothing is allocated.
template <typename DT, typename DP, typename DW, typename DR, Real S>
void correct_by_row(Eigen::MatrixBase<DT>& theta, Eigen::MatrixBase<DP>& p,
                    Eigen::MatrixBase<DW>& pphi, const Eigen::MatrixBase<DR>& phi, S y, S r) {
  pphi.noalias() = p * phi.transpose();
  const S denom = r + phi.dot(pphi);
  const S e = y - phi.dot(theta);
  theta += pphi * (e / denom);
  p.noalias() -= (pphi / denom) * pphi.transpose();
}

/// P <- (P + P^T) / 2: keeps the covariance symmetric against rounding.
template <typename DP>
void symmetrize(Eigen::MatrixBase<DP>& p) {
  p = typename DP::Scalar(0.5) * (p + p.transpose()).eval();
}

}  // namespace dremlib::baselines

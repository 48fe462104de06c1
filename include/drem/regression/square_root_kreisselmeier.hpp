// drem/regression/square_root_kreisselmeier.hpp: Kreisselmeier's extension along a known
// generator theta' = G theta, in square-root form ([Kreisselmeier1977]; for [Dang2021]'s
// time-varying parameters).
//
// The equations of all past samples are carried to the newest one:
//     M_k = e^(-alpha h) F^T M_(k-1) F + h Phi_k^T Phi_k,
//     N_k = e^(-alpha h) F^T N_(k-1)   + h Phi_k^T Y_k,       F = exp(-G h).
// Each term is an exact equation in theta(t_k), because theta(t_j) = exp(G (t_j - t_k)) theta(t_k);
// so M_k theta(t_k) = N_k holds exactly at every sample, and the mixing's Z / Delta is the
// least-squares solution over all samples so far (forgotten at rate alpha). M and N are kept as
// R (upper triangular) and zeta with R^T R = M, R^T zeta = N, so that R theta(t_k) = zeta holds
// exactly and cond(R) is that of the stacked equations, not its square (which float cannot carry).
//
// Per step: R theta(t_(k-1)) = zeta and theta(t_(k-1)) = F theta(t_k) give (R F) theta(t_k) =
// zeta; R F is brought back to triangular form by Givens rotations (applied to zeta alike), R and
// zeta are scaled by e^(-alpha h / 2), and the sample's rows sqrt(h) (Phi_i, Y_i) are folded in by
// Givens rotations (the QR update of least squares). Mixing R theta = zeta (mixing.hpp) gives
// Delta = det R and Z = adj(R) zeta = Delta theta(t_k).
// What a row leaves after its rotations is its residual against the least-squares solution, so
// the residual sum of squares min_theta sum_j h_j |Y_j - Phi_j theta(t_j)|^2 (forgotten alike)
// is kept beside R and zeta at no cost: rss().
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <type_traits>

#include "drem/assert.hpp"
#include "drem/common.hpp"

namespace dremlib {

/// A known linear generator theta' = G theta as the extension uses it: exp(G h) written into a
/// square matrix e, and whether G = 0 (estimator/generator.hpp's Generator is one).
template <typename G, typename Square, typename S>
concept LinearGenerator = requires(const G& g, S h, Square& e) {
  g.transition(h, e);
  { g.is_constant() } -> std::convertible_to<bool>;
};

template <Real S, int Q, int MaxQ = Q>
class SquareRootKreisselmeier {
 public:
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;

  SquareRootKreisselmeier() = default;
  /// u unknowns; forgetting rate alpha >= 0 [1/s] (0: every sample kept).
  SquareRootKreisselmeier(int u, S forgetting) : u_(u), forgetting_(forgetting) {
    DREM_ASSERT(u >= 0 && std::isfinite(forgetting) && forgetting >= S(0));
    r_.setZero(u, u);
    zeta_.setZero(u);
    f_.setIdentity(u, u);
    tmp_.setZero(u, u);
    row_.setZero(u);
    f_h_ = S(-1);
  }

  /// No equation yet: R = 0, zeta = 0.
  void reset() {
    r_.setZero();
    zeta_.setZero();
    rss_ = S(0);
    time_ = S(0);
  }

  /// Carries R theta = zeta along the generator by h and folds in the sample's stacked regression
  /// Y = Phi theta (phi r x u, y r x 1). The generator is the same at every step (exp(-G h) is
  /// kept for the last h).
  template <typename Gen, typename DP, typename DY>
  requires LinearGenerator<Gen, Square, S>
  void step(const Gen& generator, const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y,
            S h) {
    if (!generator.is_constant()) {
      if (h != f_h_) {
        f_h_ = h;
        generator.transition(-h, f_);
      }
      tmp_.noalias() = r_ * f_;
      r_ = tmp_;
      for (int j = 0; j + 1 < u_; ++j) {
        for (int i = j + 1; i < u_; ++i) {
          if (r_(i, j) != S(0)) rotate(r_.row(j), zeta_(j), r_.row(i), zeta_(i), j);
        }
      }
    }
    if (forgetting_ > S(0)) {
      const S c = std::exp(S(-0.5) * forgetting_ * h);
      r_ *= c;
      zeta_ *= c;
      rss_ *= c * c;
      time_ *= c * c;
    }
    time_ += h;
    const S root_h = std::sqrt(h);
    for (Eigen::Index i = 0; i < phi.rows(); ++i) {
      row_ = root_h * phi.row(i).transpose();
      S rhs = root_h * y(i);
      for (int j = 0; j < u_; ++j) {
        if (row_(j) != S(0)) rotate(r_.row(j), zeta_(j), row_.transpose(), rhs, j);
      }
      rss_ += rhs * rhs;
    }
  }

  /// R (upper triangular, u x u) and zeta of R theta(t_k) = zeta.
  const Square& r() const { return r_; }
  const Vec& zeta() const { return zeta_; }
  /// The residual sum of squares of R theta = zeta's least-squares solution over every row so far
  /// (each weighted by its h, forgotten at alpha).
  S rss() const { return rss_; }
  /// The time the equations span, sum_j h_j (forgotten at alpha).
  S time() const { return time_; }

 private:
  // sqrt(x^2 + y^2): directly where the squares can neither overflow nor underflow (|x|, |y| in
  // [1e-150, 1e150] in double, [1e-18, 1e18] in float), std::hypot (several times the cost)
  // outside.
  static S norm2(S x, S y) {
    constexpr S hi = std::is_same_v<S, float> ? S(1e18) : S(1e150);
    constexpr S lo = std::is_same_v<S, float> ? S(1e-18) : S(1e-150);
    const S m = std::max(std::abs(x), std::abs(y));
    if (m < hi && m > lo) return std::sqrt(x * x + y * y);
    return std::hypot(x, y);
  }

  // The Givens rotation of rows (a, alpha) and (b, beta) that zeroes b(j), from column j on.
  template <typename RowA, typename RowB>
  void rotate(RowA&& a, S& alpha, RowB&& b, S& beta, int j) {
    const S r = norm2(a(j), b(j));
    if (r == S(0)) return;
    const S c = a(j) / r, s = b(j) / r;
    for (int k = j; k < u_; ++k) {
      const S x = a(k), y = b(k);
      a(k) = c * x + s * y;
      b(k) = c * y - s * x;
    }
    const S x = alpha;
    alpha = c * x + s * beta;
    beta = c * beta - s * x;
    b(j) = S(0);
  }

  int u_ = 0;
  S forgetting_ = S(0);
  Square r_, f_, tmp_;
  Vec zeta_, row_;
  S f_h_ = S(-1);
  S rss_ = S(0), time_ = S(0);
};

}  // namespace dremlib

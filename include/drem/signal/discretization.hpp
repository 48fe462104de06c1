// drem/signal/discretization.hpp: exact discretisation of x' = A x + B v for a declared hold.
//
// Over one step from t_k to t_k + h, with v linear in time (first-order hold) or constant
// (zero-order hold, column by column), the exact solution is
//
//   x_{k+1} = Ad x_k + Gnow v_k + Gnext v_{k+1},
//   Ad = e^{A h},  G1 = int_0^h e^{A (h-s)} B ds,  G2 = int_0^h e^{A (h-s)} B s ds,
//   zero-order column: Gnow = G1, Gnext = 0;  first-order column: Gnow = G1 - G2/h, Gnext = G2/h.
//
// Ad, G1 and G2 / h are blocks of one matrix exponential of the augmented system in normalised
// time tau = (t - t_k) / h, d/dtau [x; v; dv] = [[A h, B h, 0], [0, 0, I], [0, 0, 0]] [x; v; dv],
// dv = v_{k+1} - v_k
// (Eigen's scaling-and-squaring Pade exponential). The coefficients are cached: a step with the
// same h as the last one costs no exponential. Fixed-size storage: no heap, no exceptions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <unsupported/Eigen/MatrixFunctions>

#include "drem/common.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib {

template <Real S, int N, int M, int MaxN = N, int MaxM = M>
class Discretization {
 public:
  using StateMatrix = Matrix<S, N, N, MaxN, MaxN>;
  using InputMatrix = Matrix<S, N, M, MaxN, MaxM>;
  static constexpr int Aug = add_sizes(N, add_sizes(M, M));
  static constexpr int MaxAug = MaxN + 2 * MaxM;
  using AugMatrix = Matrix<S, Aug, Aug, MaxAug, MaxAug>;

  Discretization() {
    aug_.setZero();
    exp_.setZero();
    ad_.setZero();
    now_.setZero();
    next_.setZero();
  }

  /// A is n x n, B is n x m; holds[j] is the hold of input j (first m entries used).
  Discretization(const StateMatrix& a, const InputMatrix& b, const std::array<Hold, MaxM>& holds)
      : a_(a), b_(b), holds_(holds) {
    const Eigen::Index n = a.rows(), m = b.cols();
    aug_.setZero(n + 2 * m, n + 2 * m);
    exp_.setZero(n + 2 * m, n + 2 * m);
    ad_.setIdentity(n, n);
    now_.setZero(n, m);
    next_.setZero(n, m);
  }

  /// Coefficients for a step of length h (> 0); recomputed only when h changes.
  void prepare(S h) {
    if (h == h_) return;
    h_ = h;
    ++exponentials_;
    const Eigen::Index n = a_.rows(), m = b_.cols();
    aug_.setZero();
    aug_.topLeftCorner(n, n) = a_ * h;
    aug_.block(0, n, n, m) = b_ * h;
    aug_.block(n, n + m, m, m).setIdentity();
    // In time tau = (t - t_k) / h with state [x; v; v_{k+1} - v_k], the augmented matrix is
    // [[A h, B h, 0], [0, 0, I], [0, 0, 0]]; the top row of its exponential is [Ad, G1, G2 / h].
    exp_ = aug_.exp();
    ad_ = exp_.topLeftCorner(n, n);
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto g1 = exp_.block(0, n + j, n, 1);
      const auto g2_over_h = exp_.block(0, n + m + j, n, 1);
      if (holds_[static_cast<std::size_t>(j)] == Hold::zero_order) {
        now_.col(j) = g1;
        next_.col(j).setZero();
      } else {
        now_.col(j) = g1 - g2_over_h;
        next_.col(j) = g2_over_h;
      }
    }
  }

  const StateMatrix& ad() const { return ad_; }
  const InputMatrix& now() const { return now_; }
  const InputMatrix& next() const { return next_; }
  S step_length() const { return h_; }
  /// How many matrix exponentials prepare() has computed (one per change of h).
  std::size_t exponentials() const { return exponentials_; }
  const StateMatrix& a() const { return a_; }
  const InputMatrix& b() const { return b_; }

 private:
  StateMatrix a_;
  InputMatrix b_;
  std::array<Hold, MaxM> holds_{};
  S h_ = S(-1);
  std::size_t exponentials_ = 0;
  AugMatrix aug_, exp_;
  StateMatrix ad_;
  InputMatrix now_, next_;
};

}  // namespace dremlib

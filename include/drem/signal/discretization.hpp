// drem/signal/discretization.hpp: exact discretisation of x' = A x + B v for a declared hold.
//
// Over one step from t_k to t_k + h, with v linear in time (first-order hold) or constant
// (zero-order hold, column by column), the exact solution is
//
//   x_{k+1} = x_k + D x_k + Gnow v_k + Gnext v_{k+1},   D = e^{A h} - I,
//   G1 = int_0^h e^{A (h-s)} B ds,  G2 = int_0^h e^{A (h-s)} B s ds,
//   zero-order column: Gnow = G1, Gnext = 0;  first-order column: Gnow = G1 - G2/h, Gnext = G2/h.
//
// D, G1 and G2 / h are blocks of expm1 (= exp - I) of the augmented system in normalised time
// tau = (t - t_k) / h, d/dtau [x; v; dv] = [[A h, B h, 0], [0, 0, I], [0, 0, 0]] [x; v; dv] with
// dv = v_{k+1} - v_k. Filters step in this increment form: D and the G's are small when the
// filter is slow against the sampling rate, and forming e^{A h} and then subtracting I would
// leave them with a relative error of eps / (l h). So expm1 of the augmented matrix X is
// evaluated directly: the Taylor series of phi_1 on X / 2^s (norm <= 1/2, degree 16, remainder
// below 1e-20), then s doublings expm1(2Y) = expm1(Y) (expm1(Y) + 2 I), which keep small blocks'
// relative accuracy. The coefficients are always computed in double (also for float filters, so
// that each float coefficient is accurate to float epsilon of itself) and cached: a step with the
// same h as the last one computes nothing. Fixed-size storage: no heap, no exceptions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "drem/common.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib {

namespace detail {

/// out = e^X - I for a square X (x is overwritten), accurate for small blocks; t is scratch.
template <typename Mat>
void expm1_matrix(Mat& x, Mat& out, Mat& t) {
  using S = typename Mat::Scalar;
  const Eigen::Index n = x.rows();
  const S norm = n ? x.cwiseAbs().rowwise().sum().maxCoeff() : S(0);
  int s = 0;
  S scale = S(1);
  while (norm * scale > S(0.5) && s < 1100) {
    scale *= S(0.5);
    ++s;
  }
  x *= scale;
  // phi_1(X) = sum_k X^k / (k+1)! by Horner into out, then expm1(X) = X phi_1(X).
  out.setIdentity(n, n);
  for (int k = 16; k >= 1; --k) {
    t.noalias() = x * out;
    out = t / S(k + 1);
    out.diagonal().array() += S(1);
  }
  t.noalias() = x * out;
  out = t;
  for (int i = 0; i < s; ++i) {
    t = out;
    t.diagonal().array() += S(2);
    x.noalias() = out * t;
    out = x;
  }
}

}  // namespace detail

template <Real S, int N, int M, int MaxN = N, int MaxM = M>
class Discretization {
 public:
  using StateMatrix = Matrix<S, N, N, MaxN, MaxN>;
  using InputMatrix = Matrix<S, N, M, MaxN, MaxM>;
  static constexpr int Aug = add_sizes(N, add_sizes(M, M));
  static constexpr int MaxAug = MaxN + 2 * MaxM;
  using AugMatrix = Matrix<double, Aug, Aug, MaxAug, MaxAug>;

  Discretization() {
    for (StateMatrix* m : {&d_, &ad_}) m->setZero();
    now_.setZero();
    next_.setZero();
  }

  /// A is n x n, B is n x m; holds[j] is the hold of input j (first m entries used).
  Discretization(const StateMatrix& a, const InputMatrix& b, const std::array<Hold, MaxM>& holds)
      : a_(a.template cast<double>()), b_(b.template cast<double>()), holds_(holds) {
    const Eigen::Index n = a.rows(), m = b.cols();
    d_.setZero(n, n);
    ad_.setIdentity(n, n);
    now_.setZero(n, m);
    next_.setZero(n, m);
  }

  /// Coefficients for a step of length h (> 0); recomputed only when h changes.
  void prepare(S h) {
    if (h == h_) return;
    h_ = h;
    ++exponentials_;
    const double hd = static_cast<double>(h);
    const Eigen::Index n = a_.rows(), m = b_.cols(), na = n + 2 * m;
    // The augmented matrices live on the stack only while the coefficients are formed, so a
    // filter keeps just its coefficients (an estimator with many filters stays small).
    AugMatrix x = AugMatrix::Zero(na, na), e(na, na), t(na, na);
    x.topLeftCorner(n, n) = a_ * hd;
    x.block(0, n, n, m) = b_ * hd;
    x.block(n, n + m, m, m).setIdentity();
    detail::expm1_matrix(x, e, t);
    d_ = e.topLeftCorner(n, n).template cast<S>();
    ad_ = d_;
    ad_.diagonal().array() += S(1);
    for (Eigen::Index j = 0; j < m; ++j) {
      const auto g1 = e.block(0, n + j, n, 1);
      const auto g2_over_h = e.block(0, n + m + j, n, 1);
      if (holds_[static_cast<std::size_t>(j)] == Hold::zero_order) {
        now_.col(j) = g1.template cast<S>();
        next_.col(j).setZero();
      } else {
        now_.col(j) = (g1 - g2_over_h).template cast<S>();
        next_.col(j) = g2_over_h.template cast<S>();
      }
    }
  }

  /// e^{A h} - I, the increment matrix (accurate to epsilon of itself).
  const StateMatrix& ad_minus_identity() const { return d_; }
  /// e^{A h}.
  const StateMatrix& ad() const { return ad_; }
  const InputMatrix& now() const { return now_; }
  const InputMatrix& next() const { return next_; }
  S step_length() const { return h_; }
  /// How many coefficient sets prepare() has computed (one per change of h).
  std::size_t exponentials() const { return exponentials_; }

 private:
  Matrix<double, N, N, MaxN, MaxN> a_;
  Matrix<double, N, M, MaxN, MaxM> b_;
  std::array<Hold, MaxM> holds_{};
  S h_ = S(-1);
  std::size_t exponentials_ = 0;
  StateMatrix d_, ad_;
  InputMatrix now_, next_;
};

}  // namespace dremlib

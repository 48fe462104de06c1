// drem/regression/kreisselmeier.hpp: Kreisselmeier's regressor extension (SPEC 1.1; seed 001).
//
// From a regression Y = Phi theta (r x 1, r x q) it builds the square one
//   Psi' = -a Psi + Phi^T Phi,   N' = -a N + Phi^T Y,   Psi(0) = 0, N(0) = 0,
// so that Psi theta = N for all t whenever Y = Phi theta (for seed 001, r = 1: m m^T and m y).
//
// Sampled data: the products Phi^T Phi and Phi^T Y are held first-order (or zero-order) between
// samples and each entry is filtered by 1/(p+a) exactly (elementwise_lag.hpp). Because the filter
// and the hold are linear and the same for both, Psi_k theta = N_k holds exactly at every sample
// whenever Y_k = Phi_k theta holds at the samples: the extension itself adds no error.
// Psi is symmetric, so only its upper triangle is formed and filtered: the q (q + 1) / 2 + q
// distinct entries (9 instead of 12 for q = 3), packed column by column, then N.
#pragma once

#include "drem/common.hpp"
#include "drem/regression/regression.hpp"
#include "drem/signal/elementwise_lag.hpp"

namespace dremlib {

template <Real S, int Q, int MaxQ = Q>
class Kreisselmeier {
 public:
  /// Distinct entries of [Psi | N]: the upper triangle of Psi, then N.
  static constexpr int packed_size(int q) {
    return q == Eigen::Dynamic ? Eigen::Dynamic : q * (q + 3) / 2;
  }
  static constexpr int P = packed_size(Q);
  static constexpr int MaxP = MaxQ * (MaxQ + 3) / 2;
  using Packed = Matrix<S, P, 1, MaxP, 1>;
  using Square = SquareRegression<S, Q, MaxQ>;

  Kreisselmeier() = default;

  /// a >= 0 is the forgetting rate; q the number of unknowns (needed when Q is Dynamic).
  explicit Kreisselmeier(S a, Hold hold = Hold::first_order, Eigen::Index q = Q)
      : lag_(a, S(1), hold, q * (q + 3) / 2, 1) {
    products_.setZero(q * (q + 3) / 2);
    out_.m.setZero(q, q);
    out_.n.setZero(q);
  }

  /// Products of the first sample; the extension starts from zero.
  template <typename DerivedPhi, typename DerivedY>
  void reset(const Eigen::MatrixBase<DerivedPhi>& phi, const Eigen::MatrixBase<DerivedY>& y) {
    form(phi, y);
    lag_.reset(products_);
    split();
  }

  /// Advances by h to the sample (phi, y) and returns (Psi, N).
  template <typename DerivedPhi, typename DerivedY>
  const Square& step(const Eigen::MatrixBase<DerivedPhi>& phi, const Eigen::MatrixBase<DerivedY>& y,
                     S h) {
    form(phi, y);
    lag_.step(products_, h);
    split();
    return out_;
  }

  /// Scales the stored extension by s (Psi, N and the held products alike): the regression
  /// Psi theta = N is unchanged. Used to keep long records inside the floating-point range.
  void rescale(S s) {
    const Packed x = lag_.value() * s;
    const Packed v = lag_.input() * s;
    lag_.reset(x, v);
    split();
  }

  const Square& extended() const { return out_; }

 private:
  template <typename DerivedPhi, typename DerivedY>
  void form(const Eigen::MatrixBase<DerivedPhi>& phi, const Eigen::MatrixBase<DerivedY>& y) {
    packed_products(phi, y, products_);
  }
  void split() { unpack_products(lag_.value(), out_.m, out_.n); }

  ElementwiseLag<S, P, 1, MaxP, 1> lag_;
  Packed products_;
  Square out_;
};

}  // namespace dremlib

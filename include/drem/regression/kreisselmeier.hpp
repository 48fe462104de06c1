// drem/regression/kreisselmeier.hpp: Kreisselmeier's regressor extension
// ([Kreisselmeier1977]; [Korotina2020] eq. 13).
//
// From a regression Y = Phi theta (r x 1, r x q) it builds the square one
//   Psi' = -a Psi + Phi^T Phi,   N' = -a N + Phi^T Y,   Psi(0) = 0, N(0) = 0,
// so that Psi theta = N for all t whenever Y = Phi theta ([Korotina2020]: r = 1, m m^T and m y).
//
// Sampled data: the products Phi^T Phi and Phi^T Y are held first-order (or zero-order) between
// samples and each entry is filtered by 1/(p+a) exactly (elementwise_lag.hpp). Because the filter
// and the hold are linear and the same for both, Psi_k theta = N_k holds exactly at every sample
// whenever Y_k = Phi_k theta holds at the samples: the extension itself adds no error.
// All q (q + 1) entries are filtered although Psi is symmetric: filtering only the q (q + 3) / 2
// distinct ones takes fewer instructions but runs slower (docs/performance.md), probably because
// the products are then stored entry by entry and loaded back in pairs by the vectorised filter,
// which defeats store-to-load forwarding (no hardware counters here to confirm it).
#pragma once

#include <cmath>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/regression/regression.hpp"
#include "drem/signal/elementwise_lag.hpp"

namespace dremlib {

template <Real S, int Q, int MaxQ = Q>
class Kreisselmeier {
 public:
  static constexpr int Cols = add_sizes(Q, 1);
  static constexpr int MaxCols = MaxQ + 1;
  using Augmented = Matrix<S, Q, Cols, MaxQ, MaxCols>;  // [Phi^T Phi | Phi^T Y]
  using Square = SquareRegression<S, Q, MaxQ>;

  Kreisselmeier() = default;

  /// a >= 0 is the forgetting rate; q the number of unknowns (needed when Q is Dynamic).
  explicit Kreisselmeier(S a, Hold hold = Hold::first_order, Eigen::Index q = Q)
      : lag_(a, S(1), hold, q, q + 1), q_(q) {
    DREM_ASSERT(q >= 0 && (Q == Eigen::Dynamic || q == Q));
    products_.setZero(q, q + 1);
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
    Augmented x = lag_.value() * s;
    Augmented v = lag_.input() * s;
    lag_.reset(x, v);
    split();
  }

  const Square& extended() const { return out_; }

 private:
  template <typename DerivedPhi, typename DerivedY>
  void form(const Eigen::MatrixBase<DerivedPhi>& phi, const Eigen::MatrixBase<DerivedY>& y) {
    normal_equations_into(phi, y, products_.leftCols(q_), products_.col(q_));
  }
  void split() {
    out_.m = lag_.value().leftCols(q_);
    out_.n = lag_.value().col(q_);
  }

  ElementwiseLag<S, Q, Cols, MaxQ, MaxCols> lag_;
  Eigen::Index q_ = Q;
  Augmented products_;
  Square out_;
};

}  // namespace dremlib

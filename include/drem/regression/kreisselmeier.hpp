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
//
// Two forms of the same filter. Kreisselmeier filters all q (q + 1) entries and hands out the
// full (Psi, N) for mix(); PackedKreisselmeier filters only the q (q + 3) / 2 distinct ones (Psi is
// symmetric: the same numbers), packed as Psi's lower triangle by columns and then N, and for
// q = 3 mix_symmetric() (mixing.hpp) mixes them with each distinct cofactor formed once. Which is
// faster depends on q. Extension and mixing per sample (bench/extension_workloads.hpp), packed
// against full: instructions from `bench/callgrind.sh build/release 20000 drem_count_extension`,
// time ratio (CPU time, medians) from one run of `build/release/bench/drem_bench_extension
// --benchmark_min_time=0.3 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true` on
// a shared 2-core AMD EPYC VM (family 26 model 2, g++ 12 -O3, other builds running beside it):
//   q = 3, double: 265 against 276 instructions, time 0.59 (15.3 against 26.0 ns CPU)
//   q = 3, float:  263 against 261,               time 0.69 (15.3 against 22.3)
//   q = 4, double: 494 against 553,               time 1.26 (40.1 against 31.8)
//   q = 4, float:  429 against 416,               time 1.41 (36.8 against 26.1)
// So q = 3 (chirp) takes the packed form and the other sizes the full one. At q = 4 the packed
// form, unpacked for mix(), runs slower on as many or fewer instructions, probably because its
// products are stored entry by entry and loaded back in pairs by the vectorised filter, which
// defeats store-to-load forwarding (no hardware counters on this VM to confirm it).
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

/// Kreisselmeier's extension of a one-row regression y = m^T theta with only the q (q + 3) / 2
/// distinct entries of [Psi | N] filtered (see the header): value() is (Psi's lower triangle by
/// columns, N), for q = 3 (Psi00, Psi10, Psi20, Psi11, Psi21, Psi22, N0, N1, N2).
template <Real S, int Q>
class PackedKreisselmeier {
 public:
  static constexpr int size = Q * (Q + 3) / 2;
  using Packed = Vector<S, size>;
  using Vec = Vector<S, Q>;
  using Square = Matrix<S, Q, Q>;

  PackedKreisselmeier() = default;
  /// a >= 0 is the forgetting rate.
  explicit PackedKreisselmeier(S a, Hold hold = Hold::first_order) : lag_(a, S(1), hold) {}

  /// The products of the first sample (m, y); the extension starts from zero.
  void reset(const Vec& m, S y) {
    form(m, y);
    lag_.reset(products_);
  }
  /// Restarts from the extension e (packed) with the held sample (m, y), as after a change of
  /// coordinates.
  void reset(const Packed& e, const Vec& m, S y) {
    form(m, y);
    lag_.reset(e, products_);
  }

  /// Advances by h to the sample (m, y) and returns the packed extension.
  const Packed& step(const Vec& m, S y, S h) {
    form(m, y);
    return lag_.step(products_, h);
  }

  const Packed& value() const { return lag_.value(); }
  /// Psi of the packed entries e.
  static Square psi(const Packed& e) {
    Square p;
    int k = 0;
    for (int j = 0; j < Q; ++j) {
      for (int i = j; i < Q; ++i, ++k) p(i, j) = p(j, i) = e(k);
    }
    return p;
  }
  /// The packed entries of a symmetric Psi (its lower triangle) and N.
  template <typename DP, typename DN>
  static Packed pack(const Eigen::MatrixBase<DP>& psi, const Eigen::MatrixBase<DN>& n) {
    Packed e;
    int k = 0;
    for (int j = 0; j < Q; ++j) {
      for (int i = j; i < Q; ++i) e(k++) = psi(i, j);
    }
    for (int i = 0; i < Q; ++i) e(k++) = n(i);
    return e;
  }

 private:
  void form(const Vec& m, S y) {
    int k = 0;
    for (int j = 0; j < Q; ++j) {
      for (int i = j; i < Q; ++i) products_(k++) = m(i) * m(j);
    }
    for (int i = 0; i < Q; ++i) products_(k++) = m(i) * y;
  }

  ElementwiseLag<S, size, 1> lag_;
  Packed products_ = Packed::Zero();
};

}  // namespace dremlib

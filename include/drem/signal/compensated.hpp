// drem/signal/compensated.hpp: compensated (error-carrying) sums, the one place that says which
// applies where.
//
// A filter sampled fast against its time constant moves by a small increment each step
// (|l h| = 5e-4 for l = 50 at 100 kHz). Adding that increment in plain floating point loses its
// low bits every step and the error piles up over the filter's memory, to eps / (l h) of the
// state: 1e-4 in float. Two forms keep such sums accurate to about eps of themselves however many
// steps they take:
//
// - compensated_add() and Compensated<M> (Kahan's compensated summation): a state kept as an
//   unevaluated sum hi + lo. Each add carries the low part along: t = inc + lo, then hi + t by
//   Fast2Sum (s = hi + t, lo = t - (s - hi)), which is the exact rounding error of hi + t
//   whenever |hi| >= |t|. Four operations per entry, no select, so whole arrays vectorise. For
//   states that move by increments small against themselves: every filter state (LagChain,
//   ElementwiseLag, StateSpaceFilter) and the finite-time estimator's xi. Where |t| > |hi| (a
//   state crossing zero, the first steps from a zero state) the pair loses at most about one
//   rounding of the new, small, state, and |lo| stays about ulp(hi) / 2 or less.
// - NeumaierSum (Kahan-Babuska): the exact error of sum + x by Fast2Sum on whichever of the two is
//   larger (a select, not a branch), accumulated apart and added at value(). For running sums
//   whose terms may exceed the sum so far: the integral of a signal that crosses zero, a sum of
//   gaps from an empty start (chirp's regressor). Each add takes two absolute values, a comparison
//   and a select beyond Kahan's operations, and value() a further addition, so filter states keep
//   the Kahan form.
//
// TwoSum with a renormalisation would take ten operations for the accuracy of either.
#pragma once

#include <cmath>

#include "drem/common.hpp"

namespace dremlib {

/// hi + lo <- hi + lo + inc for one scalar pair (Kahan: the low part rides on the increment).
template <typename S>
inline void compensated_add(S& hi, S& lo, S inc) {
  const S t = inc + lo;
  const S s = hi + t;
  lo = t - (s - hi);
  hi = s;
}

/// A running sum with Neumaier's compensation (see the header for when it applies): value() stays
/// within a few ulps of the exact sum also where a term exceeds the sum so far.
template <typename S>
class NeumaierSum {
 public:
  void reset(S v = S(0)) {
    sum_ = v;
    c_ = S(0);
  }
  void add(S x) {
    const S t = sum_ + x;
    c_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
  }
  S value() const { return sum_ + c_; }

 private:
  S sum_ = S(0);
  S c_ = S(0);
};

/// A state M (an Eigen matrix or vector type) as the compensated sum hi + lo (see the header).
template <typename M>
class Compensated {
 public:
  using Scalar = typename M::Scalar;

  Compensated() {
    hi_.setZero();
    lo_.setZero();
  }
  explicit Compensated(const M& x) : hi_(x), lo_(M::Zero(x.rows(), x.cols())) {}

  /// hi <- x, lo <- 0.
  void set(const M& x) {
    hi_ = x;
    lo_.setZero(x.rows(), x.cols());
  }
  /// The same for the one entry i (storage order).
  void set_at(Eigen::Index i, Scalar x) {
    hi_.data()[i] = x;
    lo_.data()[i] = Scalar(0);
  }

  /// hi + lo <- hi + lo + inc, entry by entry (compensated_add on whole arrays, so that it
  /// vectorises; inc may be an expression of value(): it is evaluated first).
  template <typename D>
  void add(const Eigen::MatrixBase<D>& inc) {
    const M t = inc + lo_;
    const M s = hi_ + t;
    lo_ = t - (s - hi_);
    hi_ = s;
  }

  /// hi + lo <- hi + lo + inc(i, hi_i) for the first n entries i (storage order), in one pass:
  /// inc forms each increment from the entry's value and whatever else it reads at i, so that a
  /// filter's increment, its add and its other per-entry work share one vectorisable loop.
  template <typename F>
  void add_each(Eigen::Index n, F&& inc) {
    add_each(hi_.data(), lo_.data(), n, inc);
  }
  template <typename F>
  void add_each(F&& inc) {
    add_each(hi_.size(), static_cast<F&&>(inc));
  }

  /// The same for the one entry (r, c), or i of a vector.
  void add_at(Eigen::Index r, Eigen::Index c, Scalar inc) {
    compensated_add(hi_(r, c), lo_(r, c), inc);
  }
  void add_at(Eigen::Index i, Scalar inc) { compensated_add(hi_.data()[i], lo_.data()[i], inc); }

  /// The value rounded to Scalar (hi; |lo| is below half an ulp of it).
  const M& value() const { return hi_; }
  const M& low() const { return lo_; }
  /// hi + lo of entry i, rounded once (the whole sum, for a step that restarts it: set_at()).
  Scalar sum_at(Eigen::Index i) const { return hi_.data()[i] + lo_.data()[i]; }
  /// The entries of hi, for storage shared with other data (StateSpaceFilter keeps its inputs
  /// behind the state, so that one gather reads both): writing an entry whose lo is 0 keeps the
  /// sum exact.
  Scalar* data() { return hi_.data(); }
  const Scalar* data() const { return hi_.data(); }

 private:
  // hi and lo are distinct arrays (restrict), and inc reads neither but through its argument:
  // the loop vectorises without run-time overlap checks.
  template <typename F>
  static void add_each(Scalar* __restrict hi, Scalar* __restrict lo, Eigen::Index n, F& inc) {
    for (Eigen::Index i = 0; i < n; ++i) compensated_add(hi[i], lo[i], inc(i, hi[i]));
  }

  M hi_, lo_;
};

}  // namespace dremlib

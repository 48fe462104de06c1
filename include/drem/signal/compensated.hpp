// drem/signal/compensated.hpp: a state kept as an unevaluated sum hi + lo.
//
// A filter sampled fast against its time constant moves by a small increment each step
// (|l h| = 5e-4 for l = 50 at 100 kHz). Adding that increment in plain floating point loses its
// low bits every step and the error piles up over the filter's memory, to eps / (l h) of the
// state: 1e-4 in float. Each add() here carries the low part lo along: t = inc + lo, then
// hi + t by Fast2Sum (s = hi + t, lo = t - (s - hi)), which is the exact rounding error of hi + t
// whenever |hi| >= |t|, the case of a state moving by small increments; when |t| > |hi| (a state
// crossing zero, the first steps from a zero state) the pair loses at most about one rounding of
// the new, small, state. So the state stays accurate to about eps of itself however many steps it
// takes, with |lo| about ulp(hi) / 2 or less. Four operations per entry (Kahan's compensated
// summation) where TwoSum and a renormalisation take ten for the same accuracy on such sums.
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

/// A running sum with Neumaier's compensation (Kahan-Babuska): each add takes the exact error of
/// sum + x by Fast2Sum on whichever of the two is larger, so value() stays within a few ulps of
/// the exact sum also where a term exceeds the sum so far (the integral of a signal that crosses
/// zero, the sum of gaps from an empty start), which compensated_add() does not cover. The larger
/// of the two is picked by a select, not a branch.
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

template <typename M>
class Compensated {
 public:
  using Scalar = typename M::Scalar;

  Compensated() {
    hi_.setZero();
    lo_.setZero();
  }
  explicit Compensated(const M& x) : hi_(x), lo_(M::Zero(x.rows(), x.cols())) {}

  void set(const M& x) {
    hi_ = x;
    lo_.setZero(x.rows(), x.cols());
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

  /// The same for the one entry (r, c).
  void add_at(Eigen::Index r, Eigen::Index c, Scalar inc) {
    compensated_add(hi_(r, c), lo_(r, c), inc);
  }

  /// The value rounded to Scalar (hi; |lo| is below half an ulp of it).
  const M& value() const { return hi_; }
  const M& low() const { return lo_; }

 private:
  M hi_, lo_;
};

}  // namespace dremlib

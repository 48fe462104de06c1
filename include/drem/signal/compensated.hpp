// drem/signal/compensated.hpp: a state kept as an unevaluated sum hi + lo.
//
// A filter sampled fast against its time constant moves by a small increment each step
// (|l h| = 5e-4 for l = 50 at 100 kHz). Adding that increment in plain floating point loses its
// low bits every step and the error piles up over the filter's memory, to eps / (l h) of the
// state: 1e-4 in float. Each add() here takes the exact rounding error of hi + inc (TwoSum,
// exact in IEEE arithmetic) into lo and renormalises (|lo| <= ulp(hi) / 2), so the state stays
// accurate to about eps of itself however many steps it takes.
#pragma once

#include "drem/common.hpp"

namespace dremlib {

/// hi + lo <- hi + lo + inc for one scalar pair (TwoSum, then renormalised).
template <typename S>
inline void compensated_add(S& hi, S& lo, S inc) {
  const S sum = hi + inc;
  const S bv = sum - hi;
  const S err = ((hi - (sum - bv)) + (inc - bv)) + lo;
  const S h = sum + err;
  lo = err - (h - sum);
  hi = h;
}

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

  /// hi + lo <- hi + lo + inc, entry by entry.
  template <typename D>
  void add(const Eigen::MatrixBase<D>& inc) {
    for (Eigen::Index c = 0; c < hi_.cols(); ++c) {
      for (Eigen::Index r = 0; r < hi_.rows(); ++r) {
        compensated_add(hi_(r, c), lo_(r, c), Scalar(inc(r, c)));
      }
    }
  }

  /// The value rounded to Scalar (hi; |lo| is below half an ulp of it).
  const M& value() const { return hi_; }
  const M& low() const { return lo_; }

 private:
  M hi_, lo_;
};

}  // namespace dremlib

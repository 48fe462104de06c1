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
        const Scalar a = hi_(r, c), b = inc(r, c);
        const Scalar sum = a + b;
        const Scalar bv = sum - a;
        const Scalar err = ((a - (sum - bv)) + (b - bv)) + lo_(r, c);
        const Scalar hi = sum + err;
        lo_(r, c) = err - (hi - sum);
        hi_(r, c) = hi;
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

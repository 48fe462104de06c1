// drem/signal/elementwise_lag.hpp: the scalar filter b/(p+a) applied to every entry of a matrix.
//
// X' = -a X + b V entry by entry, discretised exactly for the declared hold (phi_functions.hpp):
//   X_{k+1} = X_k + expm1(-a h) X_k + now V_k + next V_{k+1},
// in increment form into a compensated sum (compensated.hpp), one pass over the entries.
// Used for the Kreisselmeier extension (a, b = 1; regression/kreisselmeier.hpp) and for the
// post-filter 50/(p+50) of [Pyrkin2023] (a = b = 50). a >= 0 (a = 0 is an exact integrator).
#pragma once

#include <cmath>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"
#include "drem/signal/phi_functions.hpp"

namespace dremlib {

template <Real S, int R, int C, int MaxR = R, int MaxC = C>
class ElementwiseLag {
 public:
  using Value = Matrix<S, R, C, MaxR, MaxC>;

  ElementwiseLag() { v_.setZero(); }
  /// a >= 0 and b finite (DREM_ASSERT in debug builds).
  ElementwiseLag(S a, S b, Hold hold, Eigen::Index rows = R, Eigen::Index cols = C)
      : a_(a), b_(b), hold_(hold) {
    DREM_ASSERT(std::isfinite(a) && a >= S(0) && std::isfinite(b));
    x_.set(Value::Zero(rows, cols));
    v_.setZero(rows, cols);
  }

  /// Zero state; v0 is the input at the first sample.
  void reset(const Value& v0) {
    x_.set(Value::Zero(v0.rows(), v0.cols()));
    v_ = v0;
  }
  void reset(const Value& x0, const Value& v0) {
    x_.set(x0);
    v_ = v0;
  }

  /// Advances by h to the sample v.
  const Value& step(const Value& v, S h) {
    if (h != h_) {
      h_ = h;
      c_ = LagStep<S>::make(a_, b_, h, hold_);
      decay_m1_ = std::expm1(-a_ * h);
    }
    // One pass over the entries: the increment, its compensated add, the new input.
    S* vp = v_.data();
    const S* vn = v.data();
    const S d = decay_m1_, now = c_.now, next = c_.next;
    x_.add_each([=](Eigen::Index i, S x) {
      const S inc = d * x + now * vp[i] + next * vn[i];
      vp[i] = vn[i];
      return inc;
    });
    return x_.value();
  }

  const Value& value() const { return x_.value(); }
  const Value& input() const { return v_; }

 private:
  S a_ = S(1), b_ = S(1);
  Hold hold_ = Hold::first_order;
  S h_ = S(-1);
  LagStep<S> c_;
  S decay_m1_ = S(0);
  Compensated<Value> x_;
  Value v_;
};

}  // namespace dremlib

// drem/signal/lag_chain.hpp: the filters 1/(p+l)^k and p^j/(p+l)^k of a sampled signal.
//
// States x_i = 1/(p+l)^i [v], i = 1..K, obey x_1' = -l x_1 + v, x_i' = -l x_i + x_{i-1}, a chain
// discretised exactly for the declared hold (discretization.hpp). Every filter p^j/(p+l)^k with
// 0 <= j <= k <= K is then a combination of states, without a numeric derivative:
//
//   p^j/(p+l)^k = ((p+l) - l)^j / (p+l)^k = sum_{m=0}^{j} C(j,m) (-l)^{j-m} x_{k-m},  x_0 = v.
//
// So 1/(p+l) = x_1, l/(p+l) = l x_1, p/(p+l) = v - l x_1 (SPEC 1.4), p^2/(p+l)^2 = v - 2 l x_1 +
// l^2 x_2. The same chain filters C channels at once (a vector signal such as i_alpha, i_beta).
// Filters start from zero state unless reset() says otherwise. States are stepped in increment
// form into a compensated sum (see state_space_filter.hpp), so float keeps the filters' gains at
// high sampling rates.
#pragma once

#include <array>
#include <cmath>

#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"
#include "drem/signal/discretization.hpp"

namespace dremlib {

template <Real S, int K, int C = 1>
class LagChain {
 public:
  using States = Eigen::Matrix<S, K, C>;  // row i-1 holds x_i for every channel
  using Signal = Vector<S, C>;

  LagChain() = default;

  /// Filter constant l > 0 (checked by the model that builds the chain).
  LagChain(S l, Hold hold) : l_(l) {
    Matrix<S, K, K> a = Matrix<S, K, K>::Zero();
    for (int i = 0; i < K; ++i) {
      a(i, i) = -l;
      if (i > 0) a(i, i - 1) = S(1);
    }
    Matrix<S, K, 1> b = Matrix<S, K, 1>::Zero();
    b(0) = S(1);
    std::array<Hold, 1> holds{hold};
    disc_ = Discretization<S, K, 1>(a, b, holds);
    x_.set(States::Zero());
    v_.setZero();
  }

  /// Zero state; v0 is the input at the first sample.
  void reset(const Signal& v0) {
    x_.set(States::Zero());
    v_ = v0;
  }

  /// Sets the states (for example to a steady state) and the input at the first sample.
  void reset(const States& x0, const Signal& v0) {
    x_.set(x0);
    v_ = v0;
  }

  /// Advances by h to the sample v.
  void step(const Signal& v, S h) {
    disc_.prepare(h);
    inc_.noalias() = disc_.ad_minus_identity() * x_.value();
    inc_.noalias() += disc_.now() * v_.transpose();
    inc_.noalias() += disc_.next() * v.transpose();
    x_.add(inc_);
    v_ = v;
  }

  /// Takes the constant c out of channel ch: the input and the states lose the exact steady
  /// state of c, (c, c/l, c/l^2, ...), so every output p^j/(p+l)^k with j >= 1 is unchanged.
  /// (Keeps an ever-growing input such as a rotor angle small without disturbing its derivatives.)
  void shift(int ch, S c) {
    v_(ch) -= c;
    States delta = States::Zero();
    S s = c;
    for (int r = 0; r < K; ++r) {
      s /= l_;
      delta(r, ch) = -s;
    }
    x_.add(delta);
  }

  /// p^j/(p+l)^k of the input at the current sample, 0 <= j <= k <= K.
  Signal output(int j, int k) const {
    Signal y = Signal::Zero();
    S binom = S(1);  // C(j, m), built up as m rises
    for (int m = 0; m <= j; ++m) {
      const S coeff = binom * ipow(-l_, j - m);
      y += coeff * state(k - m);
      binom = binom * S(j - m) / S(m + 1);
    }
    return y;
  }

  /// x_i = 1/(p+l)^i of the input at the current sample (x_0 is the input itself).
  Signal state(int i) const { return i == 0 ? v_ : Signal(x_.value().row(i - 1).transpose()); }
  const States& states() const { return x_.value(); }
  S constant() const { return l_; }

 private:
  static S ipow(S x, int e) {
    S r = S(1);
    for (int i = 0; i < e; ++i) r *= x;
    return r;
  }
  S l_ = S(1);
  Discretization<S, K, 1> disc_;
  Compensated<States> x_;
  Signal v_ = Signal::Zero();
  States inc_ = States::Zero();
};

}  // namespace dremlib

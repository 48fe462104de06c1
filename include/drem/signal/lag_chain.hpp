// drem/signal/lag_chain.hpp: the filters 1/(p+l)^k and p^j/(p+l)^k of a sampled signal.
//
// States x_i = 1/(p+l)^i [v], i = 1..K, obey x_1' = -l x_1 + v, x_i' = -l x_i + x_{i-1}, a chain
// discretised exactly for the declared hold (discretization.hpp). Every filter p^j/(p+l)^k with
// 0 <= j <= k <= K is then a combination of states, without a numeric derivative:
//
//   p^j/(p+l)^k = ((p+l) - l)^j / (p+l)^k = sum_{m=0}^{j} C(j,m) (-l)^{j-m} x_{k-m},  x_0 = v.
//
// So 1/(p+l) = x_1, l/(p+l) = l x_1, p/(p+l) = v - l x_1, p^2/(p+l)^2 = v - 2 l x_1 +
// l^2 x_2. The same chain filters C channels at once (a vector signal such as i_alpha, i_beta, or
// several signals filtered by the same l), each channel with its own hold: one exponential of the
// augmented system gives the coefficients of both holds (discretization.hpp), and each channel
// takes the column of its hold. Filters start from zero state unless reset() says otherwise. States
// are stepped in increment form into a compensated sum (compensated.hpp), so float keeps the
// filters' gains at high sampling rates.
#pragma once

#include <array>
#include <cmath>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"
#include "drem/signal/discretization.hpp"

namespace dremlib {

template <Real S, int K, int C = 1>
class LagChain {
 public:
  using States = Eigen::Matrix<S, K, C>;  // row i-1 holds x_i for every channel
  using Signal = Vector<S, C>;
  using Holds = std::array<Hold, C>;

  LagChain() = default;

  /// Filter constant l > 0, finite (the model that builds the chain has checked it; DREM_ASSERT
  /// in debug builds), one hold for all.
  LagChain(S l, Hold hold) : LagChain(l, same(hold)) {}

  /// Filter constant l > 0, finite, holds[ch] the hold of channel ch.
  LagChain(S l, const Holds& holds) : l_(l) {
    DREM_ASSERT(std::isfinite(l) && l > S(0));
    Matrix<S, K, K> a = Matrix<S, K, K>::Zero();
    for (int i = 0; i < K; ++i) {
      a(i, i) = -l;
      if (i > 0) a(i, i - 1) = S(1);
    }
    Matrix<S, K, 2> b = Matrix<S, K, 2>::Zero();
    b(0, 0) = b(0, 1) = S(1);
    // Input 0 zero-order, input 1 first-order: the same chain, both holds' coefficients.
    disc_ = Discretization<S, K, 2>(a, b, {Hold::zero_order, Hold::first_order});
    for (int ch = 0; ch < C; ++ch) first_order_[ch] = holds[ch] == Hold::first_order;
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
    if (h != disc_.step_length()) {
      disc_.prepare(h);
      for (int ch = 0; ch < C; ++ch) {
        const int j = first_order_[ch] ? 1 : 0;
        now_.col(ch) = disc_.now().col(j);
        next_.col(ch) = disc_.next().col(j);
      }
    }
    inc_.noalias() = disc_.ad_minus_identity() * x_.value();
    inc_.noalias() += now_ * v_.asDiagonal();
    inc_.noalias() += next_ * v.asDiagonal();
    x_.add(inc_);
    v_ = v;
  }

  /// Takes the constant c out of channel ch: the input and the states lose the exact steady
  /// state of c, (c, c/l, c/l^2, ...), so every output p^j/(p+l)^k with j >= 1 is unchanged.
  /// (Keeps an ever-growing input such as a rotor angle small without disturbing its derivatives.)
  void shift(int ch, S c) {
    v_(ch) -= c;
    S s = c;
    for (int r = 0; r < K; ++r) {
      s /= l_;
      x_.add_at(r, ch, -s);
    }
  }

  /// Adds a step of height c to channel ch's input that began tau >= 0 ago (at the current sample
  /// or before): the input and every state gain the step's exact response,
  ///     x_i(tau) = c / l^i (1 - e^{-l tau} sum_{m<i} (l tau)^m / m!),
  /// so that a switch found only after it happened (a direction of motion detected late) enters
  /// the filters at the instant it took place. For a zero-order-held channel.
  void add_step(int ch, S c, S tau) {
    v_(ch) += c;
    const S lt = l_ * tau;
    const S e = std::exp(-lt);
    S term = S(1), sum = S(0), scale = c;
    for (int r = 0; r < K; ++r) {
      sum += term;  // sum_{m<=r} (l tau)^m / m!
      term *= lt / S(r + 1);
      scale /= l_;
      x_.add_at(r, ch, scale * (S(1) - e * sum));
    }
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
  /// The same for channel ch alone.
  S output(int j, int k, int ch) const {
    S y = S(0);
    S binom = S(1);
    for (int m = 0; m <= j; ++m) {
      y += binom * ipow(-l_, j - m) * state(k - m, ch);
      binom = binom * S(j - m) / S(m + 1);
    }
    return y;
  }

  /// x_i = 1/(p+l)^i of the input at the current sample (x_0 is the input itself).
  Signal state(int i) const { return i == 0 ? v_ : Signal(x_.value().row(i - 1).transpose()); }
  S state(int i, int ch) const { return i == 0 ? v_(ch) : x_.value()(i - 1, ch); }
  const States& states() const { return x_.value(); }
  S constant() const { return l_; }

 private:
  static Holds same(Hold h) {
    Holds holds{};
    holds.fill(h);
    return holds;
  }
  static S ipow(S x, int e) {
    S r = S(1);
    for (int i = 0; i < e; ++i) r *= x;
    return r;
  }
  S l_ = S(1);
  Discretization<S, K, 2> disc_;
  std::array<bool, C> first_order_{};
  States now_ = States::Zero(), next_ = States::Zero();  // per channel, for its hold
  Compensated<States> x_;
  Signal v_ = Signal::Zero();
  States inc_ = States::Zero();
};

}  // namespace dremlib

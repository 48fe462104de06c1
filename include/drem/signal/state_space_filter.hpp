// drem/signal/state_space_filter.hpp: a small LTI filter x' = A x + B v on sampled inputs.
//
// Each step is the exact solution for the declared hold of each input (see discretization.hpp);
// variable step lengths are allowed and a constant step costs one exponential in all. This is
// the building block of every filter in drem, including the generator-coupled banks of seed 000
// (A = -l I - G^T).
//
// Each step adds the increment D x_k + Gnow v_k + Gnext v_{k+1} (D = e^{A h} - I) to a compensated
// state (compensated.hpp), so neither the coefficients nor the state lose accuracy when the
// filter is slow against the sampling rate, in double or in float.
//
// Inputs: v_{k+1} at t_{k+1} and h = t_{k+1} - t_k. State: x(t_k). No heap after construction.
#pragma once

#include <array>

#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"
#include "drem/signal/discretization.hpp"

namespace dremlib {

template <Real S, int N, int M, int MaxN = N, int MaxM = M>
class StateSpaceFilter {
 public:
  using Disc = Discretization<S, N, M, MaxN, MaxM>;
  using StateMatrix = typename Disc::StateMatrix;
  using InputMatrix = typename Disc::InputMatrix;
  using State = Vector<S, N, MaxN>;
  using Input = Vector<S, M, MaxM>;

  StateSpaceFilter() = default;

  /// A single hold for every input.
  StateSpaceFilter(const StateMatrix& a, const InputMatrix& b, Hold hold)
      : StateSpaceFilter(a, b, all(hold)) {}

  StateSpaceFilter(const StateMatrix& a, const InputMatrix& b, const std::array<Hold, MaxM>& holds)
      : disc_(a, b, holds) {
    x_.set(State::Zero(a.rows()));
    v_.setZero(b.cols());
    inc_.setZero(a.rows());
  }

  /// Sets x(t_0) = x0 and the input at t_0.
  void reset(const State& x0, const Input& v0) {
    x_.set(x0);
    v_ = v0;
  }

  /// Advances from t_k to t_k + h, with v the input at t_k + h.
  const State& step(const Input& v, S h) {
    disc_.prepare(h);
    inc_.noalias() = disc_.ad_minus_identity() * x_.value();
    inc_.noalias() += disc_.now() * v_;
    inc_.noalias() += disc_.next() * v;
    x_.add(inc_);
    v_ = v;
    return x_.value();
  }

  const State& state() const { return x_.value(); }
  const Input& input() const { return v_; }
  const Disc& discretization() const { return disc_; }

 private:
  static std::array<Hold, MaxM> all(Hold h) {
    std::array<Hold, MaxM> holds{};
    holds.fill(h);
    return holds;
  }
  Disc disc_;
  Compensated<State> x_;
  Input v_;
  State inc_;
};

}  // namespace dremlib

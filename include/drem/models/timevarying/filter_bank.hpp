// drem/models/timevarying/filter_bank.hpp: the filters of [Dang2021]'s Statement 1 and the stacked
// regression they give (its eq. 6).
//
// For each filter constant l (one bank per constant) and each parameter k:
//
//   z'   = -l z + l y,                       z(0)   = y(0)
//   q_k' = -(l I + G_k^T) q_k + e_1 f_k,     q_k(0) = 0
//
// (Statement 1 with H_k = e_1; for a polynomial q_k,i = (-1)^(i-1) (p+l)^(-i) f_k, the notation of
// the paper's eq. (6)). Then e = y - z - sum_k q_k^T theta_k obeys e' = -l e (the proof of
// Statement 1), and e(0) = 0 because z(0) = y(0): the regression
//
//   Y_l := y - z = [q_1^T ... q_K^T] theta =: Phi_l theta
//
// is exact for all t, so the paper's extra column for e(0) (its Remark 2) is not needed on exact
// data. On measured data z(0) = y(0) copies the first sample's noise eps0 into z, and every row
// carries Y_l = Phi_l theta - eps0 e^(-l t) (t from the first sample). With `initial_error` the
// column c_l = -e^(-l t) is appended to Phi and eps0 estimated as one more constant unknown (the
// paper's Remark 2), so that the first sample's noise leaves no bias.
//
// A bank is one filter x = (z, q_1, ..., q_K), block-diagonal A = diag(-l, -(l I + G^T)), inputs
// v = (y, f_1, ..., f_K), B(z, y) = l, B(q_k,1, f_k) = 1, stepped exactly for each input's hold
// (first order for y and the f_k unless a regressor is marked held) by the core's
// StateSpaceFilter (increment form, compensated state: accurate in float at l h = 1e-3; it steps
// with the exact nonzeros of its coefficients only, 17 of 55 for the paper's example): on
// sampled data the regression is exact up to the hold's reconstruction error, O(h^2) for first
// order. Stacking r banks gives Y (r x 1) and Phi (r x u), row i for
// constant lambda_i, u = q (+ 1 with initial_error).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/estimator/generator.hpp"
#include "drem/models/timevarying/config.hpp"
#include "drem/signal/state_space_filter.hpp"

namespace dremlib::timevarying {

template <Real S>
class FilterBank {
 public:
  static constexpr int Dyn = Eigen::Dynamic;
  static constexpr int max_filter_states = 1 + max_states;  // z and the q_k
  static constexpr int max_inputs = 1 + max_parameters;     // y and the f_k
  using Filter = StateSpaceFilter<S, Dyn, Dyn, max_filter_states, max_inputs>;
  using Input = typename Filter::Input;
  using Rows = Vector<S, Dyn, max_banks>;
  using Stack = Matrix<S, Dyn, Dyn, max_banks, max_unknowns>;

  FilterBank() = default;

  /// Builds the banks of a configuration that validate() accepts (DREM_ASSERT in debug builds).
  explicit FilterBank(const Config<S>& cfg)
      : q_(cfg.states()), u_(cfg.unknowns()), k_(cfg.parameters), r_(cfg.banks()) {
    DREM_ASSERT(cfg.validate().ok());
    const auto gen = cfg.template generator<Dyn, max_unknowns>();
    const typename Generator<S, Dyn, max_unknowns>::Square gall = gen.matrix();
    const auto g = gall.topLeftCorner(q_, q_);  // the parameters' blocks (e(0) is constant)
    const int n = 1 + q_, m = 1 + k_;
    std::array<Hold, max_inputs> holds{};
    holds[0] = cfg.output_hold;
    for (int k = 0; k < k_; ++k) {
      holds[static_cast<std::size_t>(k + 1)] = cfg.parameter[static_cast<std::size_t>(k)].hold;
    }
    for (int i = 0; i < r_; ++i) {
      const S l = cfg.lambda(i);
      typename Filter::StateMatrix a = Filter::StateMatrix::Zero(n, n);
      typename Filter::InputMatrix b = Filter::InputMatrix::Zero(n, m);
      a(0, 0) = -l;
      b(0, 0) = l;
      a.block(1, 1, q_, q_) = -g.transpose();
      a.block(1, 1, q_, q_).diagonal().array() -= l;
      for (int k = 0; k < k_; ++k) b(1 + gen.block(k).offset, 1 + k) = S(1);
      banks_[static_cast<std::size_t>(i)] = Filter(a, b, holds);
      lambda_[static_cast<std::size_t>(i)] = l;
    }
    input_.setZero(m);
    x0_.setZero(n);
    y_.setZero(r_);
    phi_.setZero(r_, u_);
  }

  /// The first sample: z = y (so Y = 0), q_k = 0, Phi = 0.
  template <typename F>
  void reset(S y, const F& f) {
    load(y, f);
    x0_.setZero();
    x0_(0) = y;
    for (int i = 0; i < r_; ++i) banks_[static_cast<std::size_t>(i)].reset(x0_, input_);
    y_.setZero();
    phi_.setZero();
    elapsed_ = S(0);
  }

  /// Advances every bank by h to the sample (y, f) and forms the rows of constant lambda_i:
  /// Y_i = y - z_i, Phi_i = (q_1^T, ..., q_K^T, c_i) (c_i = -e^(-l_i t) with initial_error).
  template <typename F>
  void step(S y, const F& f, S h) {
    load(y, f);
    elapsed_ += h;
    S* const phi = phi_.data();  // column-major, r_ rows: Phi(i, j) at i + j r_
    for (int i = 0; i < r_; ++i) {
      const S* x = banks_[static_cast<std::size_t>(i)].step(input_, h).data();
      y_(i) = y - x[0];
      S* row = phi + i;
      for (int j = 0; j < q_; ++j) row[j * r_] = x[1 + j];
      if (u_ > q_) row[q_ * r_] = -std::exp(-lambda_[static_cast<std::size_t>(i)] * elapsed_);
    }
  }

  const Rows& y() const { return y_; }
  const Stack& phi() const { return phi_; }
  int rows() const { return r_; }
  int states() const { return q_; }
  int unknowns() const { return u_; }
  S lambda(int i) const { return lambda_[static_cast<std::size_t>(i)]; }
  const Filter& bank(int i) const { return banks_[static_cast<std::size_t>(i)]; }

 private:
  template <typename F>
  void load(S y, const F& f) {
    input_(0) = y;
    for (int k = 0; k < k_; ++k) input_(1 + k) = f[static_cast<std::size_t>(k)];
  }

  int q_ = 0, u_ = 0, k_ = 0, r_ = 0;
  S elapsed_ = S(0);  // time since the first sample
  std::array<Filter, max_banks> banks_{};
  std::array<S, max_banks> lambda_{};
  Input input_;
  typename Filter::State x0_;
  Rows y_;
  Stack phi_;
};

}  // namespace dremlib::timevarying

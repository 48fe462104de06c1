// drem/signal/state_space_filter.hpp: a small LTI filter x' = A x + B v on sampled inputs.
//
// Each step is the exact solution for the declared hold of each input (see discretization.hpp);
// variable step lengths are allowed and a constant step costs one exponential in all. This is
// the building block of every filter in drem, including the generator-coupled banks of [Dang2021]
// (A = -l I - G^T).
//
// Each step adds the increment D x_k + Gnow v_k + Gnext v_{k+1} (D = e^{A h} - I) to a compensated
// state (compensated.hpp), so neither the coefficients nor the state lose accuracy when the filter
// is slow against the sampling rate, in double or in float.
//
// The increment is one product of the coefficient rows [D | Gnow | Gnext] with the stacked
// sources [x_k; v_k; v_{k+1}], kept contiguous in fixed-size storage. Whenever the coefficients
// are recomputed (a new h), the entries that are exactly zero are dropped from the rows (a
// compressed row list): a term 0 * s adds exactly nothing to a finite sum, so the increment is
// the same sum of the same nonzero products (the order of the additions, and so the rounding,
// may differ from a dense product's). Structured filters gain most: the banks of [Dang2021] have a
// block-diagonal A and one nonzero per column of B, and about a third of [D | Gnow | Gnext] is
// nonzero. A non-finite source only reaches the states it is coupled to.
//
// Inputs: v_{k+1} at t_{k+1} and h = t_{k+1} - t_k. State: x(t_k). No heap after construction:
// sizes are fixed or bounded at compile time (MaxN, MaxM).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"
#include "drem/signal/discretization.hpp"

namespace dremlib {

template <Real S, int N, int M, int MaxN = N, int MaxM = M>
class StateSpaceFilter {
  static_assert(MaxN > 0 && MaxM > 0,
                "StateSpaceFilter needs fixed sizes or compile-time bounds (MaxN, MaxM)");

 public:
  using Disc = Discretization<S, N, M, MaxN, MaxM>;
  using StateMatrix = typename Disc::StateMatrix;
  using InputMatrix = typename Disc::InputMatrix;
  using State = Vector<S, N, MaxN>;
  using Input = Vector<S, M, MaxM>;
  /// The state and input as views of the filter's own storage (valid while the filter lives).
  using StateView = Eigen::Map<const State>;
  using InputView = Eigen::Map<const Input>;

  /// Sources of the increment: x_k (n), v_k (m), v_{k+1} (m).
  static constexpr int max_sources = MaxN + 2 * MaxM;

  StateSpaceFilter() = default;

  /// A single hold for every input.
  StateSpaceFilter(const StateMatrix& a, const InputMatrix& b, Hold hold)
      : StateSpaceFilter(a, b, all(hold)) {}

  StateSpaceFilter(const StateMatrix& a, const InputMatrix& b, const std::array<Hold, MaxM>& holds)
      : disc_(a, b, holds), n_(static_cast<int>(a.rows())), m_(static_cast<int>(b.cols())) {}

  /// Sets x(t_0) = x0 and the input at t_0.
  void reset(const State& x0, const Input& v0) {
    for (int i = 0; i < n_; ++i) src_.set_at(i, x0(i));
    S* in = src_.data() + slot(prev_);
    for (int j = 0; j < m_; ++j) in[j] = v0(j);
  }

  /// Advances from t_k to t_k + h, with v the input at t_k + h.
  template <typename V>
  StateView step(const Eigen::MatrixBase<V>& v, S h) {
    if (h != disc_.step_length()) {  // prepare() would return at once for the same h
      disc_.prepare(h);
      pack();
    }
    S* src = src_.data();
    const int n = n_, m = m_;
    const int next = 1 - prev_;
    S* in = src + slot(next);
    for (int j = 0; j < m; ++j) in[j] = static_cast<S>(v(j));
    const std::uint8_t* col = col_[static_cast<std::size_t>(prev_)].data();
    std::array<S, MaxN> inc;
    switch (width_) {
      case 2:
        increments<2>(col, inc.data());
        break;
      case 4:
        increments<4>(col, inc.data());
        break;
      case 8:
        increments<8>(col, inc.data());
        break;
      default:
        increments<0>(col, inc.data());
        break;
    }
    src_.add_each(n, [&](Eigen::Index i, S) { return inc[static_cast<std::size_t>(i)]; });
    prev_ = next;  // v_{k+1} stays where it is and is v_k of the next step
    return state();
  }

  StateView state() const { return StateView(src_.data(), n_); }
  InputView input() const { return InputView(src_.data() + slot(prev_), m_); }
  const Disc& discretization() const { return disc_; }
  /// The nonzero coefficients of [D | Gnow | Gnext] used by the last step (diagnostics, tests).
  int nonzeros() const { return nonzeros_; }

 private:
  static std::array<Hold, MaxM> all(Hold h) {
    std::array<Hold, MaxM> holds{};
    holds.fill(h);
    return holds;
  }

  // Where input slot 0 or 1 starts in src_: the inputs alternate between the two slots, so
  // that v_{k+1} need not be moved to become v_k.
  int slot(int s) const { return n_ + s * m_; }

  // inc = [D | Gnow | Gnext] [x_k; v_k; v_{k+1}] from the packed rows, W entries a row (W = 0:
  // width_, known only at run time).
  template <int W>
  void increments(const std::uint8_t* col, S* inc) const {
    const int w = W > 0 ? W : width_;
    const S* src = src_.data();
    const S* c = coef_.data();
    for (int i = 0; i < n_; ++i, c += w, col += w) {
      S acc = c[0] * src[col[0]];
      for (int k = 1; k < w; ++k) acc += c[k] * src[col[k]];
      inc[i] = acc;
    }
  }

  // The rows of [D | Gnow | Gnext] without their exact zeros, from the current coefficients,
  // with the source columns for either slot holding v_k. Every row gets width_ entries (the
  // most nonzeros of any row, rounded up to 2, 4 or 8 for the unrolled kernels); a row with
  // fewer is padded with 0 * (a source that is always 0), which adds exactly nothing.
  void pack() {
    const auto& d = disc_.ad_minus_identity();
    const auto& now = disc_.now();
    const auto& next = disc_.next();
    auto nonzero_in_row = [&](int i) {
      int count = 0;
      for (int j = 0; j < n_; ++j) count += d(i, j) != S(0);
      for (int j = 0; j < m_; ++j) count += (now(i, j) != S(0)) + (next(i, j) != S(0));
      return count;
    };
    int most = 1;
    nonzeros_ = 0;
    for (int i = 0; i < n_; ++i) {
      const int count = nonzero_in_row(i);
      nonzeros_ += count;
      most = count > most ? count : most;
    }
    width_ = most <= 2 ? 2 : most <= 4 ? 4 : most <= 8 ? 8 : most;
    for (int i = 0; i < n_; ++i) {
      int k = i * width_;
      auto put = [&](S c, int col, int col_if_swapped) {
        if (c != S(0)) {
          coef_[static_cast<std::size_t>(k)] = c;
          col_[0][static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(col);
          col_[1][static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(col_if_swapped);
          ++k;
        }
      };
      for (int j = 0; j < n_; ++j) put(d(i, j), j, j);
      for (int j = 0; j < m_; ++j) put(now(i, j), slot(0) + j, slot(1) + j);
      for (int j = 0; j < m_; ++j) put(next(i, j), slot(1) + j, slot(0) + j);
      for (; k < (i + 1) * width_; ++k) {
        coef_[static_cast<std::size_t>(k)] = S(0);
        col_[0][static_cast<std::size_t>(k)] = col_[1][static_cast<std::size_t>(k)] = zero_slot;
      }
    }
  }

  static constexpr std::uint8_t zero_slot = static_cast<std::uint8_t>(max_sources);
  static_assert(max_sources < 256, "source indices are stored in one byte");

  Disc disc_;
  int n_ = 0, m_ = 0;
  int prev_ = 0;  // the input slot holding v_k
  int width_ = 2, nonzeros_ = 0;
  // The sources of one gather: x_k (the compensated state), the two input slots (v_k, v_{k+1})
  // and a zero that padding entries point to. Only the first n entries are ever added to; the
  // others are written through data() and keep a zero low part.
  Compensated<Eigen::Matrix<S, max_sources + 1, 1>> src_;
  // The nonzeros of [D | Gnow | Gnext], width_ a row (row i from i * width_), and their columns
  // in src_ when v_k is in slot 0 and when it is in slot 1.
  static constexpr int max_width = max_sources > 8 ? max_sources : 8;
  std::array<S, MaxN * max_width> coef_{};
  std::array<std::array<std::uint8_t, MaxN * max_width>, 2> col_{};
};

}  // namespace dremlib

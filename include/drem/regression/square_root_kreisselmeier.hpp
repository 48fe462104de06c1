// drem/regression/square_root_kreisselmeier.hpp: Kreisselmeier's extension along a known
// generator theta' = G theta, in square-root form ([Kreisselmeier1977]; for [Dang2021]'s
// time-varying parameters).
//
// The equations of all past samples are carried to the newest one:
//     M_k = e^(-alpha h) F^T M_(k-1) F + h Phi_k^T Phi_k,
//     N_k = e^(-alpha h) F^T N_(k-1)   + h Phi_k^T Y_k,       F = exp(-G h).
// Each term is an exact equation in theta(t_k), because theta(t_j) = exp(G (t_j - t_k)) theta(t_k);
// so M_k theta(t_k) = N_k holds exactly at every sample, and the mixing's Z / Delta is the
// least-squares solution over all samples so far (forgotten at rate alpha). M and N are kept as
// R (upper triangular) and zeta with R^T R = M, R^T zeta = N, so that R theta(t_k) = zeta holds
// exactly and cond(R) is that of the stacked equations, not its square (which float cannot carry).
//
// Per step: R theta(t_(k-1)) = zeta and theta(t_(k-1)) = F theta(t_k) give (R F) theta(t_k) =
// zeta. R F is formed from F's nonzero entries only (F is block diagonal, one small block per
// parameter, and upper triangular for polynomial and exponential generators, so that R F is
// triangular already); the entries below the diagonal that a sinusoid's block leaves are removed
// by Givens rotations (applied to zeta alike). R and zeta are scaled by e^(-alpha h / 2), and the
// sample's rows sqrt(h) (Phi_i, Y_i) are folded in by one Householder reflection per column that
// zeroes that column of every row at once (the QR update of least squares by a block of rows;
// [GolubVanLoan2013] sec. 6.5.3, algorithm 5.1.1): one square root per column
// instead of one per row and column. Each reflection keeps R_jj >= 0, as a rotation does.
// Mixing R theta = zeta (mixing.hpp, mix_upper_triangular) gives Delta = det R and
// Z = adj(R) zeta = Delta theta(t_k).
// What the rows leave after the reflections is their residual against the least-squares
// solution, so the residual sum of squares min_theta sum_j h_j |Y_j - Phi_j theta(t_j)|^2
// (forgotten alike) is kept beside R and zeta at no cost: rss().
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <type_traits>

#include "drem/assert.hpp"
#include "drem/common.hpp"

namespace dremlib {

/// A known linear generator theta' = G theta as the extension uses it: exp(G h) written into a
/// square matrix e, and whether G = 0 (estimator/generator.hpp's Generator is one).
template <typename G, typename Square, typename S>
concept LinearGenerator = requires(const G& g, S h, Square& e) {
  g.transition(h, e);
  { g.is_constant() } -> std::convertible_to<bool>;
};

template <Real S, int Q, int MaxQ = Q>
class SquareRootKreisselmeier {
 public:
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;

  SquareRootKreisselmeier() = default;
  /// u unknowns; forgetting rate alpha >= 0 [1/s] (0: every sample kept).
  SquareRootKreisselmeier(int u, S forgetting) : u_(u), forgetting_(forgetting) {
    DREM_ASSERT(u >= 0 && std::isfinite(forgetting) && forgetting >= S(0));
    r_.setZero(u, u);
    zeta_.setZero(u);
    f_.setIdentity(u, u);
    tmp_.setZero(u, u);
    rows_.setZero(block_rows, u);
    f_h_ = S(-1);
  }

  /// No equation yet: R = 0, zeta = 0.
  void reset() {
    r_.setZero();
    zeta_.setZero();
    rss_ = S(0);
    time_ = S(0);
  }

  /// Carries R theta = zeta along the generator by h and folds in the sample's stacked regression
  /// Y = Phi theta (phi r x u, y r x 1, r <= MaxQ rows at a time; more are folded MaxQ at a time).
  /// The generator is the same at every step (exp(-G h), its pattern and e^(-alpha h / 2) are kept
  /// for the last h).
  template <typename Gen, typename DP, typename DY>
  requires LinearGenerator<Gen, Square, S>
  void step(const Gen& generator, const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y,
            S h) {
    if (!generator.is_constant()) {
      if (h != f_h_) {
        f_h_ = h;
        generator.transition(-h, f_);
        index_transition();
      }
      carry();
    }
    if (forgetting_ > S(0)) {
      if (h != c_h_) {  // e^(-alpha h / 2), kept for the last h
        c_h_ = h;
        c_ = std::exp(S(-0.5) * forgetting_ * h);
      }
      const S c = c_;
      r_ *= c;
      zeta_ *= c;
      rss_ *= c * c;
      time_ *= c * c;
    }
    time_ += h;
    const S root_h = std::sqrt(h);
    for (Eigen::Index first = 0; first < phi.rows(); first += block_rows) {
      const int rows = static_cast<int>(std::min<Eigen::Index>(block_rows, phi.rows() - first));
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < u_; ++j) rows_(i, j) = root_h * phi(first + i, j);
        rhs_[i] = root_h * y(first + i);
      }
      fold(rows);
    }
  }

  /// R (upper triangular, u x u) and zeta of R theta(t_k) = zeta.
  const Square& r() const { return r_; }
  const Vec& zeta() const { return zeta_; }
  /// The residual sum of squares of R theta = zeta's least-squares solution over every row so far
  /// (each weighted by its h, forgotten at alpha).
  S rss() const { return rss_; }
  /// The time the equations span, sum_j h_j (forgotten at alpha).
  S time() const { return time_; }

 private:
  // Unknowns (and rows folded at a time) the fixed arrays below hold.
  static constexpr int cap = MaxQ == Eigen::Dynamic ? 16 : MaxQ;
  static constexpr int block_rows = cap;

  // sqrt(x^2 + y^2): directly where the squares can neither overflow nor underflow (|x|, |y| in
  // [1e-150, 1e150] in double, [1e-18, 1e18] in float), std::hypot (several times the cost)
  // outside.
  static S norm2(S x, S y) {
    const S m = std::max(std::abs(x), std::abs(y));
    if (m < big && m > small) return std::sqrt(x * x + y * y);
    return std::hypot(x, y);
  }
  static constexpr S big = std::is_same_v<S, float> ? S(1e18) : S(1e150);
  static constexpr S small = std::is_same_v<S, float> ? S(1e-18) : S(1e-150);

  // The nonzero entries of F = exp(-G h), column by column (the generator's blocks make F sparse),
  // the lowest row each column reaches, and whether any lies below the diagonal.
  void index_transition() {
    lower_ = false;
    int n = 0;
    for (int j = 0; j < u_; ++j) {
      start_[j] = n;
      deepest_[j] = -1;
      for (int k = 0; k < u_; ++k) {
        if (f_(k, j) == S(0)) continue;
        nz_row_[n] = k;
        nz_value_[n++] = f_(k, j);
        deepest_[j] = k;
        lower_ = lower_ || k > j;
      }
    }
    start_[u_] = n;
  }

  // R <- R F from F's nonzero entries (R upper triangular: R(i, k) = 0 for i > k), then Givens
  // rotations for what lies below the diagonal (only a sinusoid's block puts anything there).
  void carry() {
    for (int j = 0; j < u_; ++j) {
      const int deepest = deepest_[j];  // the lowest row of column j that R F can fill
      for (int i = 0; i <= deepest; ++i) {
        S v = S(0);
        for (int e = start_[j]; e < start_[j + 1]; ++e) {
          const int k = nz_row_[e];
          if (k >= i) v += r_(i, k) * nz_value_[e];
        }
        tmp_(i, j) = v;
      }
      for (int i = deepest + 1; i < u_; ++i) tmp_(i, j) = S(0);
    }
    r_ = tmp_;
    if (!lower_) return;
    for (int j = 0; j + 1 < u_; ++j) {
      for (int i = j + 1; i < u_; ++i) {
        if (r_(i, j) != S(0)) rotate(i, j);
      }
    }
  }

  // The Givens rotation of rows j and i of (R, zeta) that zeroes R(i, j), from column j on.
  void rotate(int i, int j) {
    const S a = r_(j, j), b = r_(i, j);
    const S r = norm2(a, b);
    if (r == S(0)) return;
    const S c = a / r, s = b / r;
    for (int k = j; k < u_; ++k) {
      const S x = r_(j, k), w = r_(i, k);
      r_(j, k) = c * x + s * w;
      r_(i, k) = c * w - s * x;
    }
    const S x = zeta_(j);
    zeta_(j) = c * x + s * zeta_(i);
    zeta_(i) = c * zeta_(i) - s * x;
    r_(i, j) = S(0);
  }

  // Folds rows_ (rows x u) and rhs_ into (R, zeta): for each column j, the reflection
  // H = I - tau v v^T (v_0 = 1) of the column (R_jj, rows_(0..rows-1, j)) onto (+norm, 0, ...),
  // applied to columns j+1.. of R's row j and the rows, and to (zeta_j, rhs). What rhs_ keeps
  // is the rows' residual: its squares go to rss.
  void fold(int rows) {
    for (int j = 0; j < u_; ++j) {
      S sigma = S(0), top = S(0);
      for (int i = 0; i < rows; ++i) {
        const S b = rows_(i, j);
        sigma += b * b;
        top = std::max(top, std::abs(b));
      }
      if (top == S(0)) continue;  // nothing to fold in this column
      const S a = r_(j, j);
      const S m = std::max(top, std::abs(a));
      S norm, v0;  // sqrt(a^2 + sum b^2) and a - norm, the latter without cancellation for a > 0
      if (m < big && m > small) {  // (a - norm = -sum b^2 / (a + norm))
        norm = std::sqrt(a * a + sigma);
        v0 = a > S(0) ? -sigma / (a + norm) : a - norm;
      } else {  // scaled by m where the squares could leave the range
        S scaled = S(0);
        for (int i = 0; i < rows; ++i) scaled += (rows_(i, j) / m) * (rows_(i, j) / m);
        norm = m * std::sqrt((a / m) * (a / m) + scaled);
        v0 = a > S(0) ? -m * scaled * (m / (a + norm)) : a - norm;
      }
      if (v0 == S(0)) continue;  // the rows' entries are below R_jj's rounding
      const S tau = -v0 / norm;  // (norm - a) / norm
      const S inv = S(1) / v0;
      for (int i = 0; i < rows; ++i) v_[i] = rows_(i, j) * inv;
      for (int k = j + 1; k < u_; ++k) {
        S w = r_(j, k);
        for (int i = 0; i < rows; ++i) w += v_[i] * rows_(i, k);
        w *= tau;
        r_(j, k) -= w;
        for (int i = 0; i < rows; ++i) rows_(i, k) -= w * v_[i];
      }
      S w = zeta_(j);
      for (int i = 0; i < rows; ++i) w += v_[i] * rhs_[i];
      w *= tau;
      zeta_(j) -= w;
      for (int i = 0; i < rows; ++i) rhs_[i] -= w * v_[i];
      r_(j, j) = norm;
    }
    for (int i = 0; i < rows; ++i) rss_ += rhs_[i] * rhs_[i];
  }

  int u_ = 0;
  S forgetting_ = S(0);
  Square r_, f_, tmp_;
  Vec zeta_;
  // The rows being folded, and the reflection's vector.
  Matrix<S, block_rows, Q, block_rows, MaxQ> rows_;
  S rhs_[block_rows] = {}, v_[block_rows] = {};
  // F's nonzero entries by column: rows nz_row_[start_[j] .. start_[j+1]), values nz_value_.
  int start_[cap + 1] = {}, deepest_[cap] = {};
  int nz_row_[cap * cap] = {};
  S nz_value_[cap * cap] = {};
  bool lower_ = false;
  S f_h_ = S(-1), c_h_ = S(-1), c_ = S(1);
  S rss_ = S(0), time_ = S(0);
};

}  // namespace dremlib

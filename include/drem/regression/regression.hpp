// drem/regression/regression.hpp: the one convention for linear regressions in drem.
//
//   Y(t) = Phi(t) theta,   Y: r x 1 (one entry per equation),  Phi: r x q,  theta: q x 1.
//
// [Pyrkin2023] writes the transpose (Psi = eta^T Phi, Psi a row); drem always uses the column form
// above, so its Phi is the transpose of the paper's. Extension (filter banks, Kreisselmeier) turns
// a regression into a square one, M theta = N with M = Phi^T Phi (q x q) and N = Phi^T Y; mixing
// (mixing.hpp) then gives Delta = det M and Z = adj(M) N = Delta theta.
#pragma once

#include "drem/common.hpp"

namespace dremlib {

/// A square regression M theta = N (q x q and q x 1).
template <Real S, int Q, int MaxQ = Q>
struct SquareRegression {
  Matrix<S, Q, Q, MaxQ, MaxQ> m;
  Vector<S, Q, MaxQ> n;
};

namespace detail {

/// The largest run-time row count normal_equations_into() dispatches to a fixed-size product.
/// Without SIMD (a Cortex-M4F) Eigen's run-time-length dot product is a plain loop: the
/// fixed-size products would gain little there and cost flash (57.2 kB of .text for pmsm against
/// 43.8 kB).
#ifdef EIGEN_VECTORIZE
inline constexpr int max_unrolled_rows = 8;
#else
inline constexpr int max_unrolled_rows = 0;
#endif

// Inlined by force: a call left standing costs more than these products at small sizes.
template <typename DP, typename DY, typename DM, typename DN>
[[gnu::always_inline]] inline void gram(const DP& phi, const DY& y, DM& m, DN& n) {
  m.noalias() = phi.transpose().lazyProduct(phi);
  n.noalias() = phi.transpose().lazyProduct(y);
}

/// gram() on the first R rows, R = First..Last, whichever equals `rows`.
template <int First, int Last, typename DP, typename DY, typename DM, typename DN>
[[gnu::always_inline]] inline void gram_rows(Eigen::Index rows, const DP& phi, const DY& y, DM& m,
                                             DN& n) {
  if constexpr (First > Last) {
    gram(phi, y, m, n);
  } else if (rows == First) {
    gram(phi.template topRows<First>(), y.template head<First>(), m, n);
  } else {
    gram_rows<First + 1, Last>(rows, phi, y, m, n);
  }
}

}  // namespace detail

/// M = Phi^T Phi and N = Phi^T Y of a (possibly tall) stack Y = Phi theta, written into m (q x q)
/// and n (q x 1), which may be blocks. Each entry is one dot product of two columns, so M is
/// exactly symmetric. A stack whose row count is set at run time but bounded at compile time by at
/// most detail::max_unrolled_rows (a filter bank's stack) takes the fixed-size product of its
/// actual row count, which Eigen unrolls: with SIMD the run-time-length dot products, peeling and
/// all, cost about 33 instructions per entry at 3 or 4 rows.
template <typename DP, typename DY, typename DM, typename DN>
[[gnu::always_inline]] inline void normal_equations_into(const Eigen::MatrixBase<DP>& phi,
                                                         const Eigen::MatrixBase<DY>& y,
                                                         const Eigen::MatrixBase<DM>& m,
                                                         const Eigen::MatrixBase<DN>& n) {
  // Eigen's idiom for writing through a temporary block expression.
  auto& m_out = const_cast<Eigen::MatrixBase<DM>&>(m);
  auto& n_out = const_cast<Eigen::MatrixBase<DN>&>(n);
  constexpr int MaxRows = DP::MaxRowsAtCompileTime;
  if constexpr (DP::RowsAtCompileTime == Eigen::Dynamic && MaxRows != Eigen::Dynamic &&
                MaxRows <= detail::max_unrolled_rows) {
    detail::gram_rows<1, MaxRows>(phi.rows(), phi.derived(), y.derived(), m_out, n_out);
  } else {
    detail::gram(phi.derived(), y.derived(), m_out, n_out);
  }
}

/// The normal equations of the stack scaled by mu, as a SquareRegression: both sides are multiplied
/// by mu before the products, M = mu^2 Phi^T Phi, N = mu^2 Phi^T Y (normal_equations_into()).
template <typename DerivedPhi, typename DerivedY, typename S = typename DerivedPhi::Scalar>
auto normal_equations(const Eigen::MatrixBase<DerivedPhi>& phi,
                      const Eigen::MatrixBase<DerivedY>& y, S mu = S(1)) {
  constexpr int Q = DerivedPhi::ColsAtCompileTime;
  constexpr int MaxQ = DerivedPhi::MaxColsAtCompileTime;
  SquareRegression<S, Q, MaxQ> out;
  normal_equations_into(phi, y, out.m, out.n);
  if (mu != S(1)) {
    const S mu2 = mu * mu;
    out.m *= mu2;
    out.n *= mu2;
  }
  return out;
}

}  // namespace dremlib

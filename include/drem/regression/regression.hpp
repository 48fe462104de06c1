// drem/regression/regression.hpp: the one convention for linear regressions in drem.
//
//   Y(t) = Phi(t) theta,   Y: r x 1 (one entry per equation),  Phi: r x q,  theta: q x 1.
//
// Seed 002 writes the transpose (Psi = eta^T Phi, Psi a row); drem always uses the column form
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

/// Normal equations of a (possibly tall) stack Y = Phi theta scaled by mu: both sides are
/// multiplied by mu before the products, so M = mu^2 Phi^T Phi, N = mu^2 Phi^T Y.
template <typename DerivedPhi, typename DerivedY, typename S = typename DerivedPhi::Scalar>
auto normal_equations(const Eigen::MatrixBase<DerivedPhi>& phi,
                      const Eigen::MatrixBase<DerivedY>& y, S mu = S(1)) {
  constexpr int Q = DerivedPhi::ColsAtCompileTime;
  constexpr int MaxQ = DerivedPhi::MaxColsAtCompileTime;
  SquareRegression<S, Q, MaxQ> out;
  const S mu2 = mu * mu;
  out.m.noalias() = mu2 * phi.transpose().lazyProduct(phi);
  out.n.noalias() = mu2 * phi.transpose().lazyProduct(y);
  return out;
}

/// Phi^T Phi and Phi^T Y of a stack Y = Phi theta (r x q, r x 1), packed: the upper triangle of
/// the symmetric Phi^T Phi column by column (entry (i, j), i <= j, at j (j + 1) / 2 + i), then the
/// q entries of Phi^T Y; out holds q (q + 3) / 2 entries. Each entry is the dot product of two
/// columns: contiguous in a column-major stack, so vectorised over the rows, which may be a
/// runtime count. For pmsm's stacks of 8 and 4 rows this is about 6 ns per sample faster than
/// accumulating row by row, though it takes more instructions: the dot products are
/// independent, where the accumulation was one chain per entry.
template <typename DP, typename DY, typename DO>
void packed_products(const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y,
                     Eigen::MatrixBase<DO>& out) {
  constexpr int Q = DP::ColsAtCompileTime;
  const Eigen::Index q = Q == Eigen::Dynamic ? phi.cols() : Q;
  const Eigen::Index tri = q * (q + 1) / 2;
  typename DO::PlainObject acc(out.rows(), out.cols());
  Eigen::Index k = 0;
  for (Eigen::Index c = 0; c < q; ++c) {
    for (Eigen::Index r = 0; r <= c; ++r) acc(k++) = phi.col(r).dot(phi.col(c));
  }
  for (Eigen::Index c = 0; c < q; ++c) acc(tri + c) = phi.col(c).dot(y.col(0));
  out = acc;
}

/// The square regression (M, N) of packed products (see packed_products); M is q x q already.
template <typename DO, typename DM, typename DN>
void unpack_products(const Eigen::MatrixBase<DO>& packed, Eigen::MatrixBase<DM>& m,
                     Eigen::MatrixBase<DN>& n) {
  constexpr int Q = DM::ColsAtCompileTime;
  const Eigen::Index q = Q == Eigen::Dynamic ? m.cols() : Q;
  Eigen::Index k = 0;
  for (Eigen::Index c = 0; c < q; ++c) {
    for (Eigen::Index r = 0; r <= c; ++r) {
      m(r, c) = packed(k);
      m(c, r) = packed(k++);
    }
  }
  for (Eigen::Index c = 0; c < q; ++c) n(c) = packed(k++);
}

}  // namespace dremlib

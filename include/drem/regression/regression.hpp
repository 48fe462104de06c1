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

}  // namespace dremlib

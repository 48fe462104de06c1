// drem/regression/mixing.hpp: determinant, adjugate and the mixing step of DREM
// ([Aranovskiy2017]).
//
// From a square regression M theta = N (q x q), mixing multiplies by adj(M):
//   Delta = det(M),   Z = adj(M) N,   Z_i = Delta theta_i  (q decoupled scalar regressions).
// Z_i is Cramer's numerator det(M with column i replaced by N) ([Dang2021] Remark 1). adj(M) is
// never formed as Delta * M^-1, which is ill-posed exactly where Delta is near zero:
// - q = 1..4: closed-form cofactors (no division at all); a runtime-sized M of such a q is
//   copied to the compile-time size first (mix_into), so the closed forms run on fixed storage;
// - q > 4: one LU factorisation with partial pivoting, P M = L U (L unit lower triangular), and
//     det M = sign(P) prod U_ii,   adj(M) = sign(P) adj(U) L^-1 P,
//   with adj(U) y formed without a division (detail::adjugate_upper). The only divisions are by
//   the pivots of the elimination, each the largest entry of its column (|L_ij| <= 1); a column
//   with no nonzero pivot is skipped, P M = L U still holds with U_kk = 0, and the same formulas
//   give the rank-one adjugate of rank q-1 and zero below, with no test of singularity;
// - an upper-triangular R theta = zeta (the square-root extension's form, mix_upper_triangular):
//   adj(R) zeta without a factorisation, O(q^2).
// Against cofactors in long double (tests/core/test_mixing.cpp) Delta and Z are within
// 4 q eps cond(M) up to condition 1e12, the bound of a backward-stable factorisation, and exact
// at singular M ([Stewart1998]: the adjugate stays well conditioned there, and a factorisation
// of M gives it), so no singularity test or second path is needed. The factorisation runs in
// double for float (products of float-range numbers could underflow in float, and float's
// cancellation would lose weakly excited unknowns).
//
// Equilibrated mixing (mix_equilibrated) is the mixing of the well-scaled M~ = D M D, N~ = D N,
// D = diag(M_ii^{-1/2}) (unit diagonal), mapped back:
//     Delta = det M~ = det M / prod M_ii,   Z = D adj(M~) N~ = Delta theta.
// That is the mixing of M theta = N times the positive scalar det(D)^2, so Z = Delta theta stays
// exact; for a Gram matrix M (normal equations, Kreisselmeier) Delta lies in [0, 1] (Hadamard's
// inequality) and measures how far the regressors are from collinear, not their size, and the
// cofactors are formed from O(1) numbers: in float the weakly excited unknowns are not lost to
// the spread of the columns' scales, and det M ~ M^q cannot underflow while M is still small.
#pragma once

#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "drem/common.hpp"

namespace dremlib {

namespace detail {

template <typename D>
typename D::Scalar det2(const Eigen::MatrixBase<D>& a) {
  return a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
}

template <typename D>
typename D::Scalar det3(const Eigen::MatrixBase<D>& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

template <typename D, typename R>
void adj3(const Eigen::MatrixBase<D>& a, R& r) {
  r(0, 0) = a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1);
  r(0, 1) = a(0, 2) * a(2, 1) - a(0, 1) * a(2, 2);
  r(0, 2) = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  r(1, 0) = a(1, 2) * a(2, 0) - a(1, 0) * a(2, 2);
  r(1, 1) = a(0, 0) * a(2, 2) - a(0, 2) * a(2, 0);
  r(1, 2) = a(0, 2) * a(1, 0) - a(0, 0) * a(1, 2);
  r(2, 0) = a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0);
  r(2, 1) = a(0, 1) * a(2, 0) - a(0, 0) * a(2, 1);
  r(2, 2) = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
}

/// 4 x 4 by 2 x 2 minors of the top two rows (s) and the bottom two rows (c); returns det.
template <typename D, typename R>
typename D::Scalar adj4(const Eigen::MatrixBase<D>& a, R* r) {
  using S = typename D::Scalar;
  const S s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
  const S s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
  const S s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
  const S s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
  const S s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
  const S s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
  const S c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
  const S c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
  const S c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
  const S c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
  const S c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
  const S c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
  if (r != nullptr) {
    R& o = *r;
    o(0, 0) = a(1, 1) * c5 - a(1, 2) * c4 + a(1, 3) * c3;
    o(0, 1) = -a(0, 1) * c5 + a(0, 2) * c4 - a(0, 3) * c3;
    o(0, 2) = a(3, 1) * s5 - a(3, 2) * s4 + a(3, 3) * s3;
    o(0, 3) = -a(2, 1) * s5 + a(2, 2) * s4 - a(2, 3) * s3;
    o(1, 0) = -a(1, 0) * c5 + a(1, 2) * c2 - a(1, 3) * c1;
    o(1, 1) = a(0, 0) * c5 - a(0, 2) * c2 + a(0, 3) * c1;
    o(1, 2) = -a(3, 0) * s5 + a(3, 2) * s2 - a(3, 3) * s1;
    o(1, 3) = a(2, 0) * s5 - a(2, 2) * s2 + a(2, 3) * s1;
    o(2, 0) = a(1, 0) * c4 - a(1, 1) * c2 + a(1, 3) * c0;
    o(2, 1) = -a(0, 0) * c4 + a(0, 1) * c2 - a(0, 3) * c0;
    o(2, 2) = a(3, 0) * s4 - a(3, 1) * s2 + a(3, 3) * s0;
    o(2, 3) = -a(2, 0) * s4 + a(2, 1) * s2 - a(2, 3) * s0;
    o(3, 0) = -a(1, 0) * c3 + a(1, 1) * c1 - a(1, 2) * c0;
    o(3, 1) = a(0, 0) * c3 - a(0, 1) * c1 + a(0, 2) * c0;
    o(3, 2) = -a(3, 0) * s3 + a(3, 1) * s1 - a(3, 2) * s0;
    o(3, 3) = a(2, 0) * s3 - a(2, 1) * s1 + a(2, 2) * s0;
  }
  return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

/// The working type of the factorisation: double for float, S otherwise.
template <typename S>
using Wide = std::conditional_t<std::is_same_v<S, float>, double, S>;

/// det U and z = adj(U) y for the leading q x q upper triangle of u (the rest is not read),
/// without a division: with s_i = prod_{k >= i} U_kk and p_i = prod_{k < i} U_kk, the scaled
/// unknowns t_i = s_i theta_i of U theta = y obey
///     t_i = s_(i+1) y_i - sum_{j > i} U_ij (prod_{i < k < j} U_kk) t_j,
/// and Z_i = p_i t_i = det(U) theta_i; a polynomial identity in the entries, so it holds for
/// singular U too (a zero U_kk zeroes every Z_i but those of the unknowns it leaves undetermined).
/// t is scratch of at least q entries; z may alias t.
template <typename W, typename U, typename Y, typename T, typename Z>
W adjugate_upper(const U& u, const Y& y, T& t, Z& z, int q) {
  W suffix = W(1);  // s_(i+1)
  for (int i = q - 1; i >= 0; --i) {
    W acc = W(0), c = W(1);
    for (int j = i + 1; j < q; ++j) {
      acc += W(u(i, j)) * c * W(t(j));
      c *= W(u(j, j));
    }
    t(i) = suffix * W(y(i)) - acc;
    suffix *= W(u(i, i));
  }
  W prefix = W(1);
  for (int i = 0; i < q; ++i) {
    const W ti = W(t(i));
    z(i) = prefix * ti;
    prefix *= W(u(i, i));
  }
  return prefix;
}

/// P A = L U in place by partial pivoting (A's strict lower part becomes L's, U is its upper
/// triangle), the same row exchanges applied to the rows of b (a matrix of right-hand sides,
/// which the elimination carries to L^-1 P b). Returns sign(P). A column whose entries from the
/// diagonal down are all zero is left as it is: U_kk = 0, no division.
template <typename A, typename B>
typename A::Scalar lu_in_place(A& a, B& b) {
  using W = typename A::Scalar;
  const Eigen::Index q = a.rows();
  W sign = W(1);
  for (Eigen::Index k = 0; k < q; ++k) {
    Eigen::Index p = k;
    W big = std::abs(a(k, k));
    for (Eigen::Index i = k + 1; i < q; ++i) {
      const W v = std::abs(a(i, k));
      if (v > big) {
        big = v;
        p = i;
      }
    }
    if (!(big > W(0))) continue;  // nothing to eliminate (or NaN: Delta and Z come out NaN)
    if (p != k) {
      a.row(k).swap(a.row(p));
      b.row(k).swap(b.row(p));
      sign = -sign;
    }
    const W inv = W(1) / a(k, k);
    for (Eigen::Index i = k + 1; i < q; ++i) {
      const W l = a(i, k) * inv;
      a(i, k) = l;
      if (l == W(0)) continue;
      for (Eigen::Index j = k + 1; j < q; ++j) a(i, j) -= l * a(k, j);
      for (Eigen::Index j = 0; j < b.cols(); ++j) b(i, j) -= l * b(k, j);
    }
  }
  return sign;
}

/// A copy of M in the factorisation's working type, of M's compile-time size and capacity.
template <typename D>
using WideCopy = Eigen::Matrix<Wide<typename D::Scalar>, D::RowsAtCompileTime, D::ColsAtCompileTime,
                               0, D::MaxRowsAtCompileTime, D::MaxColsAtCompileTime>;
template <typename D>
using WideColumn =
    Eigen::Matrix<Wide<typename D::Scalar>, D::RowsAtCompileTime, 1, 0, D::MaxRowsAtCompileTime, 1>;

/// det(M) and, where r is not null, r = adj(M), from one pivoted LU (general q).
template <typename D, typename R>
typename D::Scalar lu_adjugate(const Eigen::MatrixBase<D>& m, R* r) {
  using S = typename D::Scalar;
  using W = Wide<S>;
  const int q = static_cast<int>(m.rows());
  WideCopy<D> a = m.template cast<W>();
  // P I, carried to L^-1 P (no columns for the determinant alone)
  Eigen::Matrix<W, D::RowsAtCompileTime, Eigen::Dynamic, 0, D::MaxRowsAtCompileTime,
                D::MaxColsAtCompileTime>
      e;
  if (r != nullptr) {
    e.setIdentity(q, q);
  } else {
    e.resize(q, 0);
  }
  const W sign = lu_in_place(a, e);
  W det = sign;
  for (int i = 0; i < q; ++i) det *= a(i, i);
  if (r != nullptr) {
    WideColumn<D> t(q);
    for (int j = 0; j < q; ++j) {
      adjugate_upper<W>(a, e.col(j), t, t, q);
      for (int i = 0; i < q; ++i) (*r)(i, j) = S(sign * t(i));
    }
  }
  return S(det);
}

/// The formula for a q x q matrix: its own closed form for q <= 4, the pivoted LU (5) beyond.
constexpr int formula(int q) {
  return q <= 4 ? q : 5;
}

/// det(M) by formula F (formula(q) for a q x q M).
template <int F, typename D>
typename D::Scalar determinant_by(const Eigen::MatrixBase<D>& m) {
  using Plain = typename D::PlainObject;
  if constexpr (F == 0) {
    return typename D::Scalar(1);
  } else if constexpr (F == 1) {
    return m(0, 0);
  } else if constexpr (F == 2) {
    return det2(m);
  } else if constexpr (F == 3) {
    return det3(m);
  } else if constexpr (F == 4) {
    return adj4(m, static_cast<Plain*>(nullptr));
  } else {
    return lu_adjugate(m, static_cast<Plain*>(nullptr));
  }
}

/// r = adj(M) by formula F.
template <int F, typename D, typename R>
void adjugate_by(const Eigen::MatrixBase<D>& m, R& r) {
  using S = typename D::Scalar;
  if constexpr (F == 1) {
    r(0, 0) = S(1);
  } else if constexpr (F == 2) {
    r(0, 0) = m(1, 1);
    r(0, 1) = -m(0, 1);
    r(1, 0) = -m(1, 0);
    r(1, 1) = m(0, 0);
  } else if constexpr (F == 3) {
    adj3(m, r);
  } else if constexpr (F == 4) {
    adj4(m, &r);
  } else if constexpr (F == 5) {
    lu_adjugate(m, &r);
  }
}

/// Calls f(std::integral_constant<int, F>{}) with F = formula(q), the one list of the sizes that
/// have their own formula (q = 0 gives F = 0). For a compile-time size (Rows) the formula is
/// chosen at compile time, so the formulas of other sizes are not instantiated; for a runtime size,
/// by a switch on q.
template <int Rows, typename F>
decltype(auto) with_formula(Eigen::Index q, F&& f) {
  if constexpr (Rows != Eigen::Dynamic) {
    return f(std::integral_constant<int, formula(Rows)>{});
  } else {
    switch (q) {
      case 0:
        return f(std::integral_constant<int, 0>{});
      case 1:
        return f(std::integral_constant<int, 1>{});
      case 2:
        return f(std::integral_constant<int, 2>{});
      case 3:
        return f(std::integral_constant<int, 3>{});
      case 4:
        return f(std::integral_constant<int, 4>{});
      default:
        return f(std::integral_constant<int, 5>{});
    }
  }
}

}  // namespace detail

/// det(M) by closed forms for q <= 4, by the pivoted LU beyond.
template <typename D>
typename D::Scalar determinant(const Eigen::MatrixBase<D>& m) {
  return detail::with_formula<D::RowsAtCompileTime>(
      m.rows(), [&](auto f) { return detail::determinant_by<decltype(f)::value>(m); });
}

/// adj(M), the transpose of the cofactor matrix; adj(M) M = M adj(M) = det(M) I.
template <typename D>
typename D::PlainObject adjugate(const Eigen::MatrixBase<D>& m) {
  typename D::PlainObject r(m.rows(), m.cols());
  detail::with_formula<D::RowsAtCompileTime>(
      m.rows(), [&](auto f) { detail::adjugate_by<decltype(f)::value>(m, r); });
  return r;
}

/// The q scalar regressions Z_i = Delta theta_i.
template <Real S, int Q, int MaxQ = Q>
struct Mixed {
  S delta = S(0);
  Vector<S, Q, MaxQ> z;
};

namespace detail {

/// Delta = sign det U and z = sign adj(U) y (resized to q) for the upper triangle of u, in the
/// working type of S = the scalar of z: the triangular mixing and the last step of the LU's.
template <typename DU, typename DY, typename DZ>
typename DZ::Scalar mix_upper_into(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y,
                                   Eigen::MatrixBase<DZ>& z, Wide<typename DZ::Scalar> sign) {
  using S = typename DZ::Scalar;
  using W = Wide<S>;
  const int q = static_cast<int>(u.rows());
  Eigen::Matrix<W, DU::RowsAtCompileTime, 1, 0, DU::MaxRowsAtCompileTime, 1> t(q);
  const W det = adjugate_upper<W>(u, y, t, t, q);
  z.derived().resize(q);
  for (int i = 0; i < q; ++i) z(i) = S(sign * t(i));
  return S(sign * det);
}

/// Delta and Z = adj(M) N for q > 4 from one pivoted LU of M with N carried along:
/// Z = sign(P) adj(U) (L^-1 P N).
template <typename DM, typename DN, typename DZ>
typename DM::Scalar mix_by_lu(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n,
                              Eigen::MatrixBase<DZ>& z) {
  using W = Wide<typename DM::Scalar>;
  WideCopy<DM> a = m.template cast<W>();
  WideColumn<DM> b = n.template cast<W>();
  const W sign = lu_in_place(a, b);
  return mix_upper_into(a, b, z, sign);
}

/// Delta and Z = adj(M) N for q <= 4 by the closed forms, Delta from the first column's Laplace
/// expansion over the adjugate's first row.
template <typename DM, typename DN, typename DZ>
typename DM::Scalar mix_by_cofactors(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n,
                                     Eigen::MatrixBase<DZ>& z) {
  const typename DM::PlainObject adj = adjugate(m);
  z.derived().noalias() = adj * n;
  switch (m.rows()) {
    case 0:
      return typename DM::Scalar(1);
    case 1:
      return m(0, 0);
    default:
      return adj.row(0).dot(m.col(0));
  }
}

/// Delta and Z = adj(M) N for one size, by the closed forms for q <= 4 (the pivoted LU beyond).
template <typename DM, typename DN, typename DZ>
typename DM::Scalar mix_same_size(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n,
                                  Eigen::MatrixBase<DZ>& z) {
  constexpr int Q = DM::RowsAtCompileTime;
  if constexpr (Q == Eigen::Dynamic) {
    return m.rows() > 4 ? mix_by_lu(m, n, z) : mix_by_cofactors(m, n, z);
  } else if constexpr (Q > 4) {
    return mix_by_lu(m, n, z);
  } else {
    return mix_by_cofactors(m, n, z);
  }
}

/// A runtime-sized q x q (q = K <= 4) mixed as the compile-time K x K: the same closed forms on
/// a fixed-size copy, without the runtime-sized indexing and products.
template <int K, typename DM, typename DN, typename DZ>
typename DM::Scalar mix_as_fixed(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n,
                                 Eigen::MatrixBase<DZ>& z) {
  using S = typename DM::Scalar;
  const Eigen::Matrix<S, K, K> a = m.template topLeftCorner<K, K>();
  const Eigen::Matrix<S, K, 1> b = n.template head<K>();
  Eigen::Matrix<S, K, 1> zk;
  const S delta = mix_same_size(a, b, zk);
  z.derived().resize(K);
  for (int i = 0; i < K; ++i) z(i) = zk(i);  // element-wise: K is below a packet for small K
  return delta;
}

}  // namespace detail

/// Mixing in place: returns Delta = det(M) and sets z = adj(M) N (z is resized to q). A
/// runtime-sized M with q <= 4 takes the fixed-size closed forms (detail::mix_as_fixed).
template <typename DM, typename DN, typename DZ>
typename DM::Scalar mix_into(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n,
                             Eigen::MatrixBase<DZ>& z) {
  if constexpr (DM::RowsAtCompileTime == Eigen::Dynamic) {
    return detail::with_formula<Eigen::Dynamic>(m.rows(), [&](auto f) {
      constexpr int F = decltype(f)::value;
      if constexpr (F >= 1 && F <= 4) {
        return detail::mix_as_fixed<F>(m, n, z);
      } else {
        return detail::mix_same_size(m, n, z);
      }
    });
  } else {
    return detail::mix_same_size(m, n, z);
  }
}

/// Mixing: Delta = det(M), Z = adj(M) N.
template <typename DM, typename DN>
auto mix(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n) {
  using S = typename DM::Scalar;
  constexpr int Q = DM::RowsAtCompileTime;
  constexpr int MaxQ = DM::MaxRowsAtCompileTime;
  Mixed<S, Q, MaxQ> out;
  out.delta = mix_into(m, n, out.z);
  return out;
}

/// Mixing of an upper-triangular R theta = zeta (the square-root extension's R; the strict lower
/// part is not read): Delta = det R = prod R_ii and z = adj(R) zeta (resized to q) by
/// detail::adjugate_upper, without a factorisation or a division, in double for float. Where R
/// is exactly triangular this is mix(R, zeta), at O(q^2) instead of O(q^3).
template <typename DM, typename DN, typename DZ>
typename DM::Scalar mix_upper_triangular(const Eigen::MatrixBase<DM>& r,
                                         const Eigen::MatrixBase<DN>& zeta,
                                         Eigen::MatrixBase<DZ>& z) {
  return detail::mix_upper_into(r, zeta, z, detail::Wide<typename DZ::Scalar>(1));
}

/// Mixing of a symmetric 3 x 3 Psi given by its distinct entries (PackedKreisselmeier's order:
/// e = (Psi00, Psi10, Psi20, Psi11, Psi21, Psi22, N0, N1, N2)): the closed-form cofactors with
/// each of the 6 distinct ones formed once. Returns Delta = det Psi and sets z = adj(Psi) N.
template <typename DE, typename DZ>
typename DE::Scalar mix_symmetric(const Eigen::MatrixBase<DE>& e, Eigen::MatrixBase<DZ>& z) {
  static_assert(DE::SizeAtCompileTime == 9, "the 6 + 3 distinct entries of a symmetric 3 x 3");
  using S = typename DE::Scalar;
  const S p00 = e(0), p10 = e(1), p20 = e(2), p11 = e(3), p21 = e(4), p22 = e(5);
  const S c00 = p11 * p22 - p21 * p21;
  const S c10 = p21 * p20 - p10 * p22;
  const S c20 = p10 * p21 - p11 * p20;
  const S c11 = p00 * p22 - p20 * p20;
  const S c21 = p20 * p10 - p00 * p21;
  const S c22 = p00 * p11 - p10 * p10;
  const S n0 = e(6), n1 = e(7), n2 = e(8);
  z(0) = c00 * n0 + c10 * n1 + c20 * n2;
  z(1) = c10 * n0 + c11 * n1 + c21 * n2;
  z(2) = c20 * n0 + c21 * n1 + c22 * n2;
  return c00 * p00 + c10 * p10 + c20 * p20;  // first column's Laplace expansion
}

/// Equilibrated mixing: mix(D M D, D N) with D = diag(M_ii^{-1/2}) (1 where M_ii is not finite
/// and > 0), and Z mapped back by D: Delta = det M / prod M_ii, Z = Delta theta.
template <typename DM, typename DN>
auto mix_equilibrated(const Eigen::MatrixBase<DM>& m, const Eigen::MatrixBase<DN>& n) {
  using S = typename DM::Scalar;
  using Scales = Vector<S, DM::RowsAtCompileTime, DM::MaxRowsAtCompileTime>;
  Scales d;
  d.resize(m.rows());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    const S mii = m(i, i);
    d(i) = (mii > S(0) && std::isfinite(mii)) ? S(1) / std::sqrt(mii) : S(1);
  }
  const typename DM::PlainObject me = d.asDiagonal() * m * d.asDiagonal();
  const Scales ne = d.cwiseProduct(n);
  auto mixed = mix(me, ne);
  mixed.z = d.cwiseProduct(mixed.z);
  return mixed;
}

}  // namespace dremlib

// tests/support/reference.hpp: independent references for the core tests (long double, brute
// force), deliberately written without any of drem's code paths.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace dremlib::test {

using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

/// Determinant by cofactor expansion along the first row (exact up to long double rounding).
inline long double brute_det(const LMat& m) {
  const Eigen::Index n = m.rows();
  if (n == 0) return 1.0L;
  if (n == 1) return m(0, 0);
  long double sum = 0.0L;
  for (Eigen::Index j = 0; j < n; ++j) {
    LMat minor(n - 1, n - 1);
    for (Eigen::Index r = 1; r < n; ++r) {
      Eigen::Index cc = 0;
      for (Eigen::Index c = 0; c < n; ++c) {
        if (c == j) continue;
        minor(r - 1, cc++) = m(r, c);
      }
    }
    sum += ((j % 2) ? -1.0L : 1.0L) * m(0, j) * brute_det(minor);
  }
  return sum;
}

/// Adjugate as the transpose of the brute-force cofactor matrix.
inline LMat brute_adj(const LMat& m) {
  const Eigen::Index n = m.rows();
  LMat adj(n, n);
  if (n == 1) {
    adj(0, 0) = 1.0L;
    return adj;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      LMat minor(n - 1, n - 1);
      Eigen::Index rr = 0;
      for (Eigen::Index r = 0; r < n; ++r) {
        if (r == i) continue;
        Eigen::Index cc = 0;
        for (Eigen::Index c = 0; c < n; ++c) {
          if (c == j) continue;
          minor(rr, cc++) = m(r, c);
        }
        ++rr;
      }
      adj(j, i) = (((i + j) % 2) ? -1.0L : 1.0L) * brute_det(minor);
    }
  }
  return adj;
}

/// Determinant by Gaussian elimination with partial pivoting in long double: backward stable, so
/// accurate to about 1e-19 times the condition number where the cofactor expansion cancels.
inline long double pivoted_det(LMat a) {
  const Eigen::Index n = a.rows();
  long double det = 1.0L;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      if (std::fabs(a(i, k)) > std::fabs(a(p, k))) p = i;
    }
    if (a(p, k) == 0.0L) return 0.0L;
    if (p != k) {
      a.row(k).swap(a.row(p));
      det = -det;
    }
    det *= a(k, k);
    for (Eigen::Index i = k + 1; i < n; ++i) {
      const long double l = a(i, k) / a(k, k);
      for (Eigen::Index j = k + 1; j < n; ++j) a(i, j) -= l * a(k, j);
    }
  }
  return det;
}

/// Adjugate from long-double cofactors, each minor's determinant by pivoted_det.
inline LMat pivoted_adj(const LMat& m) {
  const Eigen::Index n = m.rows();
  LMat adj(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      LMat minor(n - 1, n - 1);
      for (Eigen::Index r = 0, rr = 0; r < n; ++r) {
        if (r == i) continue;
        for (Eigen::Index c = 0, cc = 0; c < n; ++c) {
          if (c != j) minor(rr, cc++) = m(r, c);
        }
        ++rr;
      }
      adj(j, i) = (((i + j) % 2) ? -1.0L : 1.0L) * pivoted_det(minor);
    }
  }
  return adj;
}

/// x' = A x + B v(s) over [0, h] by classical RK4 with n sub-steps, in long double.
inline LVec rk4_linear(const LMat& a, const LMat& b, LVec x,
                       const std::function<LVec(long double)>& v, long double h, int n = 2000) {
  const long double dt = h / n;
  auto f = [&](long double s, const LVec& y) -> LVec { return a * y + b * v(s); };
  for (int k = 0; k < n; ++k) {
    const long double s = k * dt;
    const LVec k1 = f(s, x);
    const LVec k2 = f(s + dt / 2, x + dt / 2 * k1);
    const LVec k3 = f(s + dt / 2, x + dt / 2 * k2);
    const LVec k4 = f(s + dt, x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

template <typename S>
constexpr double eps() {
  return static_cast<double>(std::numeric_limits<S>::epsilon());
}

}  // namespace dremlib::test

// drem/models/chirp/cramer_rao.hpp: the Cramér-Rao bound for the amplitude, frequency
// coefficient and phase of a power-law chirp in white Gaussian noise (docs/chirp.md):
//
//   y_k = A sin(psi_k) + v_k,   psi_k = omega0 tau_k + phi,   tau_k = t_k^n,   v_k ~ N(0, sigma^2)
//
// The gradient of the noise-free signal with respect to theta = (A, omega0, phi) at sample k is
//
//   g_k = (sin psi_k,  A tau_k cos psi_k,  A cos psi_k),
//
// the Fisher information of the samples is F = sum_k g_k g_k^T / sigma^2, and any unbiased
// estimate from those samples has cov(theta_hat) >= F^-1; the bound on each standard deviation
// is sigma sqrt((sum_k g_k g_k^T)^-1)_ii. It is a bound on spread only: a biased estimate may lie
// below it. phi is the phase at t = 0 (the estimator's), so its bound includes the uncertainty
// omega0 carries over from the record to t = 0; the bound on omega0 does not depend on that
// reference.
//
// ChirpInformation accumulates sum_k g_k g_k^T one sample at a time (fixed size, no heap), so
// the bound can follow a stream, e.g. the bound of the samples up to time t at t.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "drem/common.hpp"

namespace dremlib::chirp {

template <Real S>
class ChirpInformation {
 public:
  using Vector3 = Vector<S, 3>;
  using Matrix3 = Matrix<S, 3, 3>;

  /// The signal the bound is taken at (the true parameters).
  ChirpInformation(S A, S omega0, S n, S phi) : A_(A), omega0_(omega0), n_(n), phi_(phi) {}

  /// One sample at time t > 0.
  void add(S t) {
    const S tau = std::pow(t, n_);
    const S psi = omega0_ * tau + phi_;
    const S s = std::sin(psi), c = std::cos(psi);
    const Vector3 g(s, A_ * tau * c, A_ * c);
    info_.noalias() += g * g.transpose();
    ++samples_;
  }

  /// The samples t0, t0 + 1/rate, ..., up to t_end (round((t_end - t0) rate) + 1 of them, the
  /// simulator's grid).
  void add_grid(S t0, S t_end, S rate) {
    const auto count = static_cast<std::int64_t>(std::llround((t_end - t0) * rate)) + 1;
    for (std::int64_t k = 0; k < count; ++k) add(t0 + static_cast<S>(k) / rate);
  }

  std::int64_t samples() const { return samples_; }

  /// sum_k g_k g_k^T (the Fisher information for sigma = 1).
  const Matrix3& information() const { return info_; }

  /// The bound on the standard deviations of (A, omega0, phi) for noise of standard deviation
  /// sigma; NaN where the samples do not determine the parameters (fewer than three, or a
  /// singular information).
  Vector3 bound(S sigma) const {
    // F = D C D with D = diag(sqrt(F_ii)): C has a unit diagonal, and its inverse is taken by
    // cofactors (3 x 3), exact to the rounding of C whatever the scales of A, omega0 and t^n.
    const S nan = std::numeric_limits<S>::quiet_NaN();
    Vector3 d;
    for (int i = 0; i < 3; ++i) {
      if (!(info_(i, i) > S(0))) return Vector3::Constant(nan);
      d(i) = std::sqrt(info_(i, i));
    }
    const Matrix3 c = d.asDiagonal().inverse() * info_ * d.asDiagonal().inverse();
    const S c01 = c(0, 1), c02 = c(0, 2), c12 = c(1, 2);
    const Vector3 cof(S(1) - c12 * c12, S(1) - c02 * c02, S(1) - c01 * c01);
    const S det = S(1) - c01 * c01 - c02 * c02 - c12 * c12 + S(2) * c01 * c02 * c12;
    if (!(det > S(8) * std::numeric_limits<S>::epsilon())) return Vector3::Constant(nan);
    Vector3 out;
    for (int i = 0; i < 3; ++i) out(i) = sigma * std::sqrt(cof(i) / det) / d(i);
    return out;
  }

 private:
  S A_, omega0_, n_, phi_;
  Matrix3 info_ = Matrix3::Zero();
  std::int64_t samples_ = 0;
};

/// The bound on the standard deviations of (A, omega0, phi) from the samples t0, t0 + 1/rate,
/// ..., t_end of A sin(omega0 t^n + phi) in white Gaussian noise of standard deviation sigma.
template <Real S>
Vector<S, 3> cramer_rao_bound(S A, S omega0, S n, S phi, S sigma, S t0, S t_end, S rate) {
  ChirpInformation<S> info(A, omega0, n, phi);
  info.add_grid(t0, t_end, rate);
  return info.bound(sigma);
}

}  // namespace dremlib::chirp

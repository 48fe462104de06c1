// drem/estimator/exact_step.hpp: one exact sampled step of a scalar DREM estimator.
//
// On a scalar regression Z = Delta theta the gradient th' = k(t) (Z/Delta - th) with the gain
// k = gamma Delta^2 (or the normalised k = gamma (Delta/s)^2) held over a step of length h is
//   th <- c th + b Z,   c = exp(-k h),   b = (1 - c) / Delta.
// b is formed as -expm1(-x) / Delta with x = k h, finite however large Delta is (x = inf gives
// c = 0, b = 1/Delta), and as phi_1(-x) gamma h Delta / s^2 where x is subnormal or 1/Delta
// overflows, so it stays finite and accurate as Delta -> 0. No Euler step: gamma Delta^2 h
// reaches 1e20 with [Pyrkin2023]'s settings. A |Delta| so small that b overflows (below about
// 1 / max, in the subnormal range) takes no step.
//
// Normalisation: s is the running peak of |Delta| (forgotten at rate `peak_decay`, 1/s), so
// k = gamma (Delta/s)^2 lies in [0, gamma] whatever the scale of Delta: multiplying every Delta by
// any constant leaves the estimator unchanged. s = 1 gives the paper's unnormalised gain.
#pragma once

#include <cmath>
#include <limits>

#include "drem/common.hpp"

namespace dremlib {

template <Real S>
struct ScalarStep {
  S c = S(1);            ///< exp(-k h): the factor on the previous estimate (and on w)
  S b = S(0);            ///< (1 - c) / Delta: the factor on Z
  S one_minus_c = S(0);  ///< 1 - c, accurate also when c is within rounding of 1
};

/// Coefficients of th <- c th + b Z for gain gamma, Delta, scale s > 0 (s = 1: unnormalised).
template <Real S>
ScalarStep<S> exact_step(S gamma, S delta, S scale, S h) {
  ScalarStep<S> st;
  if (delta == S(0) || scale == S(0)) return st;
  // 1/Delta is formed beside x and the exponential, not after them: the step's chain of
  // dependent operations is then one division shorter.
  const S inv = S(1) / delta;
  const S r = scale == S(1) ? delta : delta / scale;
  const S gh = gamma * h;
  const S x = gh * r * r;
  if (x < S(1)) {
    // One transcendental: c = 1 + expm1(-x), accurate to rounding however small x is.
    const S em1 = std::expm1(-x);
    st.c = S(1) + em1;
    st.one_minus_c = -em1;
    // b = -expm1(-x) / Delta, or, where x is subnormal (expm1(-x) = -x has lost digits) or 1/Delta
    // overflows (Delta subnormal, normalised), phi_1(-x) gamma h Delta / s^2 with
    // phi_1(-x) = -expm1(-x) / x (divided by the scale last: r / scale alone overflows when the
    // scale is subnormal).
    const bool plain = x >= std::numeric_limits<S>::min() && std::isfinite(inv);
    st.b = plain ? -em1 * inv : (x > S(0) ? -em1 / x : S(1)) * gh * r / scale;
  } else {
    st.c = std::exp(-x);
    st.one_minus_c = S(1) - st.c;
    st.b = st.one_minus_c * inv;
  }
  // b ~ (1 - c) / Delta is not representable when |Delta| is below about 1 / max (subnormal):
  // such a sample counts as no excitation (no step), as Delta = 0 does.
  if (!std::isfinite(st.b)) return ScalarStep<S>{};
  return st;
}

/// How the gain is scaled: by nothing (the papers) or by the running peak of |Delta|.
template <Real S>
struct GainScaling {
  bool normalized = false;
  S peak_decay = S(0);  ///< 1/s; 0 keeps the largest |Delta| ever seen
};

/// The running scale s of GainScaling and the excitation diagnostics.
template <Real S>
class ExcitationMeter {
 public:
  ExcitationMeter() = default;
  explicit ExcitationMeter(GainScaling<S> g) : g_(g) {}

  void reset() { *this = ExcitationMeter(g_); }

  /// Takes the Delta of the new sample and the step h; returns the scale to use.
  S observe(S delta, S h) {
    delta_ = delta;
    integral_ += delta * delta * h;
    if (!g_.normalized) return S(1);
    const S mag = std::abs(delta);
    const S kept = g_.peak_decay > S(0) ? peak_ * std::exp(-g_.peak_decay * h) : peak_;
    peak_ = mag > kept ? mag : kept;
    return peak_;
  }

  S delta() const { return delta_; }
  /// int Delta^2 dt over the samples seen (sum of Delta_k^2 h_k); may overflow to inf.
  S delta_sq_integral() const { return integral_; }
  /// The normalisation scale s (1 when not normalised).
  S scale() const { return g_.normalized ? peak_ : S(1); }
  const GainScaling<S>& scaling() const { return g_; }

 private:
  GainScaling<S> g_;
  S delta_ = S(0);
  S integral_ = S(0);
  S peak_ = S(0);
};

/// The checks every scalar estimator's configuration shares: one finite gain > 0 per element,
/// a finite initial estimate of the same size, a finite peak_decay >= 0.
template <Real S, typename DG, typename DT>
void check_gains(Problems& p, const Eigen::MatrixBase<DG>& gamma,
                 const Eigen::MatrixBase<DT>& theta0, const GainScaling<S>& scaling) {
  p.check(gamma.size() == 0, "gamma", "no unknowns");
  p.check(gamma.size() != theta0.size(), "theta0", "needs one value per gain");
  p.check(!(gamma.array() > S(0)).all() || !gamma.allFinite(), "gamma",
          "every gain must be finite and > 0");
  p.check(!theta0.allFinite(), "theta0", "initial estimate must be finite");
  p.check(!(scaling.peak_decay >= S(0)) || !std::isfinite(scaling.peak_decay), "peak_decay",
          "must be finite and >= 0");
}

/// True when the step's inputs can enter the state: finite Delta, Z and h > 0.
template <Real S, typename DZ>
bool admissible(S delta, const Eigen::MatrixBase<DZ>& z, S h) {
  return std::isfinite(delta) && std::isfinite(h) && h > S(0) && z.allFinite();
}

}  // namespace dremlib

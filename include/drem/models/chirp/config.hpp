// drem/models/chirp/config.hpp: settings of the [Korotina2020] estimator
// (y = A sin(w0 t^n + phi)).
//
// Config{} is drem's default: scale-free, given only n (docs/chirp.md, "Defaults"): the gain
// normalised by the running peak of Delta (normalized, gamma = 8: the certificate w then falls as
// exp(-8 (t - t0)) whatever the amplitude and frequency, settled 2.3 s after t0), and the
// refinement on the signal model (refine = rls), which makes the estimate exact to rounding
// without noise and efficient with it. Config::paper() is the paper's example ([Korotina2020],
// its simulation section): the raw gain gamma Delta^2 with gamma_1 = gamma_2 = gamma_3 = 3.5
// (eq. 15), no refinement. Both: n = 3, t0 = 1, a = 0.5 (eq. 13), initial estimate
// theta(t0) = (0, 0, 1) (the prior). The other keys are drem's: the quadrature order,
// re-anchoring and decorrelation, the clock, the projection of eq. (12) and the threshold of the
// settled flag. validate() reports every bad value; nothing is clamped.
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/estimator/refine.hpp"

namespace dremlib::chirp {

/// The clock the extension (eq. 13) and the gradient (eq. 15) run on.
enum class Clock {
  t,    ///< time, as in the paper: a and gamma are per second
  tau,  ///< tau = t^n, in which the signal is a plain sinusoid: a and gamma are per unit of tau
};

template <Real S>
struct Config {
  using Vec3 = Vector<S, 3>;

  /// Exponent of the phase w0 t^n, known, > 1 (need not be an integer).
  S n = S(3);
  /// Start of the data, > 0: samples before t0 are rejected; the first accepted sample is the
  /// anchor of theta = x(anchor) (the paper's t0 when the data start at t0). kappa = n t0^(n-1)
  /// scales the second regressor for the whole record.
  S t0 = S(1);
  /// Forgetting rate of the Kreisselmeier extension (eq. 13), > 0, per unit of `clock`.
  S a = S(0.5);
  /// Gains of the gradient (eq. 15), each > 0, per unit of `clock` (normalized: of the gain
  /// gamma (Delta / peak|Delta|)^2; the paper's: of gamma Delta^2).
  Vec3 gamma = Vec3::Constant(S(8));
  /// A scale-free gain: the gradient's gain gamma (Delta / peak|Delta|)^2 with the running peak of
  /// |Delta| (the core's GainScaling) instead of the paper's gamma Delta^2, whose size goes with
  /// A^4 (Delta = det Psi grows with the square of the amplitude). Exact either way: only the
  /// rate of convergence changes.
  bool normalized = true;
  /// Clock of eq. (13) and (15). With Clock::tau the memory 1/a is a fixed stretch of tau, i.e.
  /// a fixed number of periods of the signal, however fast its frequency has grown.
  Clock clock = Clock::t;
  /// Initial estimate of x(t0) = (y, y', w0^2) at the first sample (eq. 6). Its third entry must
  /// be > 0 unless omega_min > 0 (the paper's argument for A without projection: th3 monotone
  /// from a positive start never reaches zero).
  Vec3 prior = Vec3(S(0), S(0), S(1));
  /// Projection max(omega_min^2, th3) in A and phi (the paper's proj, after eq. 12); 0: none,
  /// |th3| is used.
  S omega_min = S(0);
  /// Samples in the interpolant of the running integrals, 2..8 (2 = trapezoid; regressor.hpp).
  int nodes = 8;
  /// Re-anchoring period, s: once settled, the regression is moved to the current sample every
  /// `reanchor` seconds (estimator.hpp). 0 never moves it: theta stays x(t0), as in the paper.
  S reanchor = S(5);
  /// Keep the columns of Psi decorrelated by exact changes of coordinates (estimator.hpp); needs
  /// equal gains. Off: the paper's coordinates throughout (apart from re-anchoring).
  bool decorrelate = true;
  /// The flag `settled` is set once every w_i = exp(-gamma_i int Delta^2) (the share of the
  /// initial error still left, without noise) is at most settle_w; in (0, 1).
  S settle_w = S(1e-8);
  /// What A, omega0 and phi report once settled (refinement.hpp): none, the finite-time estimate
  /// throughout (the paper); rls, the least-squares fit of the signal model itself by recursive
  /// Gauss-Newton, started from the settled estimate (with error bars and the noise level).
  Refine refine = Refine::rls;

  /// The paper's example: the raw gain gamma Delta^2 with gamma = 3.5, no refinement.
  static Config paper() {
    Config c;
    c.normalized = false;
    c.gamma = Vec3::Constant(S(3.5));
    c.refine = Refine::none;
    return c;
  }

  Problems validate() const {
    Problems p;
    p.check(!(n > S(1)) || !std::isfinite(n), "n", "must be finite and > 1");
    p.check(!(t0 > S(0)) || !std::isfinite(t0), "t0", "must be finite and > 0");
    p.check(!(a > S(0)) || !std::isfinite(a), "a", "must be finite and > 0");
    p.check(!(gamma.array() > S(0)).all() || !gamma.allFinite(), "gamma",
            "every gain must be finite and > 0");
    p.check(!prior.allFinite(), "prior", "initial estimate must be finite");
    p.check(!(omega_min >= S(0)) || !std::isfinite(omega_min), "omega_min",
            "must be finite and >= 0");
    p.check(omega_min == S(0) && !(prior(2) > S(0)), "prior",
            "third entry (omega0^2) must be > 0 when there is no projection (omega_min = 0)");
    p.check(decorrelate && !(gamma(0) == gamma(1) && gamma(1) == gamma(2)), "decorrelate",
            "needs equal gains (set decorrelate = false for gains per element)");
    p.check(nodes < 2 || nodes > 8, "nodes", "must be in 2..8");
    p.check(!(reanchor >= S(0)) || !std::isfinite(reanchor), "reanchor",
            "must be finite and >= 0 (0: never)");
    p.check(!(settle_w > S(0) && settle_w < S(1)), "settle_w", "must lie in (0, 1)");
    return p;
  }
};

}  // namespace dremlib::chirp

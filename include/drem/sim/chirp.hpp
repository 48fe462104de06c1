// drem/sim/chirp.hpp: the signal of [Korotina2020], y = A sin(w0 t^n + phi), its state and noise.
//
// Host-only truth for tests, scenarios and figures: everything is a closed form, evaluated in
// long double (the phase w0 t^n reaches 1e6 rad on the long records), so there is nothing to
// integrate. The state is the paper's x = (y, y', w0^2) ([Korotina2020] eqs. 5-6): theta = x(t0).
// Also the running integrals of regressor.hpp in closed form, for checking the quadrature:
//   I1 = int_{tau_a}^{tau} y dtau' = (A/w0) (cos(w0 tau_a + phi) - cos(w0 tau + phi)),
//   I2 = int_{tau_a}^{tau} I1 dtau' = (A/w0) (cos(w0 tau_a + phi) (tau - tau_a)
//        - (sin(w0 tau + phi) - sin(w0 tau_a + phi)) / w0),        tau = t^n.
//
// GaussianNoise: N(0, sd^2) by Box-Muller on UniformNoise (noise.hpp), so a seed gives the same
// sequence on every platform and standard library.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "drem/sim/noise.hpp"

namespace dremlib::sim {

struct PowerLawChirp {
  double A = 1.5;
  double omega0 = 2.1;
  double n = 3.0;
  double phi = 0.0;

  long double tau(long double t) const { return std::pow(t, static_cast<long double>(n)); }
  long double phase(long double t) const { return omega0 * tau(t) + phi; }
  /// y(t)
  double value(long double t) const { return static_cast<double>(A * std::sin(phase(t))); }
  /// y'(t) = w0 n t^(n-1) A cos(w0 t^n + phi)
  double derivative(long double t) const {
    return static_cast<double>(omega0 * n * std::pow(t, static_cast<long double>(n - 1)) * A *
                               std::cos(phase(t)));
  }
  /// Instantaneous frequency n w0 t^(n-1), rad/s.
  double frequency(long double t) const {
    return static_cast<double>(n * omega0 * std::pow(t, static_cast<long double>(n - 1)));
  }
  /// x(t) = (y, y', w0^2): theta of the regression anchored at t (eq. 6).
  Eigen::Vector3d state(long double t) const {
    return Eigen::Vector3d(value(t), derivative(t), omega0 * omega0);
  }
  /// I1 and I2 from the anchor t_a to t (see the header).
  double i1(long double ta, long double t) const {
    return static_cast<double>(A / omega0 * (std::cos(phase(ta)) - std::cos(phase(t))));
  }
  double i2(long double ta, long double t) const {
    return static_cast<double>(A / omega0 *
                               (std::cos(phase(ta)) * (tau(t) - tau(ta)) -
                                (std::sin(phase(t)) - std::sin(phase(ta))) / omega0));
  }
};

}  // namespace dremlib::sim

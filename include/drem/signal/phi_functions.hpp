// drem/signal/phi_functions.hpp: the functions phi_1, phi_2 of exponential integrators, evaluated
// without cancellation, and the scalar lag 1/(p+a) discretised exactly for both holds.
//
//   phi_1(z) = (e^z - 1) / z,   phi_2(z) = (e^z - 1 - z) / z^2,   phi_1(0) = 1, phi_2(0) = 1/2.
//
// For x' = -a x + b v over a step h:
//   x_{k+1} = e^{-a h} x_k + b h phi_1(-a h) v_k                              (zero-order hold)
//   x_{k+1} = e^{-a h} x_k + b h [phi_1 - phi_2](-a h) v_k + b h phi_2(-a h) v_{k+1} (first-order)
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib {

/// phi_1(z) = expm1(z) / z, finite and accurate for every z (1 at z = 0).
template <Real S>
S phi1(S z) {
  if (z == S(0)) return S(1);
  if (std::isinf(z)) return z > 0 ? z : S(0);
  return std::expm1(z) / z;
}

/// phi_2(z) = (e^z - 1 - z) / z^2; a Taylor series near zero avoids the cancellation.
template <Real S>
S phi2(S z) {
  if (std::abs(z) < S(0.2)) {
    // sum_{k=0}^{10} z^k / (k+2)!: the remainder is below 0.2^11 / 13! ~ 3e-18.
    constexpr double inv_fact[11] = {1.0 / 2,       1.0 / 6,        1.0 / 24,       1.0 / 120,
                                     1.0 / 720,     1.0 / 5040,     1.0 / 40320,    1.0 / 362880,
                                     1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600};
    S sum = S(inv_fact[10]);
    for (int k = 9; k >= 0; --k) sum = sum * z + S(inv_fact[k]);
    return sum;
  }
  if (std::isinf(z)) return z > 0 ? z : S(0);
  return (std::expm1(z) - z) / (z * z);
}

/// Coefficients of one exact step of x' = -a x + b v: x_{k+1} = decay x_k + now v_k + next v_{k+1}.
template <Real S>
struct LagStep {
  S decay = S(1);
  S now = S(0);
  S next = S(0);

  static LagStep make(S a, S b, S h, Hold hold) {
    const S z = -a * h;
    LagStep c;
    c.decay = std::exp(z);
    if (hold == Hold::zero_order) {
      c.now = b * h * phi1(z);
      c.next = S(0);
    } else {
      const S p2 = phi2(z);
      c.now = b * h * (phi1(z) - p2);
      c.next = b * h * p2;
    }
    return c;
  }
};

}  // namespace dremlib

// drem/signal/fast_math.hpp: elementary functions faster than libm's where a model needs them in
// its update, accurate to about an ulp.
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

#include "drem/common.hpp"

namespace dremlib {

/// atan2(y, x) in (-pi, pi], to about an ulp of the larger of the result and pi/4 (the libm
/// atan2 is a few times dearer). Reduction: z = min/max of |x|, |y| in [0, 1], and
/// z > tan(pi/8) as (z - 1)/(z + 1) (atan z = pi/4 + atan of that), so |t| <= tan(pi/8) and
/// atan t = t + t w P(w), w = t^2, with P the Chebyshev fit of (atan(sqrt w)/sqrt w - 1)/w on
/// [0, (1.001 tan(pi/8))^2]: relative error 6e-18 (double, 11 terms) and 9e-11 (float, 6), below
/// the rounding of t itself. Then pi/4 + r, pi/2 - r and pi - r composed into one B + sigma r,
/// and the sign of y. Zeros, inf, nan and |x|, |y| beyond max/4 go to std::atan2.
template <Real S>
S fast_atan2(S y, S x) {
  const S ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const S num = swap ? ax : ay;
  const S den = swap ? ay : ax;
  if (!(den > S(0) && den <= S(0.25) * std::numeric_limits<S>::max())) return std::atan2(y, x);
  const bool big = num > S(0.41421356237309504880) * den;  // z > tan(pi/8)
  const S t = big ? (num - den) / (num + den) : num / den;
  const S w = t * t;
  // P by Estrin's scheme (coefficients lowest power first): the same terms as Horner's rule,
  // summed in a tree of depth log2 of the degree instead of a chain, so the phase is not held
  // back by eleven dependent multiply-adds.
  const S w2 = w * w;
  const S w4 = w2 * w2;
  S p;
  if constexpr (sizeof(S) <= 4) {
    constexpr S c[] = {S(-0.333333332786466724115),  S(0.199999770487861396093),
                       S(-0.142841398830812580162),  S(0.110711556047158942642),
                       S(-0.0862311602509026784117), S(0.050441168270641104101)};
    const S b0 = c[0] + c[1] * w, b1 = c[2] + c[3] * w, b2 = c[4] + c[5] * w;
    p = (b0 + b1 * w2) + b2 * w4;
  } else {
    constexpr S c[] = {
        S(-0.333333333333333300942),  S(0.199999999999954373381),   S(-0.142857142846491735105),
        S(0.11111111013860687802),    S(-0.0909090452147169074555), S(0.0769218187603684553083),
        S(-0.0666449294580626412431), S(0.0585798835024576219133),  S(-0.0508461035763176513628),
        S(0.0392074332126119614913),  S(-0.0191472489646117653239)};
    const S b0 = c[0] + c[1] * w, b1 = c[2] + c[3] * w, b2 = c[4] + c[5] * w;
    const S b3 = c[6] + c[7] * w, b4 = c[8] + c[9] * w;
    const S w8 = w4 * w4;
    p = ((b0 + b1 * w2) + (b2 + b3 * w2) * w4) + (b4 + c[10] * w2) * w8;
  }
  const S r = t + (t * w) * p;  // atan t
  // The octant in one step: r -> B + sigma r, B in {0, pi/4, pi/2, 3 pi/4, pi} (as hi + lo), for
  // the reductions z > tan(pi/8) (pi/4 + r), |y| > |x| (pi/2 - r) and x < 0 (pi - r) composed.
  constexpr long double pi = std::numbers::pi_v<long double>;
  constexpr long double base[8] = {0, pi / 4, pi / 2, pi / 4, pi, 3 * pi / 4, pi / 2, 3 * pi / 4};
  constexpr S sigma[8] = {S(1), S(1), S(-1), S(-1), S(-1), S(-1), S(1), S(1)};
  constexpr auto hi = [](long double b) { return S(b); };
  constexpr S base_hi[8] = {hi(base[0]), hi(base[1]), hi(base[2]), hi(base[3]),
                            hi(base[4]), hi(base[5]), hi(base[6]), hi(base[7])};
  constexpr auto lo = [](long double b) { return S(b - static_cast<long double>(S(b))); };
  constexpr S base_lo[8] = {lo(base[0]), lo(base[1]), lo(base[2]), lo(base[3]),
                            lo(base[4]), lo(base[5]), lo(base[6]), lo(base[7])};
  const int octant = int(big) | int(swap) << 1 | int(x < S(0)) << 2;
  const S turned = base_hi[octant] + (sigma[octant] * r + base_lo[octant]);
  return std::copysign(turned, y);
}

}  // namespace dremlib

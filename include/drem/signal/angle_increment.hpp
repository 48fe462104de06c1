// drem/signal/angle_increment.hpp: increments of a measured angle, unwrapped.
#pragma once

#include <cmath>
#include <numbers>

#include "drem/common.hpp"

namespace dremlib {

/// Increments of an angle, unwrapped: theta may arrive wrapped to [0, 2 pi) (an encoder) or
/// continuous; each increment is taken as remainder(theta_k - theta_{k-1}, 2 pi), which is the
/// plain difference whenever it is below pi in magnitude (every physical sampling of a rotor: pi
/// rad per sample is 600 000 rpm at 20 kHz).
template <Real S>
class AngleIncrement {
 public:
  void first(S theta) { raw_ = theta; }
  /// theta_k - theta_{k-1}, unwrapped.
  S next(S theta) {
    // remainder(x, 2 pi) is x itself for |x| <= pi (its quotient rounds to 0, a tie to even):
    // the library call only for a wrapped angle.
    const S x = theta - raw_;
    raw_ = theta;
    return std::abs(x) <= std::numbers::pi_v<S> ? x
                                                : std::remainder(x, S(2) * std::numbers::pi_v<S>);
  }

 private:
  S raw_ = S(0);
};

}  // namespace dremlib

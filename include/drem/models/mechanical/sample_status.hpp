// drem/models/mechanical/sample_status.hpp: what an estimator did with a sample, and the angle
// unwrapping shared by the mechanical and PMSM models.
#pragma once

#include <cmath>
#include <numbers>

#include "drem/common.hpp"

namespace dremlib::mechanical {

/// What update() did with the sample it was given.
enum class SampleStatus {
  first,                ///< the first sample: filters initialised, no estimation step yet
  accepted,             ///< one step from the previous sample to this one
  rejected_non_finite,  ///< a value was NaN or infinite: ignored, state kept
  rejected_time,        ///< t not after the previous accepted sample: ignored, state kept
  invalid_config,       ///< the configuration has problems (see problems()): nothing is estimated
};

inline const char* to_string(SampleStatus s) {
  switch (s) {
    case SampleStatus::first:
      return "first";
    case SampleStatus::accepted:
      return "accepted";
    case SampleStatus::rejected_non_finite:
      return "rejected: a value is not finite";
    case SampleStatus::rejected_time:
      return "rejected: t does not increase";
    case SampleStatus::invalid_config:
      return "rejected: invalid configuration";
  }
  return "unknown";
}

/// Increments of the mechanical angle, unwrapped: theta may arrive wrapped to [0, 2 pi) (an
/// encoder) or continuous; each increment is taken as remainder(theta_k - theta_{k-1}, 2 pi),
/// which is the plain difference whenever it is below pi in magnitude (every physical sampling:
/// pi rad per sample is 600 000 rpm at 20 kHz).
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

}  // namespace dremlib::mechanical

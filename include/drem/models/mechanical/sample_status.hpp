// drem/models/mechanical/sample_status.hpp: what the mechanical and PMSM estimators did with a
// sample (the angle unwrapping they share is signal/angle_increment.hpp).
#pragma once

#include "drem/common.hpp"
#include "drem/signal/angle_increment.hpp"

namespace dremlib::mechanical {

using dremlib::AngleIncrement;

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

}  // namespace dremlib::mechanical

// drem/estimator/sample_status.hpp: what a model's estimator did with a sample, the same states
// for every model (chirp, timevarying, mechanical, pmsm), reported in its Estimate::status.
//
// Taken (taken() is true): first, accepted, out_of_range; the sample entered the filters. Rejected:
// every other state; the sample was ignored and the estimator's state is exactly as before.
#pragma once

namespace dremlib {

/// What update() did with the sample it was given.
enum class SampleStatus {
  first,     ///< the first sample: filters initialised, no estimation step yet
  accepted,  ///< one step from the previous sample to this one
  /// Taken into the filters, but Delta or Z was not finite (out of the floating-point range): the
  /// estimator refused the step and kept its estimate.
  out_of_range,
  rejected_non_finite,  ///< a value was NaN or infinite: ignored, state kept
  rejected_before_t0,   ///< t before the model's start t0 (chirp): ignored, state kept
  rejected_time,        ///< t not after the previous taken sample: ignored, state kept
  invalid_config,       ///< the configuration has problems (see problems()): nothing is estimated
};

/// True when the sample entered the filters (first, accepted, out_of_range).
constexpr bool taken(SampleStatus s) {
  return s == SampleStatus::first || s == SampleStatus::accepted || s == SampleStatus::out_of_range;
}

inline const char* to_string(SampleStatus s) {
  switch (s) {
    case SampleStatus::first:
      return "first";
    case SampleStatus::accepted:
      return "accepted";
    case SampleStatus::out_of_range:
      return "Delta or Z not finite (out of the floating-point range)";
    case SampleStatus::rejected_non_finite:
      return "rejected: a value is not finite";
    case SampleStatus::rejected_before_t0:
      return "rejected: t is before t0";
    case SampleStatus::rejected_time:
      return "rejected: t does not increase";
    case SampleStatus::invalid_config:
      return "rejected: invalid configuration";
  }
  return "unknown";
}

}  // namespace dremlib

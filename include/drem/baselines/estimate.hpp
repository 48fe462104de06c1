// drem/baselines/estimate.hpp: what every baseline estimator reports after a sample.
#pragma once

#include "drem/common.hpp"

namespace dremlib::baselines {

template <Real S, int N, int MaxN = N>
struct Estimate {
  Vector<S, N, MaxN> theta;  ///< the estimate of the regression's unknowns
  long samples = 0;          ///< samples taken
  bool accepted = false;     ///< whether update() took the last sample
};

}  // namespace dremlib::baselines

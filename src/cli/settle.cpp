#include "settle.hpp"

#include <cmath>
#include <limits>

namespace dremcli {

double SettleTracker::relative_error(double truth, double estimate, double scale) {
  const double err = std::abs(estimate - truth);
  if (!std::isfinite(err)) return std::numeric_limits<double>::infinity();
  const double denom = scale > 0 ? scale : std::abs(truth);
  if (denom == 0) return err == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return err / denom;
}

void SettleTracker::add(double t, double truth, double estimate) {
  truth_ = truth;
  estimate_ = estimate;
  rel_error_ = relative_error(truth, estimate, scale_);
  ++rows_;
  if (rel_error_ <= tolerance_) {
    if (!inside_) {
      inside_ = true;
      since_ = t;
    }
  } else {
    inside_ = false;
  }
}

}  // namespace dremcli

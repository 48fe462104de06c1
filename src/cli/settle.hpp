// When an estimate settles: the first time after which its relative error stays within a
// tolerance (1 % in summary.json), found in one pass over the rows in constant memory.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

namespace dremcli {

class SettleTracker {
 public:
  // scale > 0: relative error = |estimate - truth| / scale; scale == 0: divided by |truth|.
  explicit SettleTracker(double tolerance = 0.01, double scale = 0)
      : tolerance_(tolerance), scale_(scale) {}

  void add(double t, double truth, double estimate);

  // Start of the last run of rows within tolerance that lasts to the end; nullopt when the last
  // row is outside it (or there were no rows).
  std::optional<double> settled_at() const {
    return inside_ ? std::optional<double>(since_) : std::nullopt;
  }
  // The last row's values (NaN before the first row). rel_error is +inf for a non-finite
  // estimate, or for a nonzero error against a zero truth without a scale.
  double last_truth() const { return truth_; }
  double last_estimate() const { return estimate_; }
  double last_rel_error() const { return rel_error_; }
  std::uint64_t rows() const { return rows_; }

  static double relative_error(double truth, double estimate, double scale);

 private:
  double tolerance_;
  double scale_;
  bool inside_ = false;
  double since_ = 0;
  double truth_ = std::numeric_limits<double>::quiet_NaN();
  double estimate_ = std::numeric_limits<double>::quiet_NaN();
  double rel_error_ = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t rows_ = 0;
};

}  // namespace dremcli

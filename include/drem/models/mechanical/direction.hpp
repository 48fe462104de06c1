// drem/models/mechanical/direction.hpp: the direction of motion sign(theta') from the angle's
// increments, without differentiating noise into it, and the instant of each reversal.
//
// The direction changes once the angle has come back by more than a hysteresis h from its extreme
// in the current direction (h = 0: the smallest non-zero step seen so far, one count of a
// quantised encoder; so a quantised angle that dithers between two counts does not reverse). From
// rest (direction 0), the first move beyond h sets it. A reversal is found a few samples after it
// happened; its instant is estimated from the samples around the extreme:
//   - a peak of one sample: the vertex of the parabola through it and its two neighbours (exact to
//     O(h^3) for a smooth motion, whatever the sampling rate);
//   - a flat extreme (a quantised encoder holds one count around the vertex, or the axis stuck):
//     the middle between the crossings into and out of the extreme count, each taken half-way
//     between the samples on either side.
// The axis stands when the angle has not moved by more than h from where it last moved for longer
// than stand_time (a quantised angle dithering by one count stands).
#pragma once

#include <algorithm>
#include <cmath>

#include "drem/common.hpp"

namespace dremlib::mechanical {

template <Real S, Real Time = double>
class Direction {
 public:
  /// What next() found.
  struct Change {
    bool changed = false;  ///< the direction changed with this sample
    int from = 0, to = 0;  ///< the directions before and after (-1, 0, +1)
    Time at = Time(0);     ///< the estimated instant of the change (<= the sample's t)
  };

  /// hysteresis >= 0 (0: the smallest non-zero step), stand_time >= 0 [s].
  Direction(S hysteresis = S(0), Time stand_time = Time(0))
      : fixed_(hysteresis), stand_time_(stand_time) {}

  void reset(Time t) {
    dir_ = 0;
    smallest_ = S(0);
    rel_ = S(0);
    moved_ = S(0);
    t_moved_ = t;
    t_prev_ = t;
    begin(t, S(0), t);
  }

  /// The sample at t, d = its angle increment.
  Change next(Time t, S d) {
    Change c;
    c.from = dir_;
    const S ad = std::abs(d);
    if (ad > S(0) && (smallest_ == S(0) || ad < smallest_)) smallest_ = ad;
    const S h = hysteresis();
    // Standing: no move beyond h since t_moved_.
    moved_ += d;
    if (std::abs(moved_) > h) {
      moved_ = S(0);
      t_moved_ = t;
    }
    if (dir_ == 0) {
      // rel_ is the angle relative to where it was at rest; ext_ the last sample at rest.
      rel_ += d;
      if (std::abs(rel_) > h && rel_ != S(0)) {
        dir_ = rel_ > S(0) ? 1 : -1;
        c.changed = true;
        c.to = dir_;
        c.at = t_first_;
        begin(t, -S(dir_) * d, t_prev_);  // the current sample as the extreme so far
        rel_ = S(0);
      } else if (rel_ == S(0)) {
        t_first_ = t;  // still at rest: the motion starts after this sample
      }
    } else {
      // rel_: the angle relative to the extreme, signed so that moving on is positive.
      const S r = rel_ + S(dir_) * d;
      if (r > S(0)) {  // a new extreme: it becomes the newest sample
        begin(t, -S(dir_) * d, t_prev_);
        rel_ = S(0);
      } else if (r == S(0)) {
        t_last_ = t;  // flat at the extreme (or back at it)
        have_after_ = false;
        rel_ = S(0);
      } else {
        if (!have_after_) {
          have_after_ = true;
          t_after_ = t;
          r_after_ = r;
        }
        rel_ = r;
        if (-r > h) {
          c.changed = true;
          c.to = -dir_;
          c.at = reversal_instant();
          dir_ = -dir_;
          // The new extreme is the newest sample: the angle has come back |r| from the old one.
          begin(t, -S(dir_) * d, t_prev_);
          rel_ = S(0);
        }
      }
    }
    c.to = dir_;
    t_prev_ = t;
    return c;
  }

  int direction() const { return dir_; }
  /// The angle has not moved beyond the hysteresis for longer than stand_time.
  bool standing(Time t) const { return t - t_moved_ > stand_time_; }
  /// The hysteresis in use.
  S hysteresis() const { return fixed_ > S(0) ? fixed_ : smallest_; }

 private:
  // A new extreme at t (r_before: the sample before it, relative to it, at t_before).
  void begin(Time t, S r_before, Time t_before) {
    t_first_ = t_last_ = t;
    t_before_ = t_before;
    r_before_ = r_before;
    have_after_ = false;
    t_after_ = t;
    r_after_ = S(0);
  }

  Time reversal_instant() const {
    if (t_last_ > t_first_ || !(t_before_ < t_first_)) {  // flat: the middle of the crossings
      const Time in = t_before_ < t_first_ ? Time(0.5) * (t_before_ + t_first_) : t_first_;
      const Time out = Time(0.5) * (t_last_ + t_after_);
      return Time(0.5) * (in + out);
    }
    // One peak sample at t_first_ (r = 0) between (t_before_, r_before_) and (t_after_, r_after_):
    // the vertex of the parabola through the three, in times relative to the peak.
    const Time x0 = t_before_ - t_first_, x2 = t_after_ - t_first_;
    const Time y0 = Time(r_before_), y2 = Time(r_after_);
    // y = a x^2 + b x through (x0, y0), (0, 0), (x2, y2).
    const Time den = x0 * x2 * (x0 - x2);
    const Time a = (y0 * x2 - y2 * x0) / den;
    const Time b = (y2 * x0 * x0 - y0 * x2 * x2) / den;
    if (!(a < Time(0)) || !std::isfinite(b / a)) return t_first_;
    const Time v = -b / (Time(2) * a);
    return t_first_ + std::clamp(v, x0, x2);
  }

  S fixed_ = S(0);
  Time stand_time_ = Time(0);
  int dir_ = 0;
  S smallest_ = S(0);
  S rel_ = S(0);
  S moved_ = S(0);
  Time t_moved_ = Time(0), t_prev_ = Time(0);
  // The current extreme: first and last sample at it, the sample before and the first after.
  Time t_first_ = Time(0), t_last_ = Time(0), t_before_ = Time(0), t_after_ = Time(0);
  S r_before_ = S(0), r_after_ = S(0);
  bool have_after_ = false;
};

}  // namespace dremlib::mechanical

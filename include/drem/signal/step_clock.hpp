// drem/signal/step_clock.hpp: the step length of sampled time stamps, with their rounding taken
// out.
//
// The filters here cache their exact coefficients per step length h and recompute them (matrix
// exponentials: up to a 19 x 19 one) whenever h changes. Time stamps of uniform sampling,
// t_k = t_0 + k / rate in floating point, do not give one h: t_k - t_{k-1} differs from sample to
// sample by the rounding of the stamps, about ulp(t_k), which relative to h is ~ k eps (at 100 kHz
// and t = 0.4 s, 25000 eps). Taken literally, every sample would recompute every exponential,
// for a difference the data cannot tell from rounding.
//
// StepClock tracks the filters' own time, T = a + n h_c (the steps it has returned summed, from
// a grid anchor a), and returns h_c again whenever that lands on the new stamp to within the
// stamps' rounding,
//     |t - (T + h_c)| <= tol,  tol = 4 eps max(|t|, |t_prev|)   (eps of Time),
// so the filters' instants stay on the stamps to within tol:
// the exactness the stamps themselves carry. Otherwise:
//  - the literal spacing is still h_c (|dt - h_c| <= 2 tol) but T has drifted from the stamps (h_c
//    was slightly off): this step lands on t (t - T), and h_c is refit as the mean spacing since
//    the grid began, (t - t_o) / m, whose error shrinks like 1/m, so refits come ever rarer:
//    O(log N) coefficient sets (two per refit) in N uniform samples;
//  - else (a change of rate, a gap, irregular sampling) a new grid starts with the step that lands
//    on t, t - T (= t - t_prev to rounding): computed for that step, as it must be.
//
// Header-only, no allocation, no exceptions; Time is the type of the stamps (double, or S).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "drem/common.hpp"

namespace dremlib {

template <Real S, Real Time = double>
class StepClock {
 public:
  /// Forgets the grid: the next step starts a new one.
  void reset() { grid_ = false; }

  /// The step from t_prev to t (t > t_prev, both finite) to hand to the filters.
  S step(Time t_prev, Time t) {
    if (!grid_) return start(t_prev, t, t - t_prev);
    const Time tol =
        Time(4) * std::numeric_limits<Time>::epsilon() * std::max(std::abs(t), std::abs(t_prev));
    const Time now = anchor_ + static_cast<Time>(n_) * hc_;  // the filters' time at t_prev
    const Time landing = t - now;
    ++m_;
    if (std::abs(landing - hc_) <= tol) {
      ++n_;
      return h_;
    }
    if (std::abs((t - t_prev) - hc_) <= Time(2) * tol) {  // same spacing; h_c slightly off
      // Land on t (one step of its own), then go on with the refit step from there.
      hc_ = (t - origin_) / static_cast<Time>(m_);
      h_ = static_cast<S>(hc_);
      anchor_ = t;
      n_ = 0;
      ++refits_;
      return static_cast<S>(landing);
    }
    return start(t_prev, t, landing);
  }

  /// Grids started and step refits so far (each costs the filters one set of coefficients).
  long grids() const { return grids_; }
  long refits() const { return refits_; }

 private:
  S start(Time t_prev, Time t, Time landing) {
    anchor_ = t - landing;  // the filters' time at t_prev
    origin_ = t_prev;
    hc_ = landing;
    h_ = static_cast<S>(landing);
    n_ = 1;
    m_ = 1;
    grid_ = true;
    ++grids_;
    return h_;
  }

  Time anchor_ = Time(0), origin_ = Time(0), hc_ = Time(0);
  S h_ = S(0);
  long n_ = 0, m_ = 0;
  bool grid_ = false;
  long grids_ = 0, refits_ = 0;
};

}  // namespace dremlib

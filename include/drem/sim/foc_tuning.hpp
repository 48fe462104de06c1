// PI gains for the FOC loops from the motor parameters, by a bandwidth rule.
//
// Current loop (each dq axis, decoupling terms neglected): plant 1 / (L s + R). With
//     kp = L w_c,   ki = R w_c
// the PI zero ki / kp = R / L cancels the electrical pole and the loop becomes w_c / s: the
// closed current loop is w_c / (s + w_c). (The paper's current gains are of this form: 0.1601 /
// 0.04003 = 4.0 rad/s and 35.5 / 8.875 = 4.0 rad/s.)
//
// Speed loop, the current loop taken as ideal: plant K_t / (j s + f), K_t = n_p lam_m. With
//     kp = |j i w_s + f| / K_t,   ki = kp w_s / zero_ratio
// the loop gain has magnitude ~1 at w_s and its PI zero a factor zero_ratio below, so the phase
// margin is about atan(zero_ratio) - atan(w_s / w_c) (76 - 6 = 70 degrees for zero_ratio = 4,
// w_c = 10 w_s). Unlike pole cancellation this keeps load rejection fast when f / j is slow.
//
// For a digital loop at f_c, keep w_c h small (h = 1 / f_c): gains_for_control_rate takes
// w_c = 2 pi f_c / 30 (w_c h = 0.21) and w_s = w_c / 10. All bandwidths in rad/s.
#pragma once

#include <cmath>
#include <numbers>

#include "drem/sim/foc.hpp"
#include "drem/sim/pmsm_plant.hpp"

namespace dremlib::sim {

struct FocGains {
  PiGains speed;
  PiGains current;
};

/// Current PI placing the closed current loop at w_c / (s + w_c) (a salient motor's: about, with
/// the mean of L_d and L_q).
inline PiGains current_gains_for_bandwidth(const MotorParams& m, double w_c) {
  return {m.mean_inductance() * w_c, m.R * w_c};
}

/// Speed PI with crossover near w_s and its zero at w_s / zero_ratio.
inline PiGains speed_gains_for_bandwidth(const MotorParams& m, double w_s,
                                         double zero_ratio = 4.0) {
  const double kp = std::hypot(m.j * w_s, m.f) / m.torque_constant();
  return {kp, kp * w_s / zero_ratio};
}

/// Both loops from explicit bandwidths w_c (current) and w_s (speed), w_s well below w_c.
inline FocGains gains_for_bandwidth(const MotorParams& m, double w_c, double w_s,
                                    double zero_ratio = 4.0) {
  return {speed_gains_for_bandwidth(m, w_s, zero_ratio), current_gains_for_bandwidth(m, w_c)};
}

/// Both loops from the control rate f_c [Hz]: w_c = 2 pi f_c / 30, w_s = w_c / 10.
inline FocGains gains_for_control_rate(const MotorParams& m, double control_rate_hz) {
  const double w_c = 2.0 * std::numbers::pi * control_rate_hz / 30.0;
  return gains_for_bandwidth(m, w_c, w_c / 10.0);
}

}  // namespace dremlib::sim

// drem/models/pmsm/dead_time.hpp: the inverter's dead-time voltage error in the alpha-beta frame,
// one model for the drive simulator's imperfection (sim::DriveImperfections) and the estimator's
// compensation (pmsm::Compensation). Each phase x = a, b, c of the amplitude-invariant Clarke
// transform is off by -sign(i_x) dv, dv = V_dc t_dead / T_pwm; the error's alpha-beta components
// are the Clarke transform of the three (its common mode drops out).
#pragma once

#include <array>
#include <numbers>

#include "drem/common.hpp"

namespace dremlib::pmsm {

/// (u_alpha, u_beta) to add to the commanded voltage for currents (i_alpha, i_beta).
template <Real S>
std::array<S, 2> dead_time_error(S i_alpha, S i_beta, S dv) {
  const S ia = i_alpha, ib = S(-0.5) * i_alpha + S(0.5) * std::numbers::sqrt3_v<S> * i_beta;
  const S ic = -ia - ib;
  const auto err = [dv](S i) { return i > S(0) ? -dv : i < S(0) ? dv : S(0); };
  const S ea = err(ia), eb = err(ib), ec = err(ic);
  return {S(2) / S(3) * (ea - S(0.5) * eb - S(0.5) * ec), (eb - ec) / std::numbers::sqrt3_v<S>};
}

}  // namespace dremlib::pmsm

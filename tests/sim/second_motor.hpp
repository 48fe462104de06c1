// A second motor for the simulator tests, unlike the paper's: low resistance and inductance, four
// pole pairs, weak magnets, and mechanical time constant j / f = 0.1 s (the paper's: 1.2 ms).
#pragma once

#include "drem/sim/pmsm_plant.hpp"

namespace dremlib::sim::test {

inline MotorParams second_motor() {
  MotorParams m;
  m.R = 1.2;
  m.L = 3.5e-3;
  m.lambda_m = 0.05;
  m.pole_pairs = 4;
  m.j = 1e-4;
  m.f = 1e-3;
  return m;
}

}  // namespace dremlib::sim::test

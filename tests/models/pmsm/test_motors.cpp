// Motors the estimator was not tuned for, driven by the simulator's FOC through a varying speed
// reference at 20 kHz, estimated with the defaults and only pole_pairs set (target: stage 1
// within 1 %, stage 2 within 5 %).
#include <gtest/gtest.h>

#include <cstdio>

#include "drive_cases.hpp"

namespace {

using pmsm_test::evaluate;
using pmsm_test::Outcome;

template <typename S>
Outcome run_motor(int index) {
  const auto c = pmsm_test::other_motors()[static_cast<std::size_t>(index)];
  const Outcome o = evaluate<S>(pmsm_test::defaults<S>(c.motor.pole_pairs),
                                pmsm_test::motor_run(index), 0.5, 0.5);
  std::printf(
      "%s (%s), at 1 s: R %+.2e L %+.2e lm %+.2e j %+.2e f %+.2e tau_L %+.2e; max after 0.5 s: "
      "stage 1 %.2e, stage 2 %.2e\n",
      c.name, sizeof(S) == 4 ? "float" : "double", o.final_signed.e[0], o.final_signed.e[1],
      o.final_signed.e[2], o.final_signed.e[3], o.final_signed.e[4], o.final_signed.e[5],
      o.max_after1.stage1(), o.max_after2.stage2());
  return o;
}

// The largest relative errors from 0.5 s to 1 s, measured (double; float within 1 % of them):
//   1.2 Ohm:   stage 1 1.6e-4 (L), stage 2 7.9e-5
//   0.05 Ohm:  stage 1 6.4e-3 (L), stage 2 6.0e-3 (f): 33 samples per electrical period at
//              20 kHz, and L i' is 1 % of the voltage, so the hold's h^2 error shows in L
//   10 Ohm:    stage 1 2.0e-5,     stage 2 1.6e-4
struct Bound {
  double stage1, stage2;
};
constexpr Bound kBounds[] = {{2.5e-4, 1.2e-4}, {8e-3, 8e-3}, {3e-5, 2.5e-4}};

class PmsmMotors : public ::testing::TestWithParam<int> {};

TEST_P(PmsmMotors, defaults_with_only_pole_pairs_identify_both_stages) {
  const Bound b = kBounds[GetParam()];
  for (const Outcome& o : {run_motor<double>(GetParam()), run_motor<float>(GetParam())}) {
    // The target: stage 1 within 1 %, stage 2 within 5 % (docs/pmsm.md).
    EXPECT_LT(o.max_after1.stage1(), 0.01);
    EXPECT_LT(o.max_after2.stage2(), 0.05);
    EXPECT_LT(o.max_after1.stage1(), b.stage1);
    EXPECT_LT(o.max_after2.stage2(), b.stage2);
    // Both stages start after 15 time constants of their slowest filter (0.3 s) and converge.
    EXPECT_NEAR(o.converged1, 0.3, 0.01);
    EXPECT_NEAR(o.converged2, 0.3, 0.01);
  }
}

INSTANTIATE_TEST_SUITE_P(ThreeMotors, PmsmMotors, ::testing::Values(0, 1, 2));

}  // namespace

// The paper's drive ([Pyrkin2023]) at 100 kHz without noise against the reference figures of an
// independent reimplementation ([Ref-Pyrkin2023], docs/references.md).
//
// [Ref-Pyrkin2023] (RK4 plant at 100 kHz, continuous PI) gives
// |i| <= 1.06 A, |u| <= 29 V after the transients and a speed of 16.5 rad/s at t = 1 s. The loops
// are slow (current bandwidth kp / L = 4 rad/s) and the speed oscillates with a period of about
// 0.35 s, so the maxima depend on the window: here (digital PI + ZOH at 100 kHz, dopri5 plant)
//     t in [0.2, 1]: max|i| = 1.163 A, max|u| = 33.67 V   (includes the swing peaking at 0.4 s)
//     t in [0.5, 1]: max|i| = 1.016 A, max|u| = 29.27 V   (the reference's: -4 %, +1 %)
//     w(1 s) = 16.5066 rad/s                               (ref.: 16.5)
// The paper's own |i| <= 0.85 A, |u| <= 23.5 V are not reproduced by the reference either.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "drem/sim/pmsm_drive.hpp"

namespace dremlib::sim {
namespace {

struct Figures {
  double max_i_after_02 = 0.0;
  double max_u_after_02 = 0.0;
  double max_i_after_05 = 0.0;
  double max_u_after_05 = 0.0;
  double omega_at_1 = 0.0;
};

Figures paper_figures(double rate) {
  DriveConfig cfg = DriveConfig::paper();
  cfg.noise = {};
  cfg.control_rate = rate;
  PmsmDrive drive(cfg);
  Figures f;
  drive.run(1.0, [&f](const DriveSample& s) {
    const double i = std::hypot(s.truth.i_alpha, s.truth.i_beta);
    const double u = std::hypot(s.truth.u_alpha, s.truth.u_beta);
    if (s.t >= 0.2) {
      f.max_i_after_02 = std::max(f.max_i_after_02, i);
      f.max_u_after_02 = std::max(f.max_u_after_02, u);
    }
    if (s.t >= 0.5) {
      f.max_i_after_05 = std::max(f.max_i_after_05, i);
      f.max_u_after_05 = std::max(f.max_u_after_05, u);
    }
  });
  f.omega_at_1 = drive.state().omega;  // drive.t() == 1 s exactly
  std::cout << "paper drive at " << rate << " Hz: t >= 0.2 s: max|i| = " << f.max_i_after_02
            << " A, max|u| = " << f.max_u_after_02
            << " V; t >= 0.5 s: max|i| = " << f.max_i_after_05
            << " A, max|u| = " << f.max_u_after_05 << " V; w(1 s) = " << f.omega_at_1 << " rad/s\n";
  return f;
}

TEST(SimPaperDrive, current_voltage_and_speed_at_100_khz_match_the_reference_drive) {
  const Figures f = paper_figures(100e3);
  RecordProperty("max_i_after_0_5", std::to_string(f.max_i_after_05));
  RecordProperty("max_u_after_0_5", std::to_string(f.max_u_after_05));
  RecordProperty("omega_at_1", std::to_string(f.omega_at_1));
  EXPECT_NEAR(f.omega_at_1, 16.5, 0.01 * 16.5);
  EXPECT_NEAR(f.max_i_after_05, 1.06, 0.05 * 1.06);
  EXPECT_NEAR(f.max_u_after_05, 29.0, 0.05 * 29.0);
  // Our own figures over the longer window (regression guard, 1 %).
  EXPECT_NEAR(f.max_i_after_02, 1.163, 0.01 * 1.163);
  EXPECT_NEAR(f.max_u_after_02, 33.67, 0.01 * 33.67);
}

// A digital PI with ZOH approaches the continuous loop as f_c grows: 20 kHz is already within
// 0.2 % of 100 kHz on the speed at 1 s.
TEST(SimPaperDrive, digital_loop_at_20_khz_is_close_to_100_khz) {
  const Figures a = paper_figures(100e3);
  const Figures b = paper_figures(20e3);
  EXPECT_NEAR(b.omega_at_1, a.omega_at_1, 0.002 * a.omega_at_1);
  EXPECT_NEAR(b.max_i_after_05, a.max_i_after_05, 0.002 * a.max_i_after_05);
  EXPECT_NEAR(b.max_u_after_05, a.max_u_after_05, 0.002 * a.max_u_after_05);
  EXPECT_NE(b.omega_at_1, a.omega_at_1);
}

}  // namespace
}  // namespace dremlib::sim

// The paper's scenario ([Pyrkin2023]) at 100 kHz, recorded once: the defaults and the paper's own
// settings against the independent reference [Ref-Pyrkin2023] and the targets of docs/pmsm.md,
// without and with the paper's noise; holds, the flux mode of stage 2, wrapped angles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "drive_cases.hpp"

namespace {

using dremlib::Hold;
using dremlib::pmsm::Config;
using dremlib::pmsm::Estimator;
using dremlib::pmsm::Stage2Torque;
using pmsm_test::evaluate;
using pmsm_test::Outcome;
using pmsm_test::paper_run;

void print(const char* label, const Outcome& o) {
  std::printf(
      "%s: largest errors in the windows: R %.2e L %.2e lm %.2e | j %.2e f %.2e tau_L %.2e\n"
      "    at 1 s: R %+.3e L %+.3e lm %+.3e j %+.3e f %+.3e tau_L %+.3e; converged at %.4f, "
      "%.4f s\n",
      label, o.max_after1.e[0], o.max_after1.e[1], o.max_after1.e[2], o.max_after2.e[3],
      o.max_after2.e[4], o.max_after2.e[5], o.final_signed.e[0], o.final_signed.e[1],
      o.final_signed.e[2], o.final_signed.e[3], o.final_signed.e[4], o.final_signed.e[5],
      o.converged1, o.converged2);
}

// The target: R, L, lambda_m within 1e-5 from 0.5 s, j, f, tau_L within 1 % from 0.6 s, sampled at
// 100 kHz (first-order hold on i, C(theta), theta and the torque).
TEST(PmsmPaper, defaults_without_noise_meet_the_targets_from_0_5_and_0_6_s) {
  const Outcome o = evaluate<double>(pmsm_test::defaults<double>(5), paper_run(false), 0.5, 0.6);
  print("defaults, noise-free, 100 kHz", o);
  EXPECT_LT(o.max_after1.stage1(), 1e-5);
  EXPECT_LT(o.max_after2.stage2(), 1e-2);
  // Measured: 1.21e-6 (L, the hold's h^2 error) and 1.67e-4 (tau_L).
  EXPECT_LT(o.max_after1.stage1(), 1.5e-6);
  EXPECT_LT(o.max_after2.stage2(), 2.5e-4);
  EXPECT_EQ(o.skipped, 0);
}

TEST(PmsmPaper, float_defaults_without_noise) {
  const Outcome o = evaluate<float>(pmsm_test::defaults<float>(5), paper_run(false), 0.5, 0.6);
  print("defaults, float, noise-free, 100 kHz", o);
  // Measured: 7.4e-6 (L) and 1.6e-4 (tau_L), within the target's 1e-5 because the finite-time
  // estimator adds its xi increment with TwoSum (a plain float state would stall within
  // eps / (k h) of the target; docs/pmsm.md).
  EXPECT_LT(o.max_after1.stage1(), 9e-6);
  EXPECT_LT(o.max_after2.stage2(), 2.5e-4);
  EXPECT_EQ(o.skipped, 0);
}

// [Ref-Pyrkin2023]: with the paper's settings, stage 2 within 6e-4 from 0.55 s.
TEST(PmsmPaper, paper_settings_without_noise_reach_the_reference_within_6e_4_from_0_55_s) {
  const Outcome o = evaluate<double>(Config<double>::paper(), paper_run(false), 0.5, 0.55);
  print("paper settings, noise-free, 100 kHz", o);
  EXPECT_LT(o.max_after2.stage2(), 6e-4);
  // Instantaneous normal equations amplify the hold's 1e-7 residual by cond(M), which reaches
  // 6e9 near t = 0.87 s: stage 1 peaks at 3.3e-5 there ([Ref-Pyrkin2023]: 4e-6).
  EXPECT_LT(o.max_after1.stage1(), 4e-5);
  EXPECT_NEAR(o.converged1, 0.2, 1e-3);
  EXPECT_NEAR(o.converged2, 0.4, 1e-3);
}

// [Ref-Pyrkin2023]: under the paper's noise its settings follow the noise (j off by 20 % to 800 %).
TEST(PmsmPaper, paper_settings_with_noise_follow_the_noise) {
  const Outcome o = evaluate<double>(Config<double>::paper(), paper_run(true), 0.5, 0.6);
  print("paper settings, paper noise, 100 kHz", o);
  EXPECT_GT(o.max_after2.e[3], 2.0);      // j: measured 23 (2300 %)
  EXPECT_GT(o.final.e[3], 2.0);           // measured 8.1 at 1 s
  EXPECT_GT(o.max_after1.stage1(), 0.5);  // stage 1 swings too: measured 3.3
}

// The goal under the paper's noise (the 0.99 voltage scale alone costs 1 %).
TEST(PmsmPaper, defaults_with_noise_meet_the_goal_at_1_s) {
  const Outcome o = evaluate<double>(pmsm_test::defaults<double>(5), paper_run(true), 0.5, 0.6);
  print("defaults, paper noise, 100 kHz", o);
  EXPECT_LT(o.final.stage1(), 0.015);
  EXPECT_LT(o.final.stage2(), 0.10);
  // Measured: lambda_m -1.10 %, j -4.55 %.
  EXPECT_LT(o.final.stage1(), 0.012);
  EXPECT_LT(o.final.stage2(), 0.05);
  const Outcome f = evaluate<float>(pmsm_test::defaults<float>(5), paper_run(true), 0.5, 0.6);
  print("defaults, float, paper noise, 100 kHz", f);
  EXPECT_LT(f.final.stage1(), 0.012);
  EXPECT_LT(f.final.stage2(), 0.05);
}

// A voltage reported 1 % low scales the whole stage-1 regression, Psi_1 -> 0.99 Psi_1: every
// electrical estimate is 0.99 of the one from the true voltage, and the mechanical ones follow
// lambda_m-hat (stage 2 itself sees the same currents and angle).
TEST(PmsmPaper, a_voltage_scale_error_scales_every_estimate_by_it) {
  auto cfg = pmsm_test::paper_drive(false);
  cfg.noise.voltage_scale = 0.99;
  const pmsm_test::Run scaled = pmsm_test::record(cfg, 0.6, 0.1);
  const pmsm_test::Run& clean = paper_run(false);
  Estimator<double> a(pmsm_test::defaults<double>(5)), b(pmsm_test::defaults<double>(5));
  double worst = 0;
  for (std::size_t k = 0; k < scaled.rows.size(); ++k) {
    ASSERT_EQ(scaled.rows[k].i_alpha, clean.rows[k].i_alpha);
    const auto& ea = a.update(pmsm_test::sample<double>(scaled.rows[k]));
    const auto& eb = b.update(pmsm_test::sample<double>(clean.rows[k]));
    if (scaled.rows[k].t < 0.4) continue;
    const double r[6] = {ea.R / eb.R, ea.L / eb.L, ea.lambda_m / eb.lambda_m,
                         ea.j / eb.j, ea.f / eb.f, ea.tau_L / eb.tau_L};
    for (double v : r) worst = std::max(worst, std::abs(v - 0.99));
  }
  std::printf("voltage scale 0.99: estimates / those of the true voltage - 0.99: at most %.1e\n",
              worst);
  EXPECT_LT(worst, 1e-9);
}

// The current held piecewise constant lags it by half a step: L is biased by about R h / (2 L)
// (1.1e-3 at 100 kHz; measured 7.7e-4), first order in h; held first-order the error is O(h^2).
// ([Ref-Pyrkin2023] quotes 0.7 % at 100 kHz; this drive gives 0.78 % at 10 kHz.)
TEST(PmsmPaper, zero_order_hold_on_the_current_biases_the_inductance_in_proportion_to_h) {
  auto zoh = pmsm_test::defaults<double>(5);
  zoh.stage1.current_hold = Hold::zero_order;
  const auto foh = pmsm_test::defaults<double>(5);
  const double z100 = evaluate<double>(zoh, paper_run(false), 0.5, 0.6).final_signed.e[1];
  const double z20 = evaluate<double>(zoh, paper_run(false, 20e3), 0.5, 0.6).final_signed.e[1];
  const double f100 = evaluate<double>(foh, paper_run(false), 0.5, 0.6).final_signed.e[1];
  const double f20 = evaluate<double>(foh, paper_run(false, 20e3), 0.5, 0.6).final_signed.e[1];
  std::printf("L at 1 s: zero-order hold %.2e (100 kHz), %.2e (20 kHz); first-order %.2e, %.2e\n",
              z100, z20, f100, f20);
  EXPECT_NEAR(z100, 7.7e-4, 0.5e-4);
  EXPECT_NEAR(z20 / z100, 5.0, 0.25);  // first order in h
  EXPECT_NEAR(f20 / f100, 25.0, 2.5);  // second order in h
  EXPECT_LT(std::abs(f100), 1.5e-6);
}

// [Ref-Pyrkin2023]: the stacked stage-1 regression holds to a relative residual of 1e-7 with the
// current and C(theta) held first-order, 1.6e-4 held piecewise constant.
TEST(PmsmPaper, stage1_regression_residual_with_both_holds) {
  const auto residual = [](Hold hold) {
    auto cfg = pmsm_test::defaults<double>(5);
    cfg.stage1.current_hold = hold;
    cfg.stage1.angle_hold = hold;
    Estimator<double> est(cfg);
    const Eigen::Vector3d eta(8.875, 0.04003, 0.2086);
    double worst = 0;
    for (const auto& r : paper_run(false).rows) {
      const auto& e = est.update(pmsm_test::sample<double>(r));
      if (r.t < 0.4) continue;
      (void)e;
      const auto& s1 = est.stage1();
      worst = std::max(worst, (s1.psi() - s1.phi() * eta).norm() / s1.psi().norm());
    }
    return worst;
  };
  const double foh = residual(Hold::first_order), zoh = residual(Hold::zero_order);
  std::printf("stage-1 regression residual after 0.4 s: first-order %.2e, zero-order %.2e\n", foh,
              zoh);
  EXPECT_LT(foh, 2e-7);              // measured 1.76e-7 (ref.: 1e-7)
  EXPECT_NEAR(zoh, 2.7e-4, 0.3e-4);  // measured 2.70e-4 (ref.: 1.6e-4)
}

// The paper's torque (eq. 13, lambda-hat in it) and the torque per unit flux give the same
// mechanical estimates once stage 1 has converged and the torque filters have settled.
TEST(PmsmPaper, both_stage2_torque_signals_estimate_the_mechanics) {
  auto cfg = pmsm_test::defaults<double>(5);
  cfg.stage2_torque = Stage2Torque::estimated_flux;
  const Outcome o = evaluate<double>(cfg, paper_run(false), 0.5, 0.7);
  print("defaults, estimated-flux torque", o);
  EXPECT_LT(o.max_after2.stage2(), 3.5e-4);  // measured 2.7e-4 (j)
  // Its automatic start counts the settling time from stage 1's convergence (0.300 s).
  EXPECT_GT(o.converged2, 0.3 + 0.3);
}

// Stage 2 of the PMSM model is the mechanical model given n_p i^T J C(theta), scaled by
// lambda_m-hat: the same code, so the same numbers bit for bit.
TEST(PmsmPaper, stage2_is_the_mechanical_model_fed_with_the_torque_per_unit_flux) {
  const auto cfg = pmsm_test::defaults<double>(5);
  Estimator<double> est(cfg);
  dremlib::mechanical::Estimator<double> mech(cfg.stage2);
  int checked = 0;
  for (const auto& r : paper_run(false).rows) {
    const auto& e = est.update(pmsm_test::sample<double>(r));
    const double th = 5 * r.theta;
    const double q = 5 * (-r.i_alpha * std::sin(th) + r.i_beta * std::cos(th));
    const auto& m = mech.update({r.t, r.theta, q});
    if (r.t > 0.31 && ++checked % 1000 == 0) {
      ASSERT_EQ(e.j, m.j * e.lambda_m);
      ASSERT_EQ(e.f, m.f * e.lambda_m);
      ASSERT_EQ(e.tau_L, m.tau_L * e.lambda_m);
    }
  }
  EXPECT_GT(checked, 60000);
}

// An encoder angle wrapped to [0, 2 pi) gives what the continuous angle gives.
TEST(PmsmPaper, a_wrapped_angle_gives_the_estimates_of_the_continuous_one) {
  auto cfg = pmsm_test::paper_drive(true);
  cfg.wrap_angle = true;
  const pmsm_test::Run wrapped = pmsm_test::record(cfg, 0.5, 0.1);
  const pmsm_test::Run& plain = paper_run(true);
  Estimator<double> a(pmsm_test::defaults<double>(5)), b(pmsm_test::defaults<double>(5));
  double worst = 0;
  for (std::size_t k = 0; k < wrapped.rows.size(); ++k) {
    ASSERT_GE(wrapped.rows[k].theta, 0.0);
    ASSERT_LT(wrapped.rows[k].theta, 2 * std::numbers::pi);
    const auto& ea = a.update(pmsm_test::sample<double>(wrapped.rows[k]));
    const auto& eb = b.update(pmsm_test::sample<double>(plain.rows[k]));
    if (wrapped.rows[k].t > 0.35) {
      const double v[6][2] = {{ea.R, eb.R}, {ea.L, eb.L}, {ea.lambda_m, eb.lambda_m},
                              {ea.j, eb.j}, {ea.f, eb.f}, {ea.tau_L, eb.tau_L}};
      for (const auto& p : v) worst = std::max(worst, std::abs(p[0] / p[1] - 1));
    }
  }
  std::printf("wrapped vs continuous angle: largest relative difference %.1e\n", worst);
  EXPECT_LT(worst, 1e-12);  // measured 9e-15
}

}  // namespace

// Clarke/Park transforms, the digital FOC step by step, and the bandwidth tuning rule.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "drem/sim/clarke_park.hpp"
#include "drem/sim/foc.hpp"
#include "drem/sim/foc_tuning.hpp"
#include "drem/sim/pmsm_plant.hpp"
#include "second_motor.hpp"

namespace dremlib::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(SimClarkePark, balanced_three_phase_set_maps_to_a_vector_of_the_same_amplitude) {
  const double I = 1.7;
  for (double th = 0.0; th < 2.0 * kPi; th += 0.1) {
    const Abc abc{I * std::cos(th), I * std::cos(th - 2.0 * kPi / 3.0),
                  I * std::cos(th + 2.0 * kPi / 3.0)};
    const AlphaBeta ab = clarke(abc);
    EXPECT_NEAR(ab.alpha, I * std::cos(th), 1e-14);
    EXPECT_NEAR(ab.beta, I * std::sin(th), 1e-14);
    const Abc back = inverse_clarke(ab);
    EXPECT_NEAR(back.a, abc.a, 1e-14);
    EXPECT_NEAR(back.b, abc.b, 1e-14);
    EXPECT_NEAR(back.c, abc.c, 1e-14);
    // In the frame turning with the vector it is constant: d = I, q = 0.
    const Dq dq = park(ab, th);
    EXPECT_NEAR(dq.d, I, 1e-14);
    EXPECT_NEAR(dq.q, 0.0, 1e-14);
  }
}

TEST(SimClarkePark, inverse_park_undoes_park) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-5.0, 5.0);
  for (int n = 0; n < 100; ++n) {
    const AlphaBeta x{d(rng), d(rng)};
    const double th = 4.0 * d(rng);
    const AlphaBeta y = inverse_park(park(x, th), th);
    EXPECT_NEAR(y.alpha, x.alpha, 1e-13);
    EXPECT_NEAR(y.beta, x.beta, 1e-13);
  }
}

// The controller's q axis is the plant's torque axis: T_e = n_p lam_m i_q.
TEST(SimClarkePark, q_axis_current_times_torque_constant_is_the_plant_torque) {
  const MotorParams m = MotorParams::paper();
  const PmsmPlant plant(m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int n = 0; n < 100; ++n) {
    const PmsmPlant::State x{d(rng), 0.0, d(rng), d(rng)};
    const Dq i = park({x[2], x[3]}, m.pole_pairs * x[0]);
    EXPECT_NEAR(plant.electromagnetic_torque(x), m.torque_constant() * i.q, 1e-14);
  }
}

// FocController with the rotor at theta = 0 (dq = alpha-beta), zero current and a fixed speed
// error e: each PI is backward Euler, y_k = kp e + ki h e (k + 1).
TEST(SimFoc, each_pi_follows_the_backward_euler_recurrence) {
  FocConfig cfg;
  cfg.speed_reference = [](double) { return 15.0; };
  cfg.d_current_reference = [](double) { return 0.25; };
  const double h = 1e-4;
  FocController foc(cfg, MotorParams::paper(), h);
  const double e_w = 15.0 - 10.0;
  for (int k = 0; k < 20; ++k) {
    const FocOutput out = foc.update({k * h, 0.0, 10.0, 0.0, 0.0});
    const double iq_ref = cfg.speed.kp * e_w + cfg.speed.ki * h * e_w * (k + 1);
    ASSERT_NEAR(out.i_q_ref, iq_ref, 1e-14);
    // e_q = i_q* (i = 0); its integral sums the i_q* of steps 0..k.
    double sum_iq = 0.0;
    for (int n = 0; n <= k; ++n) {
      sum_iq += cfg.speed.kp * e_w + cfg.speed.ki * h * e_w * (n + 1);
    }
    const double u_q = cfg.current.kp * iq_ref + cfg.current.ki * h * sum_iq;
    const double u_d = cfg.current.kp * 0.25 + cfg.current.ki * h * 0.25 * (k + 1);
    ASSERT_NEAR(out.u_q, u_q, 1e-12);
    ASSERT_NEAR(out.u_d, u_d, 1e-12);
    ASSERT_NEAR(out.u_alpha, u_d, 1e-12);  // theta_e = 0
    ASSERT_NEAR(out.u_beta, u_q, 1e-12);
    ASSERT_FALSE(out.voltage_limited);
    ASSERT_FALSE(out.current_limited);
  }
  foc.reset();
  const FocOutput again = foc.update({0.0, 0.0, 10.0, 0.0, 0.0});
  EXPECT_NEAR(again.i_q_ref, cfg.speed.kp * e_w + cfg.speed.ki * h * e_w, 1e-14);
}

TEST(SimFoc, park_uses_the_electrical_angle_n_p_theta) {
  const MotorParams m = MotorParams::paper();
  FocController foc(FocConfig{}, m, 1e-5);
  const double theta = 0.123;
  const double th_e = m.pole_pairs * theta;
  // Current of 1 A along the rotor's q axis.
  const FocOutput out = foc.update({0.0, theta, 15.0, -std::sin(th_e), std::cos(th_e)});
  EXPECT_NEAR(out.theta_e, th_e, 1e-15);
  EXPECT_NEAR(out.i_d, 0.0, 1e-15);
  EXPECT_NEAR(out.i_q, 1.0, 1e-15);
  // The dq voltage is turned back by the same angle.
  EXPECT_NEAR(out.u_alpha, std::cos(th_e) * out.u_d - std::sin(th_e) * out.u_q, 1e-14);
  EXPECT_NEAR(out.u_beta, std::sin(th_e) * out.u_d + std::cos(th_e) * out.u_q, 1e-14);
}

TEST(SimFoc, decoupling_adds_the_cross_coupling_and_back_emf_feed_forward) {
  const MotorParams m = MotorParams::paper();
  FocConfig plain;
  FocConfig decoupled;
  decoupled.decoupling = true;
  FocController a(plain, m, 1e-5);
  FocController b(decoupled, m, 1e-5);
  const FocMeasurement meas{0.01, 0.0, 12.0, 0.3, -0.7};  // theta = 0: i_d = 0.3, i_q = -0.7
  const FocOutput ya = a.update(meas);
  const FocOutput yb = b.update(meas);
  const double w_e = m.pole_pairs * meas.omega;
  EXPECT_NEAR(yb.u_d - ya.u_d, -w_e * m.L * -0.7, 1e-12);
  EXPECT_NEAR(yb.u_q - ya.u_q, w_e * (m.L * 0.3 + m.lambda_m), 1e-12);
  EXPECT_EQ(ya.i_q_ref, yb.i_q_ref);
}

TEST(SimFoc, voltage_limit_caps_the_dq_voltage_magnitude_keeping_its_direction) {
  FocConfig cfg;
  cfg.voltage_limit = 5.0;
  cfg.speed_reference = [](double) { return 1000.0; };
  const MotorParams m = MotorParams::paper();
  FocController limited(cfg, m, 1e-4);
  cfg.voltage_limit = std::numeric_limits<double>::infinity();
  FocController free(cfg, m, 1e-4);
  const FocMeasurement meas{0.0, 0.2, 0.0, 0.0, 0.0};
  const FocOutput y = limited.update(meas);
  const FocOutput z = free.update(meas);
  ASSERT_GT(std::hypot(z.u_d, z.u_q), 5.0);
  EXPECT_TRUE(y.voltage_limited);
  EXPECT_NEAR(std::hypot(y.u_d, y.u_q), 5.0, 1e-12);
  EXPECT_NEAR(std::hypot(y.u_alpha, y.u_beta), 5.0, 1e-12);
  EXPECT_NEAR(std::atan2(y.u_q, y.u_d), std::atan2(z.u_q, z.u_d), 1e-12);
}

// Saturate the speed loop's i_q* limit for 1000 steps with a positive error, then reverse the
// error. Clamping has frozen the integrator, so i_q* leaves the limit at once; without anti-windup
// the wound-up integrator holds it at the limit for many steps; back-calculation lies between.
TEST(SimFoc, anti_windup_releases_the_limit_as_soon_as_the_error_reverses) {
  const auto steps_to_leave_limit = [](AntiWindup aw) {
    FocConfig cfg;
    cfg.current_limit = 1.0;
    cfg.anti_windup = aw;
    double ref = 30.0;
    cfg.speed_reference = [&ref](double) { return ref; };
    const double h = 1e-4;
    FocController foc(cfg, MotorParams::paper(), h);
    for (int k = 0; k < 1000; ++k) {
      const FocOutput y = foc.update({k * h, 0.0, 0.0, 0.0, 0.0});
      EXPECT_NEAR(y.i_q_ref, 1.0, 1e-15);
      EXPECT_TRUE(y.current_limited);
    }
    ref = -1.0;  // error -1 rad/s: the unlimited PI output should drop below the limit
    int n = 0;
    while (foc.update({0.1 + n * h, 0.0, 0.0, 0.0, 0.0}).current_limited && n < 100000) ++n;
    return n;
  };
  const int clamping = steps_to_leave_limit(AntiWindup::kClamping);
  const int back = steps_to_leave_limit(AntiWindup::kBackCalculation);
  const int none = steps_to_leave_limit(AntiWindup::kNone);
  EXPECT_EQ(clamping, 0);
  EXPECT_GT(none, 1000);
  EXPECT_LT(back, none / 10);
}

TEST(SimFoc, paper_defaults_are_valid_and_validate_names_each_bad_setting) {
  const FocConfig p = FocConfig::paper();
  EXPECT_TRUE(p.validate().empty());
  EXPECT_EQ(p.speed.kp, 0.0528);
  EXPECT_EQ(p.speed.ki, 23.6871);
  EXPECT_EQ(p.current.kp, 0.1601);
  EXPECT_EQ(p.current.ki, 35.5);
  EXPECT_EQ(p.speed_reference(0.7), 15.0);
  EXPECT_DOUBLE_EQ(p.d_current_reference(0.01), 0.5 * std::sin(0.5));
  EXPECT_FALSE(p.decoupling);
  EXPECT_TRUE(std::isinf(p.voltage_limit));
  FocConfig bad;
  bad.speed = {-1.0, 2.0};
  bad.current = {0.0, 0.0};
  bad.speed_reference = nullptr;
  bad.voltage_limit = 0.0;
  EXPECT_EQ(bad.validate().size(), 4u);
}

// The rule kp = L w_c, ki = R w_c recovers the paper's current gains with w_c = 4 rad/s.
TEST(SimFocTuning, current_rule_places_the_pi_zero_on_the_electrical_pole) {
  const MotorParams m = MotorParams::paper();
  const PiGains g = current_gains_for_bandwidth(m, 4.0);
  EXPECT_NEAR(g.kp, 0.1601, 2e-4);
  EXPECT_NEAR(g.ki, 35.5, 1e-12);
  EXPECT_NEAR(g.ki / g.kp, m.R / m.L, 1e-9);
}

// The speed rule puts the loop's crossover at w_s: |K_t C(i w_s) / (j i w_s + f)| ~ 1, with the
// phase margin close to atan(zero_ratio), for a motor with slow (second) and fast (paper) f / j.
TEST(SimFocTuning, speed_rule_gives_unit_loop_gain_at_the_requested_bandwidth) {
  for (const MotorParams& m : {test::second_motor(), MotorParams::paper()}) {
    const double w_s = 300.0;
    const PiGains g = speed_gains_for_bandwidth(m, w_s);
    const std::complex<double> s(0.0, w_s);
    const std::complex<double> loop = m.torque_constant() * (g.kp + g.ki / s) / (m.j * s + m.f);
    EXPECT_NEAR(std::abs(loop), 1.0, 0.04);
    const double margin = kPi + std::arg(loop);
    EXPECT_GT(margin, 60.0 * kPi / 180.0);
  }
  const FocGains r = gains_for_control_rate(test::second_motor(), 20e3);
  const double w_c = 2.0 * kPi * 20e3 / 30.0;
  EXPECT_NEAR(r.current.kp, 3.5e-3 * w_c, 1e-12);
  EXPECT_NEAR(r.current.ki, 1.2 * w_c, 1e-9);
  EXPECT_NEAR(r.speed.kp, speed_gains_for_bandwidth(test::second_motor(), w_c / 10.0).kp, 1e-15);
}

}  // namespace
}  // namespace dremlib::sim

// The [Korotina2020] estimator: the paper's example, the cases it does not have, float, noise,
// bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "chirp_cases.hpp"

namespace {

using chirp_test::Record;
using dremlib::SampleStatus;
using dremlib::chirp::Clock;
using dremlib::chirp::Config;
using dremlib::chirp::Estimator;

TEST(ChirpEstimator, paper_example_at_10khz_keeps_A_and_omega0_within_1e_7_over_4_to_8_s) {
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  const auto m = chirp_test::max_errors(est, r, 4.0, 8.0);
  std::printf("[ measured ] paper example over [4, 8] s: A %.2e  omega0 %.2e  phi %.2e rad\n", m.A,
              m.omega0, m.phi);
  EXPECT_TRUE(m.all_finite);
  EXPECT_EQ(m.counted, 40001);
  EXPECT_LT(m.A, 1e-7);  // the target (docs/chirp.md)
  EXPECT_LT(m.omega0, 1e-7);
  EXPECT_LT(m.A, 2e-11);       // measured 3.7e-12
  EXPECT_LT(m.omega0, 1e-13);  // measured 1.0e-14
  EXPECT_LT(m.phi, 5e-11);     // measured 7.1e-12
}

TEST(ChirpEstimator, paper_example_theta_errors_never_grow_until_below_1e_6) {
  // The paper's claim for DREM + gradient (eq. 15): every |th_i - theta_i| is monotone.
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  Eigen::Vector3d last = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d done_at = Eigen::Vector3d::Zero();
  int violations = 0;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if ((done_at.array() > 0).all()) return;
    ASSERT_EQ(e.anchor, 1.0) << "the anchor must stay at t0 until the errors are below 1e-6";
    const Eigen::Vector3d err = chirp_test::errors(e, r.signal).theta;
    for (int i = 0; i < 3; ++i) {
      if (done_at(i) > 0) continue;
      if (err(i) > last(i) + 1e-12) ++violations;
      if (err(i) < 1e-6) done_at(i) = t;
      last(i) = err(i);
    }
  });
  std::printf("[ measured ] |theta_i error| < 1e-6 from t = %.4f, %.4f, %.4f s\n", done_at(0),
              done_at(1), done_at(2));
  EXPECT_EQ(violations, 0);
  EXPECT_TRUE((done_at.array() > 0).all());
  EXPECT_LT(done_at.maxCoeff(), 4.0);
}

TEST(ChirpEstimator, paper_example_delta_grows_as_the_reference_says) {
  // [Ref-Korotina2020] (continuous): det(Psi) 1.8e-4 at t = 1.5 s and 1.7e2 at t = 6 s.
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  double d15 = 0, d6 = 0;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if (std::abs(t - 1.5) < 1e-9) d15 = e.delta;
    if (std::abs(t - 6.0) < 1e-9) d6 = e.delta;
  });
  std::printf("[ measured ] Delta(1.5) = %.3e, Delta(6) = %.3e\n", d15, d6);
  EXPECT_NEAR(d15, 1.8e-4, 0.05e-4);  // 1.771e-4
  EXPECT_NEAR(d6, 1.7e2, 0.05e2);     // 1.669e2
}

TEST(ChirpEstimator, non_integer_n_with_phase_at_2khz_within_1e_7_over_4_to_12_s) {
  const Record r = chirp_test::non_integer_case();
  auto cfg = Config<double>::paper();  // the paper's settings apart from n
  cfg.n = 2.5;
  Estimator<double> est(cfg);
  const auto m = chirp_test::max_errors(est, r, 4.0, 12.0);
  std::printf("[ measured ] n = 2.5, phi = 1 over [4, 12] s: A %.2e  omega0 %.2e  phi %.2e rad\n",
              m.A, m.omega0, m.phi);
  EXPECT_LT(m.A, 1e-7);  // the targets (docs/chirp.md)
  EXPECT_LT(m.omega0, 1e-7);
  EXPECT_LT(m.phi, 1e-7);
  EXPECT_LT(m.A, 1e-11);       // measured 1.7e-12
  EXPECT_LT(m.omega0, 2e-12);  // measured 3.4e-13
  EXPECT_LT(m.phi, 1e-9);      // measured 2.0e-10
}

TEST(ChirpEstimator, trapezoid_quadrature_lets_the_error_in_A_grow_to_1e_4_by_11_s) {
  // A trapezoid-rule reference implementation drifts from 5e-6 at 4 s to 1.3e-4 at 11 s (n = 2.5,
  // 2 kHz). The same drift here with nodes = 2 and the paper's coordinates: the error is the
  // quadrature's, (omega h)^2, not the estimator's.
  const Record r = chirp_test::non_integer_case();
  auto cfg = Config<double>::paper();
  cfg.n = 2.5;
  cfg.nodes = 2;
  cfg.decorrelate = false;
  cfg.reanchor = 0;
  Estimator<double> est(cfg);
  double at4 = 0, at11 = 0;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if (std::abs(t - 4.0) < 1e-9) at4 = chirp_test::errors(e, r.signal).A;
    if (std::abs(t - 11.0) < 1e-9) at11 = chirp_test::errors(e, r.signal).A;
  });
  std::printf("[ measured ] trapezoid: relative error of A %.2e at 4 s, %.2e at 11 s\n", at4, at11);
  EXPECT_GT(at4, 2e-6);
  EXPECT_LT(at4, 1e-5);  // measured 6.3e-6
  EXPECT_GT(at11, 5e-5);
  EXPECT_LT(at11, 3e-4);  // measured 1.0e-4
}

TEST(ChirpEstimator, float_arithmetic_with_double_time_reproduces_the_paper_example_within_1e_3) {
  const Record r = chirp_test::paper_example();
  Estimator<float, double> est(chirp_test::config_for<float>(r));
  const auto m = chirp_test::max_errors(est, r, 4.0, 8.0);
  std::printf("[ measured ] float, double time, over [4, 8] s: A %.2e  omega0 %.2e  phi %.2e\n",
              m.A, m.omega0, m.phi);
  EXPECT_TRUE(m.all_finite);
  EXPECT_LT(m.A, 1e-3);
  EXPECT_LT(m.omega0, 1e-3);
  EXPECT_LT(m.A, 3e-4);       // measured 7.5e-5
  EXPECT_LT(m.omega0, 3e-6);  // measured 3.0e-7
}

TEST(ChirpEstimator, float_time_stamps_alone_cost_more_than_1e_3_in_A_by_8_s) {
  // A float t near 8 s has an ulp of 9.5e-7, 1 % of the 10 kHz step: the samples are taken at
  // times the estimator does not know. Even in double arithmetic this costs several 1e-3 in A by
  // t = 8 s (omega0 stays near 1e-5), which is why Estimator<float, double> exists.
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  chirp_test::MaxErrors m;
  dremlib::sim::PowerLawChirp sig = r.signal;
  for (long k = 0; k < r.samples(); ++k) {
    const long double t = r.time(k);
    const auto& e = est.update({double(float(t)), double(float(sig.value(t)))});
    if (t >= 4) m.take(chirp_test::errors(e, sig));
  }
  std::printf("[ measured ] double arithmetic, float-rounded t and y: A %.2e  omega0 %.2e\n", m.A,
              m.omega0);
  EXPECT_GT(m.A, 1e-3);  // measured 7.4e-3
  EXPECT_LT(m.A, 2e-2);
  EXPECT_LT(m.omega0, 5e-5);  // measured 9.5e-6
}

TEST(ChirpEstimator, float_throughout_reproduces_the_paper_example_within_1e_3_to_6_5_s_only) {
  Record r = chirp_test::paper_example();
  Estimator<float, float> early_est(chirp_test::config_for<float>(r)), late_est(early_est.config());
  const auto early = chirp_test::max_errors(early_est, r, 4.0, 6.5);
  const auto late = chirp_test::max_errors(late_est, r, 7.5, 8.0);
  std::printf(
      "[ measured ] float, float time: A %.2e omega0 %.2e over [4, 6.5] s, A %.2e over "
      "[7.5, 8] s\n",
      early.A, early.omega0, late.A);
  EXPECT_TRUE(early.all_finite);
  EXPECT_LT(early.A, 1e-3);
  EXPECT_LT(early.omega0, 1e-4);
  EXPECT_GT(late.A, 1e-3);  // the time stamps, not the arithmetic (test above)
}

TEST(ChirpEstimator, reanchoring_and_decorrelation_leave_the_estimates_unchanged) {
  // With equal gains both are exact changes of coordinates with det 1 (estimator.hpp): the
  // estimates agree with the paper's coordinates throughout, up to rounding.
  const Record r = chirp_test::paper_example();
  Config<double> plain = chirp_test::config_for<double>(r);
  plain.decorrelate = false;
  plain.reanchor = 0;
  Config<double> moved = chirp_test::config_for<double>(r);
  moved.reanchor = 0.25;
  Estimator<double> a(plain), b(moved);
  double worst_A = 0, worst_w = 0, worst_delta = 0;
  std::size_t reanchors = 0, decorrelations = 0;
  dremlib::sim::PowerLawChirp sig = r.signal;
  for (long k = 0; k < 50001; ++k) {  // t in [1, 6]
    const long double t = r.time(k);
    const auto& ea = a.update({double(t), sig.value(t)});
    const auto& eb = b.update({double(t), sig.value(t)});
    worst_A = std::max(worst_A, std::abs(ea.A - eb.A));
    worst_w = std::max(worst_w, std::abs(ea.omega0 - eb.omega0));
    if (ea.delta != 0) worst_delta = std::max(worst_delta, std::abs(eb.delta / ea.delta - 1));
    reanchors = eb.reanchors;
    decorrelations = eb.decorrelations;
  }
  std::printf("[ measured ] %zu re-anchorings, %zu decorrelations: |dA| %.1e |dw0| %.1e\n",
              reanchors, decorrelations, worst_A, worst_w);
  EXPECT_GT(reanchors, 5u);
  EXPECT_GT(decorrelations, 5u);
  EXPECT_LT(worst_A, 1e-9);  // measured 4.3e-11 (the paper's own error is 3e-10 over [4, 8])
  EXPECT_LT(worst_w, 1e-9);  // measured 4.0e-11
  EXPECT_LT(worst_delta, 1e-6);
}

TEST(ChirpEstimator, w_is_the_exponential_of_minus_gamma_times_the_integral_of_delta_squared) {
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  double integral = 0, prev_t = 1.0;
  double worst = 0;
  bool settled_matches = true;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    integral += e.delta * e.delta * (t - prev_t);
    prev_t = t;
    const double want = std::exp(-3.5 * integral);
    if (want > 1e-300) worst = std::max(worst, std::abs(e.w - want) / want);
    settled_matches = settled_matches && (e.settled == (e.w <= 1e-8));
  });
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(settled_matches);
}

TEST(ChirpEstimator, white_noise_of_1_percent_and_the_tau_clock_that_lowers_its_error) {
  // 1 % noise on the paper's example: the regressor m3 is a double integral of the data, so the
  // noise it carries grows with the memory measured in tau (tau'/a = 600 at t = 10 s). Running
  // the extension and the gradient on the clock tau with a short memory bounds it.
  Record r = chirp_test::paper_example();
  r.noise = 0.01;
  r.t_end = 10.0;
  Config<double> paper = chirp_test::config_for<double>(r);
  Config<double> tau = paper;
  tau.clock = Clock::tau;
  tau.a = 0.3;
  tau.gamma.setConstant(0.1);
  Estimator<double> a(paper), b(tau);
  const auto ma = chirp_test::max_errors(a, r, 9.5, 10.0);
  const auto mb = chirp_test::max_errors(b, r, 9.5, 10.0);
  std::printf("[ measured ] 1 %% noise over [9.5, 10] s, paper settings: A %.2e omega0 %.2e\n",
              ma.A, ma.omega0);
  std::printf(
      "[ measured ] 1 %% noise over [9.5, 10] s, clock tau a 0.3 gamma 0.1: A %.2e "
      "omega0 %.2e\n",
      mb.A, mb.omega0);
  EXPECT_GT(ma.omega0, 0.1);   // measured 0.90
  EXPECT_LT(mb.omega0, 1e-2);  // measured 3.6e-3
  EXPECT_LT(mb.A, ma.A / 4);   // measured 0.10 against 0.88
}

TEST(ChirpEstimator, projection_keeps_A_finite_from_a_zero_frequency_prior) {
  const Record r = chirp_test::paper_example();
  Config<double> cfg = chirp_test::config_for<double>(r);
  cfg.prior = Eigen::Vector3d(0, 0, 0);
  EXPECT_FALSE(cfg.validate().ok());  // no projection: th3 = 0 is refused
  cfg.omega_min = 0.5;
  ASSERT_TRUE(cfg.validate().ok());
  Estimator<double> est(cfg);
  EXPECT_TRUE(std::isfinite(est.estimate().A));
  const auto m = chirp_test::max_errors(est, r, 4.5, 8.0);
  EXPECT_TRUE(m.all_finite);
  EXPECT_LT(m.A, 1e-7);
}

// ---- bad input -------------------------------------------------------------------------------

TEST(ChirpConfig, validate_names_every_bad_key) {
  auto has = [](const dremlib::Problems& p, const char* key) {
    for (const auto& q : p)
      if (std::string(q.key) == key) return true;
    return false;
  };
  EXPECT_TRUE(Config<double>{}.validate().ok());
  EXPECT_TRUE(Config<float>{}.validate().ok());
  Config<double> c;
  c.n = 1.0;
  EXPECT_TRUE(has(c.validate(), "n"));
  c.n = 0.5;
  EXPECT_TRUE(has(c.validate(), "n"));
  c.n = std::nan("");
  EXPECT_TRUE(has(c.validate(), "n"));
  c = Config<double>{};
  c.t0 = 0;
  EXPECT_TRUE(has(c.validate(), "t0"));
  c.t0 = -1;
  EXPECT_TRUE(has(c.validate(), "t0"));
  c = Config<double>{};
  c.a = 0;
  EXPECT_TRUE(has(c.validate(), "a"));
  c = Config<double>{};
  c.gamma(1) = -1;
  EXPECT_TRUE(has(c.validate(), "gamma"));
  c = Config<double>{};
  c.gamma(1) = 2;  // positive but unequal: fine only without decorrelation
  EXPECT_TRUE(has(c.validate(), "decorrelate"));
  c.decorrelate = false;
  EXPECT_TRUE(c.validate().ok());
  c = Config<double>{};
  c.nodes = 1;
  EXPECT_TRUE(has(c.validate(), "nodes"));
  c.nodes = 9;
  EXPECT_TRUE(has(c.validate(), "nodes"));
  c = Config<double>{};
  c.reanchor = -1;
  EXPECT_TRUE(has(c.validate(), "reanchor"));
  c = Config<double>{};
  c.settle_w = 1;
  EXPECT_TRUE(has(c.validate(), "settle_w"));
  c = Config<double>{};
  c.omega_min = -1;
  EXPECT_TRUE(has(c.validate(), "omega_min"));
}

TEST(ChirpEstimator, invalid_configuration_refuses_every_sample) {
  Config<double> c;
  c.n = 1.0;
  Estimator<double> est(c);
  EXPECT_FALSE(est.valid());
  EXPECT_EQ(est.update({1.0, 0.5}).status, SampleStatus::invalid_config);
  EXPECT_EQ(est.estimate().samples, 0u);
}

template <typename S>
void bad_samples_are_rejected_and_change_nothing() {
  const dremlib::sim::PowerLawChirp sig{};
  Config<S> cfg;
  Estimator<S, S> est(cfg), clean(cfg);
  EXPECT_EQ(est.update({S(0.5), S(0)}).status, SampleStatus::rejected_before_t0);
  EXPECT_EQ(est.estimate().samples, 0u);
  for (int k = 0; k < 30000; ++k) {
    const double t = 1.0 + k * 1e-4;
    const S y = S(sig.value(t));
    if (k == 1000) {
      EXPECT_EQ(est.update({S(t - 2e-4), y}).status, SampleStatus::rejected_time);
      EXPECT_EQ(est.update({est.estimate().t, y}).status, SampleStatus::rejected_time);
      EXPECT_EQ(est.update({S(t), std::numeric_limits<S>::quiet_NaN()}).status,
                SampleStatus::rejected_non_finite);
      EXPECT_EQ(est.update({std::numeric_limits<S>::infinity(), y}).status,
                SampleStatus::rejected_non_finite);
      EXPECT_EQ(est.update({S(0.9), y}).status, SampleStatus::rejected_before_t0);
    }
    const auto& e = est.update({S(t), y});
    const auto& f = clean.update({S(t), y});
    ASSERT_EQ(e.status, k == 0 ? SampleStatus::first : SampleStatus::accepted);
    ASSERT_EQ(e.A, f.A) << "at t = " << t;
    ASSERT_EQ(e.theta, f.theta);
  }
  EXPECT_EQ(est.estimate().samples, clean.estimate().samples);
}

TEST(ChirpEstimator, bad_samples_are_rejected_and_change_nothing_double) {
  bad_samples_are_rejected_and_change_nothing<double>();
}
TEST(ChirpEstimator, bad_samples_are_rejected_and_change_nothing_float) {
  bad_samples_are_rejected_and_change_nothing<float>();
}

TEST(ChirpEstimator, reset_gives_back_the_fresh_estimator) {
  const dremlib::sim::PowerLawChirp sig{};
  Estimator<double> est{Config<double>{}}, fresh{Config<double>{}};
  for (int k = 0; k < 50000; ++k) est.update({1.0 + k * 1e-4, sig.value(1.0 + k * 1e-4)});
  est.reset();
  EXPECT_EQ(est.estimate().samples, 0u);
  for (int k = 0; k < 30000; ++k) {
    const double t = 1.0 + k * 1e-4;
    ASSERT_EQ(est.update({t, sig.value(t)}).A, fresh.update({t, sig.value(t)}).A);
  }
}

TEST(ChirpEstimator, first_sample_after_t0_becomes_the_anchor) {
  // Data starting at 1.5 s with t0 = 1: theta is x(1.5 s), and A, omega0, phi are still right.
  Record r = chirp_test::paper_example();
  r.t0 = 1.5;
  Estimator<double> est{Config<double>{}};
  double first_anchor = 0;
  chirp_test::MaxErrors m;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if (e.samples == 1) first_anchor = e.anchor;
    if (t >= 4.5) m.take(chirp_test::errors(e, r.signal));
  });
  EXPECT_EQ(first_anchor, 1.5);
  EXPECT_LT(m.A, 1e-9);
  EXPECT_LT(m.omega0, 1e-9);
  EXPECT_LT(m.phi, 1e-8);
}

}  // namespace

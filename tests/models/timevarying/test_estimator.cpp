// The timevarying estimator on simulated plants: the paper's Nomoto figures ([Ref-Dang2021]),
// second order in h, the default settings on cases the paper does not have, float, noise, holds.
// Every truth is the closed-form a(t), b(t) of a plant integrated by Boost.Odeint (cases.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "cases.hpp"
#include "drem/baselines/kalman.hpp"
#include "sanitized.hpp"

namespace {

namespace tv = dremlib::timevarying;
using dremlib::test::Case;
using dremlib::test::Errors;
using dremlib::test::run_estimator;

/// Settings as they are when every [estimator] key is left out.
using dremlib::test::with_defaults;

// The sanitizer build (clang, ASan + UBSan, -O1) runs the error bars on the first record only
// (the paper's example at 1 kHz; 211 s for all six) and the refinement's comparison on 5 seeds: the
// same code paths at a fraction of the samples; the full sets are the release build's.
using dremlib::test::kSanitized;

TEST(TimeVaryingNomoto, paper_settings_reach_the_reference_at_1_khz) {
  // [Ref-Dang2021] (1 kHz, first-order hold, exact steps): max error 2.5e-6; target: at most 1e-5.
  const auto c = dremlib::test::nomoto(1000.0);
  double w2 = 0, w5 = 0, w10 = 0, d2 = 0, d3 = 0;
  const Errors e =
      run_estimator(c, dremlib::test::simulate(c), 3.0, 10.0, [&](const auto& s, const auto& out) {
        const long ms = std::lround(s.t * 1000);
        if (ms == 2000) w2 = out.w, d2 = out.delta;
        if (ms == 3000) d3 = out.delta;
        if (ms == 5000) w5 = out.w;
        if (ms == 10000) w10 = out.w;
      });
  // Measured: a 2.54e-6, b 7.3e-7, a' 2.8e-7, b' 7.7e-8.
  EXPECT_LT(e.a, 3e-6);
  EXPECT_LT(e.b, 1e-6);
  EXPECT_LT(e.a_d1, 4e-7);
  EXPECT_LT(e.b_d1, 1.2e-7);
  // [Ref-Dang2021] (continuous): w = 0.9986 at 2 s and 0.956 from 5 s on; |Delta| = 3.1e-3 at
  // 2 s, 5.5e-3 at 3 s.
  EXPECT_NEAR(w2, 0.9986, 1e-4);
  EXPECT_NEAR(w5, 0.956, 5e-4);
  EXPECT_NEAR(w10, w5, 1e-6);
  EXPECT_NEAR(std::abs(d2), 3.1e-3, 0.05e-3);
  EXPECT_NEAR(std::abs(d3), 5.5e-3, 0.05e-3);
}

TEST(TimeVaryingNomoto, error_falls_as_h_squared_when_h_halves) {
  // First-order holds leave an O(h^2) regression error, and the estimator's steps add none.
  for (const bool paper : {true, false}) {
    auto c1000 = dremlib::test::nomoto(1000.0), c500 = dremlib::test::nomoto(500.0);
    if (!paper) c1000 = with_defaults(c1000), c500 = with_defaults(c500);
    const double e1000 = run_estimator(c1000, 3.0).worst();
    const double e500 = run_estimator(c500, 3.0).worst();
    // Measured: ratio 4.00 (paper) and 4.00 (defaults).
    EXPECT_NEAR(e500 / e1000, 4.0, 0.1) << (paper ? "paper" : "defaults") << " " << e1000;
  }
}

TEST(TimeVaryingNomoto, default_settings_are_exact_on_the_paper_example) {
  const Errors e = run_estimator(with_defaults(dremlib::test::nomoto(1000.0)), 3.0);
  EXPECT_LT(e.worst(), 2e-6);  // measured 1.49e-6
  EXPECT_LT(e.a_d1, 3e-7);     // measured 1.7e-7
}

TEST(TimeVaryingNomoto, any_initial_output_gives_exact_estimates) {
  // z(0) = y(0) makes the regression exact whatever y(0) (the paper leaves it open).
  auto c = dremlib::test::nomoto(1000.0);
  c.run.y0 = 1.0;
  EXPECT_LT(run_estimator(c, 3.0).worst(), 3e-6);
  EXPECT_LT(run_estimator(with_defaults(c), 3.0).worst(), 3e-6);
}

TEST(TimeVaryingDefaults, converge_on_quadratic_a_and_linear_b_with_a_varying_input) {
  // The target: every [estimator] key left out, error at most 1e-3 after t = 5.
  const Errors e = run_estimator(dremlib::test::quadratic_a_linear_b(), 5.0);
  EXPECT_LT(e.worst(), 1e-5);  // measured 6.3e-6 (a), 3.6e-7 (b)
  EXPECT_LT(e.a_d1, 5e-6);     // measured 3.7e-6
}

TEST(TimeVaryingDefaults, converge_on_sinusoidal_a_of_known_frequency_and_constant_b) {
  const Errors e = run_estimator(dremlib::test::sinusoidal_a_constant_b(), 5.0);
  EXPECT_LT(e.worst(), 1e-6);  // measured 3.2e-7
  EXPECT_LT(e.a_d1, 5e-7);     // measured 1.6e-7
}

TEST(TimeVaryingDefaults, converge_on_exponential_a_of_known_rate_and_linear_b) {
  // The paper's Corollary, which it states but does not implement.
  const Errors e = run_estimator(dremlib::test::exponential_a_linear_b(), 5.0);
  EXPECT_LT(e.worst(), 1e-6);  // measured 3.4e-7
}

TEST(TimeVaryingDefaults, instantaneous_mixing_with_more_rows_than_unknowns_is_exact_too) {
  // Extension none with 7 constants for 5 unknowns: normal equations at every sample.
  auto c = with_defaults(dremlib::test::nomoto(1000.0));
  c.model.estimator.extension = tv::Extension::none;
  c.model.estimator.refine = tv::Refine::none;  // no accumulated least squares to refine to
  c.model.estimator.set_lambdas({1, 2, 3, 4, 5, 6, 7});
  const double worst = run_estimator(c, 3.0).worst();
  std::printf("[ measured ] extension none, 7 rows for 5 unknowns: max error %.2e\n", worst);
  EXPECT_LT(worst, 7e-6);
}

TEST(TimeVaryingPaper, normal_equations_of_the_square_stack_mix_phi_transpose_phi_and_converge) {
  // Extension normal_equations with the paper's square stack: M = Phi^T Phi (Delta = det(Phi)^2)
  // instead of Phi itself, the same unknowns.
  auto c = dremlib::test::nomoto(1000.0);
  c.model.estimator.extension = tv::Extension::normal_equations;
  tv::Estimator<double> est(c.model);
  ASSERT_TRUE(est.valid());
  const auto data = dremlib::test::simulate(c);
  double worst = 0;
  for (const auto& s : data) {
    const auto& e = est.update({s.t, s.y, {s.y * std::abs(s.y), s.u}});
    const auto& phi = est.filters().phi();
    ASSERT_EQ(phi.rows(), phi.cols());
    const Eigen::MatrixXd ptp = phi.transpose() * phi;
    ASSERT_TRUE(est.m().isApprox(ptp, 1e-12) || ptp.norm() == 0) << s.t;
    if (s.t >= 3.0)
      worst = std::max({worst, std::abs(e.value(0) - s.a[0]), std::abs(e.value(1) - s.b[0])});
  }
  std::printf(
      "[ measured ] normal_equations, paper settings otherwise: max error %.2e over [3, 10] s\n",
      worst);
  EXPECT_TRUE(est.estimate().converged);
  EXPECT_LT(worst, 3e-6);  // measured 1.6e-6
}

TEST(TimeVaryingEstimator, status_says_what_became_of_each_sample_and_accepted_is_taken_status) {
  const auto c = with_defaults(dremlib::test::nomoto(1000.0));
  const auto data = dremlib::test::simulate(c);
  auto bad = c.model;
  bad.estimator.gamma = -1;
  tv::Estimator<double> invalid(bad), est(c.model);
  EXPECT_EQ(invalid.update({0.0, 0.0, {}}).status, tv::SampleStatus::invalid_config);
  EXPECT_FALSE(invalid.estimate().accepted);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < 100; ++k) {
    const auto& s = data[k];
    const tv::Sample<double> sample{s.t, s.y, {s.y * std::abs(s.y), s.u}};
    if (k == 50) {
      const auto& e = est.update({s.t, nan, sample.f});
      EXPECT_EQ(e.status, tv::SampleStatus::rejected_non_finite);
      EXPECT_FALSE(e.accepted);
      EXPECT_EQ(est.update({data[k - 1].t, s.y, sample.f}).status, tv::SampleStatus::rejected_time);
      EXPECT_FALSE(est.estimate().accepted);
    }
    const auto& e = est.update(sample);
    EXPECT_EQ(e.status, k == 0 ? tv::SampleStatus::first : tv::SampleStatus::accepted) << k;
    EXPECT_EQ(e.accepted, dremlib::taken(e.status));
  }
}

template <typename S>
class TimeVaryingScalar : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TimeVaryingScalar, Scalars);

TYPED_TEST(TimeVaryingScalar, nomoto_and_the_default_cases_within_the_measured_tolerance) {
  // Double reaches the sampling error (2.5e-6 paper, 1.5e-6 defaults); float is limited by its
  // rounding in the mixing of a poorly conditioned stack. Measured in float: paper 2.4e-4,
  // defaults 7.2e-4 on the Nomoto example (the least-squares refinement; the finite-time
  // estimate alone 6.8e-4; float figures here move with any change of rounding); 1.27e-4, 1.06e-4,
  // 1.04e-4 on the three default cases.
  using S = TypeParam;
  const bool is_float = std::is_same_v<S, float>;
  const auto nomoto = dremlib::test::nomoto(1000.0);
  const auto data = dremlib::test::simulate(nomoto);
  EXPECT_LT(run_estimator<S>(nomoto, data, 3.0).worst(), is_float ? 1e-3 : 3e-6);
  EXPECT_LT(run_estimator<S>(with_defaults(nomoto), data, 3.0).worst(), is_float ? 8e-4 : 2e-6);
  EXPECT_LT(run_estimator<S>(dremlib::test::quadratic_a_linear_b(), 5.0).worst(),
            is_float ? 2.5e-4 : 1e-5);
  EXPECT_LT(run_estimator<S>(dremlib::test::sinusoidal_a_constant_b(), 5.0).worst(),
            is_float ? 2e-4 : 1e-6);
  EXPECT_LT(run_estimator<S>(dremlib::test::exponential_a_linear_b(), 5.0).worst(),
            is_float ? 2e-4 : 1e-6);
}

TEST(TimeVaryingNoise, documented_settings_beat_the_paper_under_white_noise) {
  // Noise of std 1e-3 on y, five seeds; the error is max |a_hat - a|, |b_hat - b| over
  // t in [3, 10]. docs/timevarying.md: paper 3.5e-3, defaults 1.1e-3, the best setting found
  // (lambdas 5..25, gamma 0.5) 7.8e-4 (means over 20 seeds).
  double paper = 0, defaults = 0, best = 0;
  const int seeds = 5;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto c = dremlib::test::nomoto(1000.0, 1e-3, static_cast<unsigned>(seed));
    const auto data = dremlib::test::simulate(c);
    paper += run_estimator(c, data, 3.0).worst() / seeds;
    auto d = with_defaults(c);
    defaults += run_estimator(d, data, 3.0).worst() / seeds;
    d.model.estimator.set_lambdas({5, 10, 15, 20, 25});
    d.model.estimator.gamma = 0.5;
    best += run_estimator(d, data, 3.0).worst() / seeds;
  }
  // Measured over these five seeds: paper 3.07e-3, defaults 1.42e-3, best 9.9e-4 (without the
  // refinement, refine = none: defaults 1.16e-3; the worst error over [3, 10] s falls on its
  // first seconds, where a weighted mean of the least-squares solutions so far is smoother than
  // the newest one; the final error is the refinement's, below).
  EXPECT_GT(paper, 2e-3) << paper;
  EXPECT_LT(defaults, 0.5 * paper) << defaults;
  EXPECT_LT(best, 0.9 * defaults) << best;
}

TEST(TimeVaryingNoise, the_refined_estimate_is_the_least_squares_of_an_independent_filter) {
  // Noise of sd 1e-3 on y: once refined, the defaults report the least squares of every sample's
  // stacked regression along the generator. An independent computation of it: the Kalman filter
  // of the baselines on the same rows (process noise 0, the exact transition exp(G h), a prior
  // of variance 1e12, so that the prior weighs nothing), row by row without any square root.
  // 20 seeds: the two final estimates agree to a hundredth of the estimate's own error.
  // Over those seeds the finite-time estimate alone (refine = none) is about as accurate on
  // this record (RMS relative error of a, a', b, b' in the last fifth: printed).
  double gap = 0, err = 0, fifth[2] = {0, 0};
  const int seeds = kSanitized ? 5 : 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto c = with_defaults(dremlib::test::nomoto(1000.0, 1e-3, static_cast<unsigned>(seed)));
    const auto data = dremlib::test::simulate(c);
    for (int m = 0; m < 2; ++m) {
      c.model.estimator.refine = m == 0 ? tv::Refine::rls : tv::Refine::none;
      tv::Estimator<double> est(c.model);
      using Kalman = dremlib::baselines::Kalman<double, Eigen::Dynamic, tv::max_unknowns>;
      dremlib::baselines::KalmanConfig<double, Eigen::Dynamic, tv::max_unknowns> kc(
          c.model.generator());
      kc.initial_covariance = 1e12;
      Kalman kalman(kc);
      double t_prev = data.front().t;
      long n = 0;
      double sum = 0;
      for (const auto& s : data) {
        const auto& e = est.update({s.t, s.y_measured, {c.run.plant.f(s.y_measured), s.u}});
        if (e.status == tv::SampleStatus::accepted) {
          kalman.update(est.filters().y(), est.filters().phi(), s.t - t_prev);
        }
        t_prev = s.t;
        if (s.t < 8.0) continue;
        for (std::size_t j = 0; j < 2; ++j) {
          sum += std::pow((e.value(0, int(j)) - s.a[j]) / s.a[0], 2) +
                 std::pow((e.value(1, int(j)) - s.b[j]) / s.b[0], 2);
        }
        ++n;
      }
      fifth[m] += sum / n / (4 * seeds);
      if (m == 1) continue;
      const auto& e = est.error_bars();
      ASSERT_TRUE(e.refined);
      for (int i = 0; i < est.states(); ++i) {
        gap = std::max(gap, std::abs(e.theta(i) - kalman.theta()(i)) / e.theta_sd(i));
        err = std::max(err, std::abs(e.theta(i) - (i < 2 ? data.back().a : data.back().b)[i % 2]) /
                                e.theta_sd(i));
      }
    }
  }
  std::printf(
      "[ measured ] refined - Kalman <= %.1e sd (error <= %.1f sd); RMS relative error "
      "in the last fifth: refine rls %.2e, none %.2e\n",
      gap, err, std::sqrt(fifth[0]), std::sqrt(fifth[1]));
  EXPECT_LT(gap, 1e-2);
}

TEST(TimeVaryingNoise, initial_error_removes_the_bias_of_a_bad_first_sample) {
  // The first y is off by 0.01 (the rest exact): with initial_error the offset is estimated
  // (the paper's Remark 2) and the parameters stay exact; without, it biases them.
  auto c = with_defaults(dremlib::test::nomoto(1000.0));
  auto data = dremlib::test::simulate(c);
  data[0].y_measured += 0.01;
  double offset = 0.0;
  const Errors with = run_estimator(
      c, data, 3.0, 1e300, [&](const auto&, const auto& out) { offset = out.initial_error; });
  EXPECT_NEAR(offset, 0.01, 2e-4);
  EXPECT_LT(with.worst(), 2e-4);
  c.model.estimator.initial_error = false;
  EXPECT_GT(run_estimator(c, data, 3.0).worst(), 10 * with.worst());
}

TEST(TimeVaryingHolds, zero_order_hold_on_a_held_input_is_exact) {
  // y' = a + b u with constant a, b and u a staircase held between samples (u_held): y is then
  // piecewise linear, so first-order hold on y and zero-order hold on u are both exact, and the
  // estimates are exact to rounding. Taking u as first order instead is not.
  Case c;
  c.run.plant.f = [](double) { return 1.0; };
  c.run.plant.a = dremlib::sim::Trajectory::constant(-0.7);
  c.run.plant.b = dremlib::sim::Trajectory::constant(1.3);
  c.run.plant.u = dremlib::sim::Trajectory(
      [](double t, int) { return std::sin(2.0 * t) + 0.5 * std::cos(7.0 * t); });
  c.run.plant.u_held = true;
  c.run.rate = 100.0;
  c.model.add(tv::Parameter<double>::polynomial(0));
  c.model.add(tv::Parameter<double>::polynomial(0, dremlib::Hold::zero_order));
  const auto data = dremlib::test::simulate(c);
  const double held = run_estimator(c, data, 2.0).worst();
  EXPECT_LT(held, 1e-10);  // measured 4e-13
  c.model.parameter[1].hold = dremlib::Hold::first_order;
  EXPECT_GT(run_estimator(c, data, 2.0).worst(), 1e-4);
}

TEST(TimeVaryingEstimator, kreisselmeier_equations_hold_exactly_at_every_sample) {
  // R theta(t_k) = zeta for the true theta (and e(0) = 0), up to the regression's sampling error.
  const auto c = with_defaults(dremlib::test::quadratic_a_linear_b());
  const auto data = dremlib::test::simulate(c);
  double worst = 0.0;
  tv::Estimator<double> est(c.model);
  for (const auto& s : data) {
    est.update({s.t, s.y, {s.y * std::abs(s.y), s.u}});
    if (s.t < 0.5) continue;
    Eigen::Matrix<double, 6, 1> theta;
    theta << s.a[0], s.a[1], s.a[2], s.b[0], s.b[1], 0.0;
    const double scale = est.n().cwiseAbs().maxCoeff();
    worst = std::max(worst, (est.m() * theta - est.n()).cwiseAbs().maxCoeff() / scale);
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(TimeVaryingEstimator, square_stack_is_mixed_in_place_and_the_banks_keep_their_nonzeros) {
  // The paper's settings (r = u = 4, no extension): M = Phi and N = Y are the bank's own stack,
  // the published Delta is det(Phi) as Eigen's LU of a copy gives it, and Phi theta = Y holds
  // for the true theta.
  // Each bank (z and two degree-1 polynomials, inputs y, f_1, f_2, first order) steps with the
  // 17 nonzeros of its 5 x 11 [D | Gnow | Gnext].
  const auto c = dremlib::test::nomoto(1000.0);
  const auto data = dremlib::test::simulate(c);
  tv::Estimator<double> est(c.model);
  double worst_delta = 0.0, worst_eq = 0.0;
  for (const auto& s : data) {
    const auto& out = est.update({s.t, s.y, {s.y * std::abs(s.y), s.u}});
    if (s.t < 0.5) continue;
    ASSERT_EQ(&est.m(), &est.filters().phi());
    ASSERT_EQ(&est.n(), &est.filters().y());
    const Eigen::Matrix4d phi = est.filters().phi();
    const double hadamard = phi.rowwise().norm().prod();  // bounds |det|; sets its rounding
    worst_delta = std::max(worst_delta, std::abs(out.delta - phi.determinant()) / hadamard);
    Eigen::Vector4d theta(s.a[0], s.a[1], s.b[0], s.b[1]);
    const double ymax = est.n().cwiseAbs().maxCoeff();
    worst_eq = std::max(worst_eq, (est.m() * theta - est.n()).cwiseAbs().maxCoeff() / ymax);
  }
  EXPECT_LT(worst_delta, 1e-13);
  EXPECT_LT(worst_eq, 1e-5);
  for (int i = 0; i < est.filters().rows(); ++i) EXPECT_EQ(est.filters().bank(i).nonzeros(), 17);
}

TEST(TimeVaryingEstimator, energy_normalised_estimate_does_not_depend_on_the_scale_of_delta) {
  // Multiplying the regressor f_1 by 1000 divides a_1 by 1000 and multiplies Delta by a constant;
  // with the energy-normalised gain the estimate of 1000 a_1 is what it was.
  const auto c = with_defaults(dremlib::test::nomoto(1000.0));
  const auto data = dremlib::test::simulate(c);
  tv::Estimator<double> plain(c.model), scaled(c.model);
  double worst = 0.0;
  for (const auto& s : data) {
    const double f = s.y * std::abs(s.y);
    const auto& e1 = plain.update({s.t, s.y, {f, s.u}});
    const auto& e2 = scaled.update({s.t, s.y, {1000.0 * f, s.u}});
    if (s.t < 1.0) continue;
    worst = std::max(worst, std::abs(1000.0 * e2.value(0) - e1.value(0)) / std::abs(e1.value(0)));
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(TimeVaryingEstimator, estimate_lays_out_each_parameter_with_its_derivatives) {
  auto c = with_defaults(dremlib::test::quadratic_a_linear_b());
  tv::Estimator<double> est(c.model);
  EXPECT_EQ(est.states(), 5);
  EXPECT_EQ(est.unknowns(), 6);
  const auto& e = est.estimate();
  EXPECT_EQ(e.parameters, 2);
  EXPECT_EQ(e.offset[0], 0);
  EXPECT_EQ(e.dim[0], 3);
  EXPECT_EQ(e.offset[1], 3);
  EXPECT_EQ(e.dim[1], 2);
  EXPECT_EQ(e.theta.size(), 5);
  EXPECT_FALSE(e.converged);
  EXPECT_EQ(e.w, 1.0);
}

TEST(TimeVaryingEstimator, converged_follows_w_and_rho) {
  auto c = dremlib::test::nomoto(1000.0);
  c.model.estimator.rho = 0.97;  // the paper's raw gain: w falls to 0.956 ([Ref-Dang2021])
  bool seen_false = false, seen_true = false;
  run_estimator(c, dremlib::test::simulate(c), 0.0, 1e300, [&](const auto&, const auto& out) {
    EXPECT_EQ(out.converged, out.w < 0.97);
    (out.converged ? seen_true : seen_false) = true;
  });
  EXPECT_TRUE(seen_false);
  EXPECT_TRUE(seen_true);
}

TEST(TimeVaryingEstimator, reset_replays_the_same_estimates) {
  const auto c = with_defaults(dremlib::test::sinusoidal_a_constant_b());
  const auto data = dremlib::test::simulate(c);
  tv::Estimator<double> est(c.model);
  std::vector<double> first;
  for (const auto& s : data)
    first.push_back(est.update({s.t, s.y, {s.y * std::abs(s.y), s.u}}).value(0));
  est.reset();
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    ASSERT_EQ(est.update({s.t, s.y, {s.y * std::abs(s.y), s.u}}).value(0), first[k]) << k;
  }
}

TEST(TimeVaryingEstimator, rejected_samples_leave_the_state_as_it_was) {
  const auto c = with_defaults(dremlib::test::nomoto(1000.0));
  const auto data = dremlib::test::simulate(c);
  tv::Estimator<double> clean(c.model), dirty(c.model);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < 3000; ++k) {
    const auto& s = data[k];
    const tv::Sample<double> sample{s.t, s.y, {s.y * std::abs(s.y), s.u}};
    if (k % 500 == 250) {
      EXPECT_FALSE(dirty.update({s.t, nan, sample.f}).accepted);
      EXPECT_FALSE(dirty.update({s.t, s.y, {nan, s.u}}).accepted);
      EXPECT_FALSE(dirty.update({nan, s.y, sample.f}).accepted);
      if (k > 0) {
        EXPECT_FALSE(dirty.update({data[k - 1].t, s.y, sample.f}).accepted);  // not after
      }
    }
    const auto& a = clean.update(sample);
    const auto& b = dirty.update(sample);
    EXPECT_TRUE(b.accepted);
    ASSERT_EQ(a.theta, b.theta) << k;
    ASSERT_EQ(a.w, b.w);
  }
}

}  // namespace

namespace {

// The final estimates and their sd over noise seeds: the ratio of the RMS sd to the RMS error
// per entry (smallest and largest), the share of +-2 sd intervals that hold the truth, the
// mean noise_sd.
struct SpreadCheck {
  double ratio_min = 1e300, ratio_max = 0, coverage = 0, noise_sd = 0;
  double std_ratio_min = 1e300, std_ratio_max = 0;  // sd against the spread about the mean
  double bias_max = 0;                              // |mean error| / spread about the mean
};

SpreadCheck check_spread(const dremlib::test::Case& base, int seeds) {
  std::vector<std::vector<double>> err, sd;
  SpreadCheck out;
  int covered = 0, entries = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto c = base;
    c.run.seed = static_cast<unsigned>(seed);
    tv::Estimator<double> est(c.model);
    EXPECT_TRUE(est.valid());
    dremlib::sim::NomotoSimulator simulator(c.run);
    dremlib::sim::NomotoSample last;
    for (long k = 0; k < simulator.samples(); ++k) {
      last = simulator.next();
      est.update({last.t, last.y_measured, {c.run.plant.f(last.y_measured), last.u}});
    }
    const auto& e = est.error_bars();
    EXPECT_TRUE(e.refined);
    std::vector<double> ei, si;
    for (int k = 0; k < e.parameters; ++k) {
      for (int j = 0; j < e.dim[static_cast<std::size_t>(k)]; ++j) {
        const double truth = (k == 0 ? last.a : last.b)[static_cast<std::size_t>(j)];
        ei.push_back(e.value(k, j) - truth);
        si.push_back(e.sd(k, j));
        covered += std::abs(ei.back()) <= 2 * si.back();
        ++entries;
      }
    }
    err.push_back(ei);
    sd.push_back(si);
    out.noise_sd += e.noise_sd / seeds;
  }
  for (std::size_t i = 0; i < err[0].size(); ++i) {
    double spread = 0, mean_sd = 0;
    for (int s = 0; s < seeds; ++s) {
      spread += err[s][i] * err[s][i] / seeds;
      mean_sd += sd[s][i] * sd[s][i] / seeds;
    }
    const double ratio = std::sqrt(mean_sd / spread);
    out.ratio_min = std::min(out.ratio_min, ratio);
    out.ratio_max = std::max(out.ratio_max, ratio);
    double mean = 0;
    for (int s = 0; s < seeds; ++s) mean += err[s][i] / seeds;
    const double std = std::sqrt(std::max(spread - mean * mean, 0.0) * seeds / (seeds - 1));
    out.std_ratio_min = std::min(out.std_ratio_min, std::sqrt(mean_sd) / std);
    out.std_ratio_max = std::max(out.std_ratio_max, std::sqrt(mean_sd) / std);
    out.bias_max = std::max(out.bias_max, std::abs(mean) / std);
  }
  out.coverage = double(covered) / entries;
  return out;
}

}  // namespace

TEST(TimeVaryingNoise, error_bars_match_the_spread_over_seeds_and_cover_the_truth) {
  // White noise on y (the regressor y|y| formed from the noisy y), defaults, 20 seeds: the sd
  // of each final estimate against the RMS error over the seeds.
  const auto records = dremlib::test::noisy_records();
  for (const auto& [name, c] : records) {
    if (kSanitized && &c != &records.front().c) continue;  // the paper's example at 1 kHz
    const auto r = check_spread(c, 20);
    std::printf(
        "[ measured ] %s: sd / RMS error %.2f .. %.2f, sd / std %.2f .. %.2f, bias / std "
        "<= %.2f, +-2 sd cover %.0f %%, noise_sd %.3e (true %.0e)\n",
        name, r.ratio_min, r.ratio_max, r.std_ratio_min, r.std_ratio_max, r.bias_max,
        100 * r.coverage, r.noise_sd, c.run.noise_std);
    // The bar: the sd within a factor of 2 of the spread; the intervals cover about
    // 95 % (measured 81 to 100 %).
    EXPECT_GT(r.ratio_min, 0.5) << name;
    EXPECT_LT(r.ratio_max, 2.0) << name;
    EXPECT_GE(r.coverage, 0.75) << name;
    EXPECT_NEAR(r.noise_sd, c.run.noise_std, 0.03 * c.run.noise_std) << name;
  }
}

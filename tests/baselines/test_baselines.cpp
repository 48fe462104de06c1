// The baselines of `drem compare` on textbook cases: constant parameters under persistent
// excitation, against closed forms and independent solvers (long double, Eigen's own solvers).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "drem/baselines/baselines.hpp"

namespace {

using namespace dremlib;
using namespace dremlib::baselines;

using Vec3 = Eigen::Vector3d;
using Rows = Eigen::Matrix<double, 2, 3>;
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

const Vec3 kTheta(1.5, -0.7, 0.25);

// Two rows per sample of a persistently exciting regressor (three sinusoids), y = Phi theta +
// noise.
struct Data {
  std::vector<Rows> phi;
  std::vector<Eigen::Vector2d> y;
};

Data make_data(int samples, double noise_sd, double h = 1e-3, unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd > 0 ? noise_sd : 1.0);
  Data d;
  for (int k = 0; k < samples; ++k) {
    const double t = k * h;
    Rows p;
    p << std::sin(3 * t), 1.0, std::cos(7 * t), std::cos(2 * t), std::sin(11 * t), 0.5;
    Eigen::Vector2d y = p * kTheta;
    if (noise_sd > 0) y += Eigen::Vector2d(noise(rng), noise(rng)) * noise_sd;
    d.phi.push_back(p);
    d.y.push_back(y);
  }
  return d;
}

TEST(Rls, with_lambda_one_equals_batch_least_squares_with_the_prior) {
  const Data d = make_data(2000, 0.1);
  RlsConfig<double, 3> cfg;
  cfg.initial_covariance = 1e4;
  cfg.theta0 = Vec3(0.3, 0.1, -0.2);
  Rls<double, 3> rls(cfg);
  ASSERT_TRUE(rls.valid());
  // Batch: (I / p0 + sum Phi^T Phi) theta = theta0 / p0 + sum Phi^T Y, in long double.
  LMat a = LMat::Identity(3, 3) / 1e4L;
  LVec b = cfg.theta0.cast<long double>() / 1e4L;
  double worst = 0;
  for (std::size_t k = 0; k < d.phi.size(); ++k) {
    rls.update(d.y[k], d.phi[k]);
    const LMat p = d.phi[k].cast<long double>();
    a += p.transpose() * p;
    b += p.transpose() * d.y[k].cast<long double>();
    if (k % 100 == 99) {
      const LVec batch = a.ldlt().solve(b);
      worst =
          std::max(worst, double((rls.theta().cast<long double>() - batch).norm() / batch.norm()));
    }
  }
  EXPECT_LT(worst, 1e-13);  // measured 1.7e-15
}

TEST(Rls, converges_on_exact_data_and_forgetting_follows_a_jump) {
  const Data d = make_data(4000, 0);
  RlsConfig<double, 3> cfg;
  cfg.forgetting = 0.99;
  Rls<double, 3> rls(cfg);
  for (int k = 0; k < 2000; ++k) rls.update(d.y[k], d.phi[k]);
  EXPECT_LT((rls.theta() - kTheta).norm(), 1e-12);  // measured 4.8e-14
  // The old data keep the weight lambda^2000 = 1.9e-9 after 2000 samples of the new.
  const Vec3 jumped(2.0, 0.0, -1.0);
  for (int k = 2000; k < 4000; ++k) rls.update(Eigen::Vector2d(d.phi[k] * jumped), d.phi[k]);
  EXPECT_LT((rls.theta() - jumped).norm(), 1e-8);  // measured 5.2e-9
}

TEST(Rls, one_sample_of_two_rows_equals_the_matrix_form_update) {
  RlsConfig<double, 3> cfg;
  cfg.forgetting = 0.9;
  cfg.initial_covariance = 3.0;
  Rls<double, 3> rls(cfg);
  const Data d = make_data(2, 0.3);
  rls.update(d.y[0], d.phi[0]);
  const Eigen::Matrix3d p = rls.covariance();
  const Vec3 th = rls.theta();
  rls.update(d.y[1], d.phi[1]);
  const Rows& h = d.phi[1];
  const Eigen::Matrix<double, 3, 2> k =
      p * h.transpose() * (0.9 * Eigen::Matrix2d::Identity() + h * p * h.transpose()).inverse();
  const Vec3 th_ref = th + k * (d.y[1] - h * th);
  const Eigen::Matrix3d p_ref = (p - k * h * p) / 0.9;
  EXPECT_LT((rls.theta() - th_ref).norm(), 1e-14);                     // measured 0
  EXPECT_LT((rls.covariance() - p_ref).norm() / p_ref.norm(), 1e-14);  // measured 4e-17
}

TEST(Kalman, with_no_process_noise_equals_rls_with_the_matching_prior) {
  const Data d = make_data(3000, 0.05);
  KalmanConfig<double, 3> kc(3);
  kc.measurement_noise = 0.04;
  kc.initial_covariance = 50.0;
  kc.theta0 = Vec3(1, 1, 1);
  RlsConfig<double, 3> rc;
  rc.initial_covariance = 50.0 / 0.04;  // P0_rls = p0 / R
  rc.theta0 = kc.theta0;
  Kalman<double, 3> kf(kc);
  Rls<double, 3> rls(rc);
  double worst = 0;
  for (std::size_t k = 0; k < d.phi.size(); ++k) {
    kf.update(d.y[k], d.phi[k], 1e-3);
    rls.update(d.y[k], d.phi[k]);
    worst = std::max(worst, (kf.theta() - rls.theta()).norm());
  }
  EXPECT_LT(worst, 1e-13);  // measured 1.3e-14
  EXPECT_LT((kf.covariance() - 0.04 * rls.covariance()).norm() / kf.covariance().norm(),
            1e-13);  // measured 1.5e-15
}

TEST(Kalman, with_process_noise_converges_to_constant_parameters) {
  const Data d = make_data(5000, 0.01);
  KalmanConfig<double, 3> kc(3);
  kc.process_noise = 1e-8;
  kc.measurement_noise = 1e-4;
  Kalman<double, 3> kf(kc);
  for (std::size_t k = 0; k < d.phi.size(); ++k) kf.update(d.y[k], d.phi[k], 1e-3);
  EXPECT_LT((kf.theta() - kTheta).norm(), 1e-4);  // measured 1.7e-5 with noise sd 0.01
}

// a(t) = 0.4 - 0.5 t, b(t) = 2 sin(3 t) with their generators (polynomial degree 1, sinusoid
// without offset): theta = (a, a', b, b'); the regression y = phi1 a + phi2 b, one row.
TEST(Kalman, with_the_generator_as_transition_tracks_time_varying_parameters_without_lag) {
  Generator<double, 4> gen;
  gen.add_polynomial(1).add_sinusoid(3.0, false);
  KalmanConfig<double, 4> kc(gen);
  kc.measurement_noise = 1e-6;
  Kalman<double, 4> kf(kc);
  ASSERT_TRUE(kf.valid());
  const double h = 1e-3;
  double worst_late = 0;
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * h;
    const Eigen::Vector4d truth(0.4 - 0.5 * t, -0.5, 2 * std::sin(3 * t), 6 * std::cos(3 * t));
    Eigen::Matrix<double, 1, 4> phi;
    phi << std::sin(5 * t) + 1.2, 0, std::cos(1.7 * t), 0;
    const Eigen::Matrix<double, 1, 1> y(phi * truth);
    kf.update(y, phi, h);
    if (t >= 5) worst_late = std::max(worst_late, (kf.theta() - truth).norm());
  }
  EXPECT_LT(worst_late, 1e-10);  // measured 7.4e-12 (the prior's weight is left)
}

// The gradient's step against the matrix exponential of the augmented system (Eigen's
// MatrixFunctions, long double): theta(h) for theta' = G theta - g Phi^T (Phi theta - Y).
LVec reference_step(const LMat& g_mat, double gain, const Rows& phi, const Eigen::Vector2d& y,
                    const LVec& theta, double h) {
  const int n = static_cast<int>(theta.size());
  LMat x = LMat::Zero(n + 1, n + 1);
  const LMat p = phi.cast<long double>();
  x.topLeftCorner(n, n) = (g_mat - gain * p.transpose() * p) * h;
  x.topRightCorner(n, 1) = gain * h * p.transpose() * y.cast<long double>();
  const LMat e = x.exp();
  LVec aug(n + 1);
  aug << theta, 1.0L;
  return (e * aug).head(n);
}

TEST(Gradient, each_step_is_the_exact_solution_for_the_held_regression) {
  const Data d = make_data(50, 0.1);
  for (double gain : {0.1, 100.0, 1e5}) {
    GradientConfig<double, 3> cfg(3);
    cfg.gain = gain;
    Gradient<double, 3> grad(cfg);
    LVec ref = LVec::Zero(3);
    double worst = 0;
    for (std::size_t k = 0; k < d.phi.size(); ++k) {
      grad.update(d.y[k], d.phi[k], 0.01);
      ref = reference_step(LMat::Zero(3, 3), gain, d.phi[k], d.y[k], ref, 0.01);
      worst = std::max(worst, double((grad.theta().cast<long double>() - ref).norm() / ref.norm()));
    }
    EXPECT_LT(worst, 1e-11) << "gain " << gain;  // measured 5e-16, 3e-16, 6e-13
  }
}

TEST(Gradient, with_a_generator_each_step_is_exact_too) {
  Generator<double, 3> gen;
  gen.add_polynomial(1).add_polynomial(0);
  GradientConfig<double, 3> cfg(gen);
  cfg.gain = 20.0;
  Gradient<double, 3> grad(cfg);
  const LMat g_mat = gen.matrix().cast<long double>();
  const Data d = make_data(50, 0.1);
  LVec ref = LVec::Zero(3);
  double worst = 0;
  for (std::size_t k = 0; k < d.phi.size(); ++k) {
    grad.update(d.y[k], d.phi[k], 0.01);
    ref = reference_step(g_mat, 20.0, d.phi[k], d.y[k], ref, 0.01);
    worst = std::max(worst, double((grad.theta().cast<long double>() - ref).norm() / ref.norm()));
  }
  EXPECT_LT(worst, 1e-14);  // measured 3.9e-16
}

TEST(Gradient, one_row_with_a_huge_gain_lands_on_the_row_and_stays_finite) {
  GradientConfig<double, 3> cfg(3);
  cfg.gain = 1e20;
  Gradient<double, 3> grad(cfg);
  const Eigen::Matrix<double, 1, 3> phi(1.0, 2.0, -1.0);
  const Eigen::Matrix<double, 1, 1> y(phi * kTheta);
  grad.update(y, phi, 1e-3);
  ASSERT_TRUE(grad.theta().allFinite());
  // The exact flow ends at the projection of theta0 = 0 on the row's solution set.
  const Vec3 projection = phi.transpose() * (y(0) / phi.squaredNorm());
  EXPECT_LT((grad.theta() - projection).norm(), 1e-15);  // measured 0
}

TEST(Gradient, converges_on_constant_parameters_under_persistent_excitation) {
  const Data d = make_data(20000, 0);
  GradientConfig<double, 3> cfg(3);
  cfg.gain = 50.0;
  Gradient<double, 3> grad(cfg);
  double prev = kTheta.norm();
  bool monotone = true;
  for (std::size_t k = 0; k < d.phi.size(); ++k) {
    grad.update(d.y[k], d.phi[k], 1e-3);
    const double e = (grad.theta() - kTheta).norm();
    monotone = monotone && e <= prev + 1e-15;  // rounding of theta ~ 1
    prev = e;
  }
  EXPECT_TRUE(monotone);   // e <- exp(-g M h) e never grows in norm (M >= 0)
  EXPECT_LT(prev, 1e-14);  // measured 4.5e-16 after 20 s
}

TEST(Baselines, float_instantiations_converge_too) {
  const Data d = make_data(10000, 0);
  Rls<float, 3> rls(RlsConfig<float, 3>{});
  Kalman<float, 3> kf(KalmanConfig<float, 3>(3));
  GradientConfig<float, 3> gc(3);
  gc.gain = 200.0f;
  Gradient<float, 3> grad(gc);
  for (std::size_t k = 0; k < d.phi.size(); ++k) {
    const Eigen::Matrix<float, 2, 3> p = d.phi[k].cast<float>();
    const Eigen::Vector2f y = d.y[k].cast<float>();
    rls.update(y, p);
    kf.update(y, p, 1e-3f);
    grad.update(y, p, 1e-3f);
  }
  const Eigen::Vector3f truth = kTheta.cast<float>();
  EXPECT_LT((rls.theta() - truth).norm(), 1e-5f);   // measured 2.7e-6
  EXPECT_LT((kf.theta() - truth).norm(), 1e-5f);    // measured 2.7e-6
  EXPECT_LT((grad.theta() - truth).norm(), 1e-5f);  // measured 2.6e-7
}

TEST(Baselines, configurations_report_their_problems) {
  RlsConfig<double, 3> r;
  r.forgetting = 1.5;
  r.initial_covariance = 0;
  EXPECT_EQ(r.validate().size(), 2u);
  KalmanConfig<double, 3> k(3);
  k.measurement_noise = 0;
  k.process_noise = -1;
  EXPECT_EQ(k.validate().size(), 2u);
  GradientConfig<double, 3> g(3);
  g.gain = -1;
  EXPECT_EQ(g.validate().size(), 1u);
  Gradient<double, 3> bad(g);
  const Eigen::Matrix<double, 1, 3> phi(1, 0, 0);
  EXPECT_FALSE(bad.update(Eigen::Matrix<double, 1, 1>(1.0), phi, 1e-3).accepted);
}

TEST(Baselines, a_non_finite_sample_leaves_the_state_as_it_was) {
  Rls<double, 3> rls(RlsConfig<double, 3>{});
  const Data d = make_data(10, 0);
  for (int k = 0; k < 10; ++k) rls.update(d.y[k], d.phi[k]);
  const Vec3 before = rls.theta();
  Eigen::Vector2d bad = d.y[0];
  bad(1) = std::nan("");
  EXPECT_FALSE(rls.update(bad, d.phi[0]).accepted);
  EXPECT_EQ(rls.theta(), before);
}

}  // namespace

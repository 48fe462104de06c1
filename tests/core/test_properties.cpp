// Property tests: 1000 random well-posed problems per scalar estimator (seeded, reproducible).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drem/estimator/finite_time.hpp"
#include "drem/estimator/gradient.hpp"

namespace {

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;

struct Problem {
  int q;
  double gamma, h;
  bool normalized;
  Vec theta, theta0;
  double scale;  // magnitude of Delta, 1e-8 .. 1e8
};

Problem random_problem(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> qd(1, 6);
  std::uniform_real_distribution<double> u(-1.0, 1.0), lg(-8.0, 8.0);
  Problem p;
  p.q = qd(rng);
  p.normalized = u(rng) > 0;
  p.scale = std::pow(10.0, lg(rng));
  p.h = std::pow(10.0, -3 + u(rng));
  // gain h per step between 0.1 and 10 on the scale of Delta: from slow to stiff
  const double kh = std::pow(10.0, u(rng)) / p.h;
  p.gamma = p.normalized ? kh : kh / (p.scale * p.scale);
  p.theta = Vec(p.q);
  p.theta0 = Vec(p.q);
  for (int i = 0; i < p.q; ++i) {
    p.theta(i) = 10 * u(rng);
    p.theta0(i) = 10 * u(rng);
  }
  return p;
}

TEST(Properties, gradient_error_never_grows_on_1000_random_problems) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < 1000; ++n) {
    const Problem p = random_problem(rng);
    dremlib::GradientConfig<double, Eigen::Dynamic, 8> cfg(p.q, p.gamma);
    cfg.theta0 = p.theta0;
    cfg.scaling.normalized = p.normalized;
    dremlib::Gradient<double, Eigen::Dynamic, 8> est(cfg);
    ASSERT_TRUE(est.valid());
    Vec last = (p.theta0 - p.theta).cwiseAbs();
    for (int k = 0; k < 300; ++k) {
      const double delta = k % 11 == 0 ? 0.0 : p.scale * u(rng);
      ASSERT_TRUE(est.update(delta, Vec(delta * p.theta), p.h));
      const Vec err = (est.theta() - p.theta).cwiseAbs();
      for (int i = 0; i < p.q; ++i) {
        ASSERT_LE(err(i), last(i) + 1e-12 * std::max(1.0, std::abs(p.theta(i))))
            << "problem " << n << " step " << k << " element " << i;
      }
      last = err;
    }
  }
}

TEST(Properties, finite_time_is_exact_to_1e9_once_certified_on_1000_random_problems) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int certified = 0;
  for (int n = 0; n < 1000; ++n) {
    const Problem p = random_problem(rng);
    // Half the problems carry a generator: a line a(t) = theta_0 + theta_1 t in the first two
    // states when q >= 2.
    dremlib::Generator<double, Eigen::Dynamic, 8> gen;
    const bool moving = p.q >= 2 && n % 2 == 0;
    if (moving) gen.add_polynomial(1);
    for (int i = moving ? 2 : 0; i < p.q; ++i) gen.add_polynomial(0);
    dremlib::FiniteTimeConfig<double, Eigen::Dynamic, 8> cfg(gen, p.gamma);
    cfg.theta0 = p.theta0;
    cfg.scaling.normalized = p.normalized;
    cfg.rho = 0.5 + 0.49 * u(rng);
    dremlib::FiniteTime<double, Eigen::Dynamic, 8> est(cfg);
    ASSERT_TRUE(est.valid());
    double t = 0.0;
    for (int k = 0; k < 300; ++k) {
      t += p.h;
      Vec theta = p.theta;
      if (moving) theta(0) = p.theta(0) + p.theta(1) * t;
      const double delta = k % 7 == 0 ? 0.0 : p.scale * u(rng);
      ASSERT_TRUE(est.update(delta, Vec(delta * theta), p.h));
      for (int i = 0; i < p.q; ++i) {
        if (!est.converged(i)) continue;
        ASSERT_NEAR(est.theta()(i), theta(i), 1e-9 * std::max(1.0, std::abs(theta(i))))
            << "problem " << n << " step " << k << " element " << i;
      }
    }
    certified += est.converged() ? 1 : 0;
  }
  EXPECT_GT(certified, 900);  // the property was exercised, not skipped
}

// Loss of excitation: after convergence Delta falls to zero for a long stretch. The estimate
// holds its certified value, w does not move, nothing drifts; excitation returning resumes.
TEST(Properties, lost_excitation_holds_the_certified_estimate_and_resumes) {
  dremlib::FiniteTimeConfig<double, 2> cfg(2, 10.0);
  cfg.scaling.normalized = true;
  dremlib::FiniteTime<double, 2> est(cfg);
  Eigen::Vector2d theta(2.0, -1.0);
  for (int k = 0; k < 1000; ++k) est.update(1.0, Eigen::Vector2d(theta), 1e-2);
  ASSERT_TRUE(est.converged());
  const Eigen::Vector2d held = est.theta(), w = est.w();
  for (int k = 0; k < 100000; ++k) {
    const double delta = k % 2 ? 0.0 : 1e-300;  // zero and negligible excitation
    est.update(delta, Eigen::Vector2d(delta * theta), 1e-2);
  }
  EXPECT_EQ(est.theta(), held);
  EXPECT_EQ(est.w(), w);
  theta << 3.0, 0.5;  // the plant changed while unexcited; excitation comes back
  for (int k = 0; k < 2000; ++k) est.update(1.0, Eigen::Vector2d(theta), 1e-2);
  EXPECT_LT((est.theta() - theta).norm(), 1e-6);
}

}  // namespace

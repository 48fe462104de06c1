// Scalar estimators on Z = Delta theta: gradient, finite-time with clip, generator xi-form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "drem/estimator/drem_stage.hpp"
#include "drem/estimator/finite_time.hpp"
#include "drem/estimator/gradient.hpp"
#include "reference.hpp"

namespace {

template <typename S>
class ScalarEstimators : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ScalarEstimators, Scalars);

template <typename S>
double tight() {
  return std::is_same_v<S, double> ? 1e-12 : 2e-5;
}

// A Delta sequence with every edge case: exact zeros, tiny, ordinary and huge values.
template <typename S>
std::vector<S> delta_sequence(int n, unsigned seed) {
  const S tiny = std::is_same_v<S, double> ? S(1e-150) : S(1e-30);
  const S huge = std::is_same_v<S, double> ? S(1e150) : S(1e30);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<S> d(n);
  for (int k = 0; k < n; ++k) {
    switch (k % 7) {
      case 0:
        d[k] = S(0);
        break;
      case 3:
        d[k] = tiny;
        break;
      case 5:
        d[k] = k > n / 2 ? huge : S(u(rng)) * S(1e-3);
        break;
      default:
        d[k] = S(u(rng));
        break;
    }
  }
  return d;
}

TYPED_TEST(ScalarEstimators, gradient_error_is_initial_error_times_exp_of_minus_gain_integral) {
  using S = TypeParam;
  using G = dremlib::Gradient<S, 3>;
  typename G::Config cfg(3);
  cfg.gamma << S(0.5), S(2), S(7);
  cfg.theta0 << S(1), S(-3), S(0.25);
  const Eigen::Matrix<S, 3, 1> theta(S(-2), S(0.5), S(4));
  G est(cfg);
  ASSERT_TRUE(est.valid());
  const S h = S(0.01);
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  Eigen::Matrix<S, 3, 1> last_err = cfg.theta0 - theta;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 600; ++k) {
    const S delta = k % 5 == 0 ? S(0) : S(u(rng));
    ASSERT_TRUE(est.update(delta, Eigen::Matrix<S, 3, 1>(delta * theta), h));
    for (int i = 0; i < 3; ++i) {
      integral(i) += static_cast<double>(cfg.gamma(i)) * double(delta) * double(delta) * double(h);
      const double e0 = static_cast<double>(cfg.theta0(i) - theta(i));
      const double predicted = e0 * std::exp(-integral(i));
      const double err = static_cast<double>(est.theta()(i) - theta(i));
      EXPECT_NEAR(err, predicted, tight<S>() * std::abs(e0) + 4 * dremlib::test::eps<S>() * 4)
          << "k=" << k << " i=" << i;
      EXPECT_LE(std::abs(err),
                std::abs(static_cast<double>(last_err(i))) + 8 * dremlib::test::eps<S>() * 4)
          << "error grew at k=" << k;
      last_err(i) = est.theta()(i) - theta(i);
    }
  }
}

TYPED_TEST(ScalarEstimators, finite_time_with_clip_is_exact_once_w_below_rho) {
  using S = TypeParam;
  using F = dremlib::FiniteTime<S, 3>;
  typename F::Config cfg(3, S(5));
  cfg.rho = S(0.9);
  const Eigen::Matrix<S, 3, 1> theta(S(8.875), S(0.04003), S(0.2086));
  F est(cfg);
  ASSERT_TRUE(est.valid());
  const auto deltas = delta_sequence<S>(400, 2);
  int exact_steps = 0;
  for (S delta : deltas) {
    ASSERT_TRUE(est.update(delta, Eigen::Matrix<S, 3, 1>(delta * theta), S(1e-3)));
    if (est.converged()) {
      ++exact_steps;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(double(est.theta()(i)), double(theta(i)),
                    tight<S>() * std::abs(double(theta(i))));
      }
    } else {
      EXPECT_GE(double(est.max_w()), double(cfg.rho));
    }
  }
  EXPECT_GT(exact_steps, 100);
}

// theta(t) from each generator: xi_k = (1 - w_k) theta(t_k) at every step, whatever Delta does.
template <typename S, typename Theta>
void expect_xi_identity(dremlib::Generator<S, Eigen::Dynamic, 8> gen, Theta theta_at, S gamma,
                        unsigned seed) {
  using F = dremlib::FiniteTime<S, Eigen::Dynamic, 8>;
  typename F::Config cfg(gen, gamma);
  cfg.rho = S(1);
  F est(cfg);
  ASSERT_TRUE(est.valid());
  const S h = S(0.005);
  const auto deltas = delta_sequence<S>(700, seed);
  S t = S(0);
  for (S delta : deltas) {
    t += h;
    const auto theta = theta_at(double(t));
    const Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> z =
        (double(delta) * theta).template cast<S>();
    ASSERT_TRUE(est.update(delta, z, h));
    for (int i = 0; i < gen.dim(); ++i) {
      const double want = (1.0 - double(est.w()(i))) * theta(i);
      EXPECT_NEAR(double(est.xi()(i)), want, tight<S>() * std::max(1.0, std::abs(theta(i))))
          << "t=" << t << " i=" << i;
    }
  }
  EXPECT_TRUE(est.converged());
  const auto theta = theta_at(double(t));
  for (int i = 0; i < gen.dim(); ++i) {
    EXPECT_NEAR(double(est.theta()(i)), theta(i),
                100 * tight<S>() * std::max(1.0, std::abs(theta(i))));
  }
}

TYPED_TEST(ScalarEstimators,
           xi_equals_one_minus_w_times_theta_every_step_for_polynomials_d0_to_d3) {
  using S = TypeParam;
  for (int d = 0; d <= 3; ++d) {
    dremlib::Generator<S, Eigen::Dynamic, 8> gen;
    gen.add_polynomial(d).add_polynomial(0);  // a(t) of degree d and a constant b
    auto theta_at = [d](double t) {
      Eigen::VectorXd th(d + 2);
      // a(t) = sum_j c_j t^j with c = (1, -0.5, 0.25, -0.1); entries are a and its derivatives.
      const double c[4] = {1.0, -0.5, 0.25, -0.1};
      for (int i = 0; i <= d; ++i) {
        double v = 0.0;
        for (int j = i; j <= d; ++j) {
          double coef = c[j];
          for (int m = 0; m < i; ++m) coef *= (j - m);
          v += coef * std::pow(t, j - i);
        }
        th(i) = v;
      }
      th(d + 1) = -0.2;
      return th;
    };
    expect_xi_identity<S>(gen, theta_at, S(50), 10 + d);
  }
}

TYPED_TEST(ScalarEstimators,
           xi_equals_one_minus_w_times_theta_every_step_for_sinusoid_and_exponential) {
  using S = TypeParam;
  const double w = 3.0, r = -0.8;
  dremlib::Generator<S, Eigen::Dynamic, 8> gen;
  gen.add_sinusoid(S(w)).add_exponential(S(r));
  auto theta_at = [&](double t) {
    Eigen::VectorXd th(5);
    th << 0.3 + std::sin(w * t) + 0.5 * std::cos(w * t),
        w * (std::cos(w * t) - 0.5 * std::sin(w * t)),
        -w * w * (std::sin(w * t) + 0.5 * std::cos(w * t)), 2.0 + 1.5 * std::exp(r * t),
        1.5 * r * std::exp(r * t);
    return th;
  };
  expect_xi_identity<S>(gen, theta_at, S(40), 21);
}

// The normalised gain does not see the scale of Delta: one default gain, two problems whose
// |Delta| differ by 1e10, the same trajectory and both converge; the unnormalised gain does not.
TEST(ScalarEstimatorsNormalised, same_default_converges_when_delta_scales_differ_by_1e10) {
  using F = dremlib::FiniteTime<double, 2>;
  const Eigen::Vector2d theta(1.5, -0.7);
  auto run = [&](double scale, bool normalized) {
    F::Config cfg(2, 10.0);
    cfg.scaling.normalized = normalized;
    F est(cfg);
    for (int k = 0; k < 2000; ++k) {
      const double t = k * 1e-3;
      const double delta = scale * (1e-3 + std::sin(3 * t) * std::sin(3 * t));
      est.update(delta, Eigen::Vector2d(delta * theta), 1e-3);
    }
    return est;
  };
  const F small = run(1e-5, true), large = run(1e5, true);
  EXPECT_TRUE(small.converged());
  EXPECT_TRUE(large.converged());
  EXPECT_NEAR(small.w()(0), large.w()(0), 1e-12);
  EXPECT_LT((small.theta() - theta).norm(), 1e-12);
  EXPECT_LT((large.theta() - theta).norm(), 1e-12);
  const F small_plain = run(1e-5, false);
  EXPECT_FALSE(small_plain.converged());  // gamma Delta^2 ~ 1e-9: w never leaves 1
}

TEST(ScalarEstimatorsConfig, bad_configurations_are_reported_and_the_estimator_refuses_updates) {
  using F = dremlib::FiniteTime<double, 3>;
  F::Config cfg(3, 1.0);
  cfg.rho = 1.5;
  cfg.gamma(1) = -2.0;
  F est(cfg);
  EXPECT_FALSE(est.valid());
  bool saw_rho = false, saw_gamma = false;
  for (const auto& p : est.problems()) {
    saw_rho = saw_rho || std::string(p.key) == "rho";
    saw_gamma = saw_gamma || std::string(p.key) == "gamma";
  }
  EXPECT_TRUE(saw_rho);
  EXPECT_TRUE(saw_gamma);
  EXPECT_FALSE(est.update(1.0, Eigen::Vector3d::Ones(), 1e-3));

  dremlib::Generator<double, 3> gen;
  gen.add_polynomial(1).add_polynomial(0);
  F::Config split(gen, 1.0);
  split.gamma(1) = 2.0;  // a and a' would get different gains
  EXPECT_FALSE(F(split).valid());
}

TEST(ScalarEstimatorsConfig, non_finite_input_or_bad_step_leaves_state_unchanged) {
  using F = dremlib::FiniteTime<double, 2>;
  F est(F::Config(2, 1.0));
  est.update(2.0, Eigen::Vector2d(2.0, 4.0), 0.01);
  const Eigen::Vector2d xi = est.xi(), w = est.w();
  EXPECT_FALSE(est.update(std::nan(""), Eigen::Vector2d(1, 1), 0.01));
  EXPECT_FALSE(est.update(1.0, Eigen::Vector2d(INFINITY, 1), 0.01));
  EXPECT_FALSE(est.update(1.0, Eigen::Vector2d(1, 1), 0.0));
  EXPECT_FALSE(est.update(1.0, Eigen::Vector2d(1, 1), -1e-3));
  EXPECT_EQ(est.xi(), xi);
  EXPECT_EQ(est.w(), w);
}

}  // namespace

// refine = rls in a DREM stage: once converged, theta() is the least-squares solution M^-1 N of
// the accumulated extension (solved here independently by a Cholesky factorisation of the
// stage's own M, N), while the finite-time estimate stays what it was (before convergence
// theta() is that estimate); rls with the per-sample normal equations is a configuration error.
TEST(DremStageRefine, converged_theta_is_the_least_squares_solution_of_the_extension) {
  using Stage = dremlib::DremStage<double, 4>;
  dremlib::DremSettings<double> s;
  s.refine = dremlib::Refine::rls;
  ASSERT_TRUE(s.validate().ok());
  Stage stage(s);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d truth(1.5, -0.7, 0.2);
  const double h = 1e-3;
  bool seen_refined = false;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * h;
    Stage::Rows phi(2, 3);
    phi << std::sin(3 * t), 1.0, std::cos(7 * t), std::cos(5 * t), t, 0.3;
    Stage::Column y = phi * truth;
    for (int i = 0; i < 2; ++i) y(i) += noise(rng);
    if (k == 0) {
      stage.first(phi, y);
      continue;
    }
    ASSERT_TRUE(stage.step(phi, y, h));
    if (!stage.refined()) {
      EXPECT_EQ(stage.theta(), stage.estimator().theta()) << k;
      continue;
    }
    seen_refined = true;
    const Eigen::Vector3d ls = stage.m().ldlt().solve(stage.n());
    EXPECT_LT((stage.theta() - ls).norm(), 1e-9 * ls.norm()) << k;
  }
  EXPECT_TRUE(seen_refined && stage.converged());
  EXPECT_GT((stage.theta() - stage.estimator().theta()).norm(), 1e-6);  // a different estimate
  s.extension = dremlib::Extension::normal_equations;
  const auto p = s.validate();
  ASSERT_FALSE(p.ok());
  EXPECT_STREQ(p[0].key, "refine");
}

// Generators: closed-form exp(G h) against Eigen's matrix exponential and known trajectories.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "drem/estimator/generator.hpp"

namespace {

using Gen = dremlib::Generator<double, Eigen::Dynamic, 16>;
using Sq = Gen::Square;

TEST(Generator, closed_form_transition_equals_matrix_exponential_of_g_h) {
  Gen g;
  g.add_polynomial(3)
      .add_sinusoid(2.5)
      .add_exponential(-0.7)
      .add_sinusoid(0.3, false)
      .add_exponential(1.2, false)
      .add_polynomial(0);
  ASSERT_TRUE(g.validate().ok());
  EXPECT_EQ(g.dim(), 4 + 3 + 2 + 2 + 1 + 1);
  EXPECT_FALSE(g.is_constant());
  for (double h : {1e-6, 1e-3, 0.1, 1.7}) {
    Sq e;
    g.transition(h, e);
    const Eigen::MatrixXd gh = Eigen::MatrixXd(g.matrix()) * h;
    const Eigen::MatrixXd ref = gh.exp();
    EXPECT_LT((Eigen::MatrixXd(e) - ref).cwiseAbs().maxCoeff(), 1e-13 * std::max(1.0, ref.norm()))
        << "h=" << h;
  }
}

TEST(Generator, transitions_carry_known_trajectories_and_their_derivatives) {
  const double w = 2.0, r = -0.5, h = 0.37;
  Gen g;
  g.add_polynomial(2).add_sinusoid(w).add_exponential(r);
  auto poly = [](double t) { return Eigen::Vector3d(1 + 2 * t - 3 * t * t, 2 - 6 * t, -6); };
  auto sinus = [&](double t) {  // 0.5 + 1.5 sin(w t) - 0.2 cos(w t)
    return Eigen::Vector3d(0.5 + 1.5 * std::sin(w * t) - 0.2 * std::cos(w * t),
                           w * (1.5 * std::cos(w * t) + 0.2 * std::sin(w * t)),
                           -w * w * (1.5 * std::sin(w * t) - 0.2 * std::cos(w * t)));
  };
  auto expo = [&](double t) {  // 3 - 2 e^{r t}
    return Eigen::Vector2d(3 - 2 * std::exp(r * t), -2 * r * std::exp(r * t));
  };
  auto state = [&](double t) {
    Eigen::VectorXd x(8);
    x << poly(t), sinus(t), expo(t);
    return x;
  };
  Sq e;
  g.transition(h, e);
  double t = 0.2;
  Eigen::VectorXd x = state(t);
  for (int k = 0; k < 20; ++k) {
    x = Eigen::MatrixXd(e) * x;
    t += h;
    EXPECT_LT((x - state(t)).cwiseAbs().maxCoeff(), 1e-12) << "t=" << t;
  }
}

TEST(Generator, bad_arguments_are_reported_not_clamped) {
  Gen g;
  g.add_polynomial(-1);
  EXPECT_FALSE(g.validate().ok());
  Gen s;
  s.add_sinusoid(0.0);
  EXPECT_FALSE(s.validate().ok());
  dremlib::Generator<double, 3> small;
  small.add_polynomial(1).add_polynomial(1);  // 4 states into 3
  const auto p = small.validate();
  ASSERT_FALSE(p.ok());
  EXPECT_STREQ(p[0].key, "generator");
}

TEST(Generator, constant_generator_is_identity) {
  const auto g = dremlib::Generator<float, 3>::constant(3);
  EXPECT_TRUE(g.is_constant());
  dremlib::Generator<float, 3>::Square e;
  g.transition(0.5f, e);
  EXPECT_TRUE(e.isIdentity(0.0f));
}

}  // namespace

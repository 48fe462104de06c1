// The baselines' update() takes no heap memory (operator new counted), like every estimator here.
#include <gtest/gtest.h>

#include <cmath>

#include "count_allocations.hpp"
#include "drem/baselines/baselines.hpp"

namespace {

using namespace dremlib;
using namespace dremlib::baselines;

template <typename Estimator>
long allocations_of(Estimator& est, bool with_h) {
  using Rows = Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 8, 8>;
  using Col = Vector<double, Eigen::Dynamic, 8>;
  Rows phi(4, 4);
  Col y(4);
  return dremlib::test::allocations_during([&] {
    for (int k = 0; k < 200; ++k) {
      const double t = k * 1e-3;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) phi(i, j) = std::sin((i + 1) * t + j);
        y(i) = phi.row(i).sum();
      }
      est.update(y, phi, with_h ? 1e-3 : 0.0);
    }
  });
}

TEST(BaselinesNoAllocation, update_takes_no_heap_memory_with_dynamic_sizes) {
  using Gen = Generator<double, Eigen::Dynamic, 8>;
  RlsConfig<double, Eigen::Dynamic, 8> rc(4);
  rc.forgetting = 0.99;
  Rls<double, Eigen::Dynamic, 8> rls(rc);
  Kalman<double, Eigen::Dynamic, 8> kf_walk(KalmanConfig<double, Eigen::Dynamic, 8>(4));
  Gen gen;
  gen.add_polynomial(1).add_polynomial(1);
  Kalman<double, Eigen::Dynamic, 8> kf_gen(KalmanConfig<double, Eigen::Dynamic, 8>{gen});
  Gradient<double, Eigen::Dynamic, 8> grad(GradientConfig<double, Eigen::Dynamic, 8>(4));
  Gradient<double, Eigen::Dynamic, 8> grad_gen(GradientConfig<double, Eigen::Dynamic, 8>{gen});
  EXPECT_EQ(allocations_of(rls, false), 0);
  EXPECT_EQ(allocations_of(kf_walk, true), 0);
  EXPECT_EQ(allocations_of(kf_gen, true), 0);
  EXPECT_EQ(allocations_of(grad, true), 0);
  EXPECT_EQ(allocations_of(grad_gen, true), 0);
  EXPECT_TRUE(rls.theta().allFinite() && grad.theta().allFinite() && kf_gen.theta().allFinite());
}

}  // namespace

// LagChain with a hold per channel (signal/lag_chain.hpp): one chain filters channels of different
// holds with the coefficients of one exponential. Each channel must follow its own hold's exact
// solution: a first-order channel on a ramp (exact for that hold) against the closed form, a
// zero-order channel against the exact piecewise-constant recursion evaluated in long double.
#include <gtest/gtest.h>

#include <cmath>

#include "drem/signal/lag_chain.hpp"

namespace {

using dremlib::Hold;

TEST(LagChainHolds, each_channel_follows_its_own_hold) {
  const double l = 40.0, h = 1e-3;
  // Channels: 0 zero-order, 1 first-order, 2 zero-order again; inputs 0 and 1 the ramp v = t,
  // input 2 the ramp 2 t (so channel 2 must be twice channel 0 to rounding).
  dremlib::LagChain<double, 2, 3> chain(l, {Hold::zero_order, Hold::first_order, Hold::zero_order});
  chain.reset(Eigen::Vector3d::Zero());
  long double z1 = 0, z2 = 0;  // the zero-order channel's exact recursion
  const long double e = std::exp(-static_cast<long double>(l) * h);
  const long double ll = l;
  double max_foh = 0, max_zoh = 0, max_ratio = 0;
  for (int k = 1; k <= 3000; ++k) {
    const long double vk = static_cast<long double>(k - 1) * h;  // held over the step
    // x1' = -l x1 + v, x2' = -l x2 + x1 with v constant over [t_k, t_k + h):
    const long double z2n = e * z2 + h * e * z1 + vk * ((1 - e) / (ll * ll) - h * e / ll);
    z1 = e * z1 + vk * (1 - e) / ll;
    z2 = z2n;
    const double t = k * h;
    chain.step(Eigen::Vector3d(t, t, 2 * t), h);
    // First-order hold is exact on a ramp: 1/(p+l)[t] and 1/(p+l)^2[t] in closed form, in long
    // double (both cancel near t = 0: x2 ~ t^3 / 6 from terms of size 2 / l^3).
    const long double lt = ll * t, em1 = std::expm1(-lt);
    const double x1 = static_cast<double>((lt + em1) / (ll * ll));
    const double x2 = static_cast<double>((lt + 2 * em1 + lt * (1 + em1)) / (ll * ll * ll));
    max_foh = std::max({max_foh, std::abs(chain.state(1, 1) - x1) / std::abs(x1),
                        std::abs(chain.state(2, 1) - x2) / std::abs(x2)});
    max_zoh = std::max(
        {max_zoh, std::abs(chain.state(1, 0) - static_cast<double>(z1)) / std::abs(double(z1)),
         std::abs(chain.state(2, 0) - static_cast<double>(z2)) / std::abs(double(z2))});
    max_ratio = std::max(max_ratio, std::abs(chain.state(2, 2) - 2 * chain.state(2, 0)) /
                                        std::abs(chain.state(2, 2)));
  }
  EXPECT_LT(max_foh, 1e-12);
  EXPECT_LT(max_zoh, 1e-12);
  EXPECT_LT(max_ratio, 1e-15);
  // The holds differ by O(h) on a ramp, so a chain that gave one hold's coefficients to both
  // channels would be caught by the bounds above: the two channels really are apart.
  EXPECT_GT(std::abs(chain.state(1, 1) - chain.state(1, 0)) / std::abs(chain.state(1, 1)), 1e-4);
}

TEST(LagChainHolds, output_of_one_channel_equals_the_vector_output) {
  dremlib::LagChain<double, 2, 3> chain(25.0, Hold::first_order);
  chain.reset(Eigen::Vector3d(0.5, 1.0, -2.0));
  for (int k = 1; k <= 200; ++k) {
    const double t = k * 1e-3;
    chain.step(Eigen::Vector3d(std::sin(3 * t), 1.0, std::cos(5 * t)), 1e-3);
  }
  for (int j = 0; j <= 2; ++j) {
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_DOUBLE_EQ(chain.output(j, 2, ch), chain.output(j, 2)(ch)) << j << " " << ch;
    }
  }
}

}  // namespace

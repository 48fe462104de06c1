// signal/fast_math.hpp against the standard library: fast_atan2 within 2 ulp of std::atan2 (of
// the result, or of pi/4 where the reduction adds a multiple of it), small angles to 2 ulp
// relative, and the edge cases (zeros, inf, nan, the largest numbers) as std::atan2 gives them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "drem/signal/fast_math.hpp"

namespace {

template <typename S>
void atan2_matches_std() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-60, 60);
  const S eps = std::numeric_limits<S>::epsilon();
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const S y = S(std::ldexp(mant(rng), k % 3 == 0 ? expo(rng) : 0));
    const S x = S(std::ldexp(mant(rng), k % 5 == 0 ? expo(rng) : 0));
    const S ref = std::atan2(y, x);
    const S got = dremlib::fast_atan2(y, x);
    // an ulp of the result, or of pi/4 where the reduction adds pi/4, pi/2 or pi
    const double scale = std::max(std::abs(double(ref)), 0.785) * double(eps);
    worst = std::max(worst, std::abs(double(got) - double(ref)) / scale);
    ASSERT_EQ(std::signbit(got), std::signbit(ref)) << y << " " << x;
  }
  EXPECT_LE(worst, 2.0);
  // small angles keep their relative accuracy
  for (S y : {S(1e-30), S(-3e-20), S(2e-10), S(1e-3)}) {
    const S ref = std::atan2(y, S(1.5)), got = dremlib::fast_atan2(y, S(1.5));
    EXPECT_LE(std::abs(double(got - ref)), 2 * double(eps) * std::abs(double(ref)));
  }
  // the edge cases go to std::atan2
  const S inf = std::numeric_limits<S>::infinity(), nan = std::numeric_limits<S>::quiet_NaN();
  const S big = std::numeric_limits<S>::max();
  for (S y : {S(0), S(-0.0), S(1), S(-1), inf, -inf, big, -big}) {
    for (S x : {S(0), S(-0.0), S(1), S(-1), inf, -inf, big, -big}) {
      const S ref = std::atan2(y, x), got = dremlib::fast_atan2(y, x);
      EXPECT_LE(std::abs(double(got) - double(ref)), 2 * double(eps)) << y << " " << x;
      EXPECT_EQ(std::signbit(got), std::signbit(ref)) << y << " " << x;
    }
  }
  EXPECT_TRUE(std::isnan(dremlib::fast_atan2(nan, S(1))));
  EXPECT_TRUE(std::isnan(dremlib::fast_atan2(S(1), nan)));
}

TEST(FastMath, atan2_matches_std_double) {
  atan2_matches_std<double>();
}
TEST(FastMath, atan2_matches_std_float) {
  atan2_matches_std<float>();
}

}  // namespace

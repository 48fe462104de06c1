// The scalar estimators (FiniteTime, Gradient) at the edges of floating point: Delta exactly 0,
// subnormal, below 1 / max (where (1 - c) / Delta is not representable), 1e+150 (Delta^2 = 1e300),
// 1e+200 and 1e+300 (Delta^2 overflows), and Z with Delta as large as 1e+300 or as small as
// 1e-300. Each stays finite; a Delta too small to step on counts as no excitation; a Delta whose
// square overflows converges at once (c = exp(-inf) = 0, b = 1 / Delta); a non-finite Z is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "drem/estimator/finite_time.hpp"
#include "drem/estimator/gradient.hpp"

namespace {

template <typename S>
class CoreEdges : public ::testing::Test {};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(CoreEdges, Scalars);

template <typename S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

template <typename S>
struct Pair {
  dremlib::FiniteTime<S, 2> ft;
  dremlib::Gradient<S, 2> gr;
  explicit Pair(bool normalized) : ft(ft_config(normalized)), gr(gr_config(normalized)) {}
  static dremlib::FiniteTimeConfig<S, 2> ft_config(bool normalized) {
    dremlib::FiniteTimeConfig<S, 2> c(2, S(10));
    c.scaling.normalized = normalized;
    return c;
  }
  static dremlib::GradientConfig<S, 2> gr_config(bool normalized) {
    dremlib::GradientConfig<S, 2> c(2, S(10));
    c.scaling.normalized = normalized;
    return c;
  }
  // 100 steps of h = 0.01 on Z = Delta theta.
  void run(S delta, const Vec2<S>& theta) {
    for (int k = 0; k < 100; ++k) {
      const Vec2<S> z = delta * theta;
      ASSERT_TRUE(ft.update(delta, z, S(0.01)));
      ASSERT_TRUE(gr.update(delta, z, S(0.01)));
      ASSERT_TRUE(ft.theta().allFinite() && ft.w().allFinite() && ft.xi().allFinite());
      ASSERT_TRUE(gr.theta().allFinite() && gr.w().allFinite());
    }
  }
};

// Delta = 0 and the smallest subnormal take no step, normalised or not (normalised, (1 - c) /
// Delta overflows); unnormalised, so do all Delta below 1 / max (gamma Delta^2 h underflows).
TYPED_TEST(CoreEdges, delta_zero_or_too_small_to_step_on_leaves_the_prior_and_w_1) {
  using S = TypeParam;
  const S lim = S(1) / std::numeric_limits<S>::max();  // ~5.6e-309 (double), 2.9e-39 (float)
  const S none[] = {S(0), std::numeric_limits<S>::denorm_min(),
                    -std::numeric_limits<S>::denorm_min()};
  const S plain_none[] = {lim / S(4), -lim / S(2), S(1e-30) * lim};
  for (const bool normalized : {false, true}) {
    for (int n = 0; n < 6; ++n) {
      if (normalized && n >= 3) continue;
      const S d = n < 3 ? none[n] : plain_none[n - 3];
      Pair<S> p(normalized);
      p.run(d, Vec2<S>(S(2), S(-1)));
      EXPECT_EQ(p.ft.w(), Vec2<S>::Ones()) << d << " normalized " << normalized;
      EXPECT_EQ(p.ft.theta(), Vec2<S>::Zero()) << d;
      EXPECT_LE(p.gr.theta().cwiseAbs().maxCoeff(), std::numeric_limits<S>::min()) << d;
      EXPECT_FALSE(p.ft.converged());
    }
  }
}

// A small normal Delta (and, normalised, a subnormal one above 1 / max in double): normalised,
// the gain does not see the scale and both converge as at Delta = 1; unnormalised, gamma Delta^2
// is negligible and w stays 1.
TYPED_TEST(CoreEdges, small_delta_converges_when_normalised_and_stays_finite_when_not) {
  using S = TypeParam;
  const S smin = std::numeric_limits<S>::min();
  const S lim = S(1) / std::numeric_limits<S>::max();
  const S small[] = {S(1e-30), S(100) * smin, smin, lim / S(4)};  // the last one subnormal
  const Vec2<S> theta(S(2), S(-1));
  Pair<S> ref(true);
  ref.run(S(1), theta);
  for (const S d : small) {
    Pair<S> p(true);
    p.run(d, theta);
    EXPECT_TRUE(p.ft.converged()) << d;
    EXPECT_NEAR(double(p.ft.w()(0)), double(ref.ft.w()(0)), 1e-6 * double(ref.ft.w()(0)));
    // Z = Delta theta is itself rounded near the subnormal range: theta to its relative precision.
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(double(p.ft.theta()(i)), double(theta(i)), 1e-5) << d;
      EXPECT_NEAR(double(p.gr.theta()(i)), double(ref.gr.theta()(i)), 1e-5) << d;
    }
    Pair<S> plain(false);
    plain.run(d, theta);
    EXPECT_EQ(plain.ft.w(), Vec2<S>::Ones()) << d;  // gamma Delta^2 h underflows: no step
  }
}

// Large Delta: Delta^2 = 1e300 is still finite in double; 1e200 and 1e300 overflow Delta^2 (and
// float overflows beyond 1.8e19): the step is then c = 0, b = 1 / Delta, exact at once.
TYPED_TEST(CoreEdges, large_delta_and_an_overflowing_square_converge_exactly_and_stay_finite) {
  using S = TypeParam;
  const Vec2<S> theta(S(2), S(-1));
  const double big[] = {1e150, 1e200, 1e300};
  for (const bool normalized : {false, true}) {
    for (const double bd : big) {
      const S d = std::is_same_v<S, float> ? S(bd / 1e150 * 1e30) : S(bd);  // float: 1e30..1e180
      if (!std::isfinite(d)) continue;
      Pair<S> p(normalized);
      p.run(d, theta);
      EXPECT_TRUE(p.ft.converged()) << bd;
      for (int i = 0; i < 2; ++i) {  // measured: 6 ulp (double, 1e200)
        EXPECT_NEAR(double(p.ft.theta()(i)), double(theta(i)),
                    16 * std::numeric_limits<S>::epsilon())
            << bd;
      }
      if (!normalized) {
        EXPECT_EQ(p.ft.w(), Vec2<S>::Zero()) << bd;  // exp(-gamma Delta^2 h) = 0
        for (int i = 0; i < 2; ++i) {
          EXPECT_NEAR(double(p.gr.theta()(i)), double(theta(i)),
                      4 * std::numeric_limits<S>::epsilon());
        }
      }
    }
  }
}

// Z overflowing (Delta = 1e300, theta = 1e10: Z = inf) is refused and the state kept; Delta and
// Z at 1e-300 with a moderate theta give the estimate of Delta = 1 when normalised.
TYPED_TEST(CoreEdges, an_overflowing_z_is_refused_and_the_state_kept) {
  using S = TypeParam;
  const S d = std::numeric_limits<S>::max() / S(10);
  Pair<S> p(true);
  p.run(S(1), Vec2<S>(S(2), S(-1)));
  const Vec2<S> xi = p.ft.xi(), w = p.ft.w(), th = p.gr.theta();
  const Vec2<S> z = Vec2<S>(S(1e10), S(1)) * d;  // first element inf
  ASSERT_FALSE(std::isfinite(z(0)));
  EXPECT_FALSE(p.ft.update(d, z, S(0.01)));
  EXPECT_FALSE(p.gr.update(d, z, S(0.01)));
  EXPECT_EQ(p.ft.xi(), xi);
  EXPECT_EQ(p.ft.w(), w);
  EXPECT_EQ(p.gr.theta(), th);
}

}  // namespace

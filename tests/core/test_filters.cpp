// Filters: every exact step against the continuous solution for its hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "drem/signal/compensated.hpp"
#include "drem/signal/elementwise_lag.hpp"
#include "drem/signal/lag_chain.hpp"
#include "drem/signal/state_space_filter.hpp"
#include "reference.hpp"

namespace {

using dremlib::Hold;
using dremlib::test::LMat;
using dremlib::test::LVec;

double rel_err(double got, double want) {
  return std::abs(got - want) / std::max(1.0, std::abs(want));
}

// x' = -a x + b v, v(s) = v0 + (v1 - v0) s / h (first order) or v0 (zero order), exact.
// Evaluated in long double with expm1 so that the reference has no cancellation of its own.
double lag_closed_form(double a, double b, double x0, double v0, double v1, double h, Hold hold) {
  const long double al = a, hl = h, one_minus_e = -std::expm1(-al * hl);
  const long double d = hold == Hold::first_order ? (static_cast<long double>(v1) - v0) / hl : 0.0L;
  // int_0^h e^{-a(h-s)} s ds = h/a - (1 - e^{-ah})/a^2 = h^2 sum_k (-a h)^k / (k+2)!
  long double ramp = 0.0L, term = hl * hl / 2.0L;
  for (int k = 0; k < 60; ++k) {
    ramp += term;
    term *= -al * hl / (k + 3);
  }
  if (al * hl > 1.0L) ramp = hl / al - one_minus_e / (al * al);
  return static_cast<double>((1.0L - one_minus_e) * x0 + b * v0 * one_minus_e / al + b * d * ramp);
}

TEST(ScalarLag, step_equals_continuous_solution_for_both_holds_and_several_h) {
  for (Hold hold : {Hold::zero_order, Hold::first_order}) {
    for (double a : {0.5, 50.0, 2000.0}) {
      for (double h : {1e-5, 1e-3, 0.1, 2.0}) {
        dremlib::ElementwiseLag<double, 1, 1> f(a, 3.0, hold);
        Eigen::Matrix<double, 1, 1> v0, v1;
        v0 << 0.7;
        v1 << -1.3;
        f.reset(v0);
        double x = 0.0;
        for (int k = 0; k < 5; ++k) {
          const auto& out = f.step(k % 2 ? v0 : v1, h);
          x = lag_closed_form(a, 3.0, x, (k % 2 ? v1 : v0)(0), (k % 2 ? v0 : v1)(0), h, hold);
          EXPECT_LT(rel_err(out(0), x), 1e-12) << "a=" << a << " h=" << h;
        }
      }
    }
  }
}

// The generator-coupled bank of [Dang2021]: A = -l I - G^T, two inputs with different holds.
TEST(StateSpaceFilter, step_equals_rk4_reference_for_mixed_holds_and_variable_h) {
  Eigen::Matrix3d g;
  g << 0, 1, 0, 0, 0, 1, 0, -4, 0;  // a sinusoid-with-offset generator, omega = 2
  const Eigen::Matrix3d a = -1.5 * Eigen::Matrix3d::Identity() - g.transpose();
  Eigen::Matrix<double, 3, 2> b;
  b << 1, 0, 0, 2, 0.5, -1;
  const std::array<Hold, 2> holds{Hold::first_order, Hold::zero_order};
  dremlib::StateSpaceFilter<double, 3, 2> f(a, b, holds);
  auto input = [](double t) { return Eigen::Vector2d(std::sin(3 * t) + t, std::cos(t)); };
  double t = 0.0;
  f.reset(Eigen::Vector3d(0.1, -0.2, 0.3), input(0.0));
  LVec x = f.state().cast<long double>();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> hdist(1e-4, 0.2);
  for (int k = 0; k < 40; ++k) {
    const double h = k < 10 ? 0.01 : hdist(rng);
    const Eigen::Vector2d v0 = input(t), v1 = input(t + h);
    auto path = [&](long double s) {
      LVec v(2);
      v(0) = v0(0) + (v1(0) - v0(0)) * (s / h);  // first order
      v(1) = v0(1);                              // zero order
      return v;
    };
    x = dremlib::test::rk4_linear(a.cast<long double>(), b.cast<long double>(), x, path, h, 400);
    t += h;
    const auto& got = f.step(v1, h);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(rel_err(got(i), static_cast<double>(x(i))), 1e-12) << "step " << k << " i " << i;
    }
  }
}

TEST(StateSpaceFilter, a_fixed_step_computes_one_exponential_and_a_new_h_one_more) {
  dremlib::StateSpaceFilter<double, 1, 1> f(Eigen::Matrix<double, 1, 1>(-2.0),
                                            Eigen::Matrix<double, 1, 1>(1.0), Hold::first_order);
  Eigen::Matrix<double, 1, 1> v(1.0);
  for (int k = 0; k < 1000; ++k) f.step(v, 1e-3);
  EXPECT_EQ(f.discretization().exponentials(), 1u);
  f.step(v, 2e-3);
  f.step(v, 2e-3);
  EXPECT_EQ(f.discretization().exponentials(), 2u);
}

// The increment is formed from the nonzeros of [D | Gnow | Gnext] only, in row kernels of width
// 2, 4, 8 or any, with the inputs alternating between two slots. Each step must equal the dense
// product x + D x + Gnow v_k + Gnext v_{k+1} of the filter's own coefficients (long double),
// for sparse and dense systems, both slot parities and a change of h (which repacks the rows).
template <int N, int M>
void expect_steps_equal_the_dense_product(const Eigen::Matrix<double, N, N>& a,
                                          const Eigen::Matrix<double, N, M>& b,
                                          const std::array<Hold, M>& holds, int nonzeros) {
  dremlib::StateSpaceFilter<double, N, M> f(a, b, holds);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, N, 1> x0;
  Eigen::Matrix<double, M, 1> v;
  for (int i = 0; i < N; ++i) x0(i) = u(rng);
  for (int j = 0; j < M; ++j) v(j) = u(rng);
  f.reset(x0, v);
  LVec x = x0.template cast<long double>(), vk = v.template cast<long double>();
  for (int k = 0; k < 41; ++k) {
    const double h = k < 20 ? 1e-3 : 0.05;
    for (int j = 0; j < M; ++j) v(j) = u(rng);
    const auto& got = f.step(v, h);
    const auto& disc = f.discretization();
    const LVec vn = v.template cast<long double>();
    const LVec inc = disc.ad_minus_identity().template cast<long double>() * x +
                     disc.now().template cast<long double>() * vk +
                     disc.next().template cast<long double>() * vn;
    x += inc;
    vk = vn;
    for (int i = 0; i < N; ++i) {
      EXPECT_LT(rel_err(got(i), static_cast<double>(x(i))), 1e-14) << "step " << k << " i " << i;
    }
    for (int j = 0; j < M; ++j) EXPECT_EQ(f.input()(j), v(j));
  }
  EXPECT_EQ(f.nonzeros(), nonzeros);
}

TEST(StateSpaceFilter, sparse_steps_equal_the_dense_product_of_the_coefficients) {
  // A [Dang2021] bank (l = 2, two degree-1 polynomial generators): A = diag(-l, -(l I + G^T)), one
  // nonzero per column of B. Rows of [D | Gnow | Gnext]: z 3, q_1 3, q_2 4, q_3 3, q_4 4 = 17
  // nonzeros of 55 (width 4).
  Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
  a.diagonal().setConstant(-2.0);
  a(2, 1) = a(4, 3) = -1.0;
  Eigen::Matrix<double, 5, 3> b = Eigen::Matrix<double, 5, 3>::Zero();
  b(0, 0) = 2.0;
  b(1, 1) = b(3, 2) = 1.0;
  expect_steps_equal_the_dense_product<5, 3>(
      a, b, {Hold::first_order, Hold::first_order, Hold::first_order}, 17);
  // The same with a zero-order input: its Gnext column is zero and dropped (15 nonzeros).
  expect_steps_equal_the_dense_product<5, 3>(
      a, b, {Hold::first_order, Hold::zero_order, Hold::first_order}, 15);
  // Diagonal, one input per state: 3 nonzeros a row (width 4); 2 with zero order (width 2).
  const Eigen::Matrix<double, 2, 2> d = Eigen::Vector2d(-1.0, -3.0).asDiagonal();
  const Eigen::Matrix<double, 2, 2> id = Eigen::Matrix<double, 2, 2>::Identity();
  expect_steps_equal_the_dense_product<2, 2>(d, id, {Hold::first_order, Hold::first_order}, 6);
  expect_steps_equal_the_dense_product<2, 2>(d, id, {Hold::zero_order, Hold::zero_order}, 4);
  // Dense: 3 + 2 + 2 = 7 a row (width 8), and 5 + 3 + 3 = 11 a row (the general kernel).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, 3, 3> a3;
  Eigen::Matrix<double, 3, 2> b3;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a3(i, j) = u(rng) - (i == j ? 2.0 : 0.0);
    for (int j = 0; j < 2; ++j) b3(i, j) = u(rng);
  }
  expect_steps_equal_the_dense_product<3, 2>(a3, b3, {Hold::first_order, Hold::first_order}, 21);
  Eigen::Matrix<double, 5, 5> a5;
  Eigen::Matrix<double, 5, 3> b5;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) a5(i, j) = u(rng) - (i == j ? 3.0 : 0.0);
    for (int j = 0; j < 3; ++j) b5(i, j) = u(rng);
  }
  expect_steps_equal_the_dense_product<5, 3>(
      a5, b5, {Hold::first_order, Hold::first_order, Hold::first_order}, 55);
}

// A ramp is represented exactly by the first-order hold, so p^j/(p+l)^k [t] must match the
// closed forms from partial fractions to rounding, whatever the step.
TEST(LagChain, outputs_on_a_ramp_match_closed_forms_with_first_order_hold) {
  const double l = 3.0;
  auto e = [&](double t) { return std::exp(-l * t); };
  auto f10 = [&](double t) { return t / l - (1 - e(t)) / (l * l); };  // 1/(p+l)
  auto f11 = [&](double t) { return (1 - e(t)) / l; };                // p/(p+l)
  auto f20 = [&](double t) {                                          // 1/(p+l)^2
    return -2 / (l * l * l) + t / (l * l) + (2 / (l * l * l) + t / (l * l)) * e(t);
  };
  auto f21 = [&](double t) { return 1 / (l * l) - e(t) / (l * l) - t * e(t) / l; };  // p/(p+l)^2
  auto f22 = [&](double t) { return t * e(t); };                                     // p^2/(p+l)^2
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> hdist(1e-3, 0.05);
  dremlib::LagChain<double, 2> chain(l, Hold::first_order);
  chain.reset(Eigen::Matrix<double, 1, 1>(0.0));
  double t = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double h = k % 3 ? 0.01 : hdist(rng);
    t += h;
    chain.step(Eigen::Matrix<double, 1, 1>(t), h);
    EXPECT_LT(rel_err(chain.output(0, 1)(0), f10(t)), 1e-12);
    EXPECT_LT(rel_err(chain.output(1, 1)(0), f11(t)), 1e-12);
    EXPECT_LT(rel_err(chain.output(0, 2)(0), f20(t)), 1e-12);
    EXPECT_LT(rel_err(chain.output(1, 2)(0), f21(t)), 1e-12);
    EXPECT_LT(rel_err(chain.output(2, 2)(0), f22(t)), 1e-12);
  }
}

TEST(LagChain, step_input_through_three_lags_matches_closed_form_with_zero_order_hold) {
  const double l = 5.0;
  dremlib::LagChain<double, 3, 2> chain(l, Hold::zero_order);
  const Eigen::Vector2d one(1.0, -2.0);  // two channels, the second scaled
  chain.reset(one);
  double t = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double h = 0.004 + 0.002 * (k % 4);
    t += h;
    chain.step(one, h);
    // 1/(p+l)^3 [1] = (1 - e^{-lt} (1 + l t + (l t)^2 / 2)) / l^3
    const double lt = l * t;
    const double want = (1 - std::exp(-lt) * (1 + lt + lt * lt / 2)) / (l * l * l);
    EXPECT_LT(rel_err(chain.output(0, 3)(0), want), 1e-12);
    EXPECT_LT(rel_err(chain.output(0, 3)(1), -2 * want), 1e-12);
  }
}

template <typename S>
class FilterFloatAndDouble : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FilterFloatAndDouble, Scalars);

TYPED_TEST(FilterFloatAndDouble, high_pass_of_a_ramp_is_exact_to_scalar_precision) {
  using S = TypeParam;
  const S l = S(20);
  dremlib::LagChain<S, 1> chain(l, Hold::first_order);
  chain.reset(Eigen::Matrix<S, 1, 1>(S(0)));
  S t = S(0);
  for (int k = 0; k < 500; ++k) {
    t += S(1e-3);
    chain.step(Eigen::Matrix<S, 1, 1>(t), S(1e-3));
  }
  const double want = (1 - std::exp(-20.0 * static_cast<double>(t))) / 20.0;
  EXPECT_NEAR(static_cast<double>(chain.output(1, 1)(0)), want,
              2000 * dremlib::test::eps<S>() * 0.5);
}

}  // namespace

namespace {

// The increment form: D = e^{A h} - I is accurate to epsilon of itself even when A h is tiny,
// where forming e^{A h} and subtracting I would keep only eps / |A h| of it.
TEST(Discretization, increment_matrix_is_accurate_to_epsilon_of_itself_for_tiny_steps) {
  for (double lh : {1e-2, 1e-5, 1e-9}) {
    const double l = 50.0, h = lh / l;
    dremlib::Discretization<double, 1, 1> d(Eigen::Matrix<double, 1, 1>(-l),
                                            Eigen::Matrix<double, 1, 1>(1.0),
                                            std::array<Hold, 1>{Hold::zero_order});
    d.prepare(h);
    const double want = std::expm1(-lh);
    EXPECT_LT(std::abs(d.ad_minus_identity()(0, 0) - want), 4e-16 * std::abs(want)) << lh;
    EXPECT_LT(std::abs(d.now()(0, 0) - (-want / l)), 4e-16 * std::abs(want / l)) << lh;
  }
}

// A float chain at 100 kHz (l h = 5e-4) keeps float accuracy over a long run: the compensated
// increment form against the same chain in double.
TEST(LagChain, float_chain_at_100_khz_stays_within_float_accuracy_of_double) {
  const double l = 50.0, h = 1e-5;
  dremlib::LagChain<float, 2> f(float(l), Hold::first_order);
  dremlib::LagChain<double, 2> d(l, Hold::first_order);
  f.reset(Eigen::Matrix<float, 1, 1>(0.0f));
  d.reset(Eigen::Matrix<double, 1, 1>(0.0));
  double worst = 0.0;
  for (int k = 1; k <= 200000; ++k) {
    const double t = k * h, v = 1.0 + std::sin(30 * t);
    f.step(Eigen::Matrix<float, 1, 1>(float(v)), float(h));
    d.step(Eigen::Matrix<double, 1, 1>(v), h);
    for (int i = 1; i <= 2; ++i) {
      const double ref = d.state(i)(0);
      worst = std::max(worst, std::abs(f.state(i)(0) - ref) / std::abs(ref));
    }
  }
  EXPECT_LT(worst, 2e-6) << "float relative error of the states";
}

// NeumaierSum where the terms exceed the sum so far: 1 + 1e16 + 1 - 1e16 is 2 (a plain sum and
// compensated_add() both give 0), and random terms of mixed sign and size across eight decades
// in float stay within Neumaier's bound 2u|sum| + n u^2 sum|x| of the sum taken in double.
TEST(NeumaierSum, keeps_what_terms_larger_than_the_sum_would_lose) {
  dremlib::NeumaierSum<double> s;
  double hi = 0, lo = 0;
  for (double x : {1.0, 1e16, 1.0, -1e16}) {
    s.add(x);
    dremlib::compensated_add(hi, lo, x);
  }
  EXPECT_EQ(s.value(), 2.0);
  EXPECT_EQ(hi + lo, 0.0);  // what the test would see without the larger-term case

  std::mt19937 gen(7);
  std::uniform_real_distribution<double> mag(-4.0, 4.0), sign(-1.0, 1.0);
  dremlib::NeumaierSum<float> f;
  double exact = 0, abs_sum = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const float x = float((sign(gen) < 0 ? -1.0 : 1.0) * std::pow(10.0, mag(gen)));
    f.add(x);
    // The double sum's own error, at most n 2^-53 sum|x| (2e-12 sum|x|), is 30 times below
    // the bound's n u^2 sum|x| term (7e-11 sum|x|): it cannot decide the comparison.
    exact += double(x);
    abs_sum += std::abs(double(x));
  }
  const double u = std::numeric_limits<float>::epsilon() / 2;
  EXPECT_LE(std::abs(double(f.value()) - exact), 2 * u * std::abs(exact) + n * u * u * abs_sum);
}

}  // namespace

// The fast paths of the [Korotina2020] regressor and estimator against closed forms (the
// paper's reference figures, test_estimator.cpp, and the non-integer n of test_regressor.cpp hold
// the rest):
//  - integer n: tau = t^n by multiplication and the gaps t^n - s^n = (t - s) sum t^i s^(n-1-i)
//    against long double;
//  - the quadrature (Gauss-Radau in v = tau - tau_{k-1}, reciprocal spans) exact on polynomials
//    in tau at an integer n;
//  - the packed extension: Psi exactly symmetric
// (the phase's fast atan2 is tested with the core, tests/core/test_fast_math.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "chirp_cases.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "drem/models/chirp/regressor.hpp"

namespace {

using dremlib::chirp::Regressor;

TEST(ChirpFastPaths, integer_exponent_is_detected) {
  EXPECT_TRUE((Regressor<double>(3.0, 1.0, 8).integer_exponent()));
  EXPECT_TRUE((Regressor<double>(2.0, 1.0, 8).integer_exponent()));
  EXPECT_TRUE((Regressor<float, double>(16.0, 1.0, 8).integer_exponent()));
  EXPECT_FALSE((Regressor<double>(2.5, 1.0, 8).integer_exponent()));
  EXPECT_FALSE((Regressor<double>(17.0, 1.0, 8).integer_exponent()));
  EXPECT_FALSE((Regressor<double>(3.0000001, 1.0, 8).integer_exponent()));
}

// Every gap tau_k - tau_{k-1} and tau - tau_a of the multiplication path against long double
// (the stamps are doubles; their powers are taken in long double).
TEST(ChirpFastPaths, integer_n_gaps_and_tau_match_long_double) {
  for (int n : {2, 3, 4, 7}) {
    Regressor<double> reg(double(n), 1.0, 8);
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> step(1e-5, 1e-3);
    double t = 1.0;
    ASSERT_TRUE(reg.push(t, 0.0));
    const long double tau_a = std::pow(static_cast<long double>(t), n);
    EXPECT_LE(std::abs(reg.anchor_tau() - tau_a) / tau_a, 4 * n * 1.2e-16);
    double worst_gap = 0, worst_sum = 0;
    for (int k = 0; k < 20000; ++k) {
      const double s = t;
      t += step(rng);
      ASSERT_TRUE(reg.push(t, std::sin(t)));
      // t^n - s^n in long double without its cancellation: t - s is exact in long double
      const long double ts = t, ss = s;
      long double sum = 0, pt = 1, ps = std::pow(ss, n - 1);
      for (int i = 0; i < n; ++i, pt *= ts, ps /= ss) sum += pt * ps;
      const long double gap = (ts - ss) * sum;
      worst_gap = std::max(worst_gap, double(std::abs(reg.last_gap() - gap) / gap));
      const long double since = std::pow(ts, n) - tau_a;
      worst_sum = std::max(worst_sum, double(std::abs(reg.tau_since_anchor() - since) / since));
    }
    EXPECT_LT(worst_gap, (n + 2) * 1.2e-16) << "n " << n;  // a few roundings, no cancellation
    EXPECT_LT(worst_sum, (n + 3) * 1.2e-16) << "n " << n;
  }
}

// A polynomial in tau of degree nodes - 1 is integrated exactly at an integer n too (the
// existing test, test_regressor.cpp, runs at n = 2.5).
TEST(ChirpFastPaths, polynomials_in_tau_are_integrated_exactly_at_integer_n) {
  for (int nodes = 2; nodes <= 8; ++nodes) {
    const long double n = 3, t0 = 1.25L;
    Regressor<double> reg(double(n), double(t0), nodes);
    std::vector<long double> c;
    std::mt19937_64 rng(nodes);
    std::uniform_real_distribution<double> coef(-1.0, 1.0), step(0.5e-3, 1.5e-3);
    for (int k = 0; k < nodes; ++k) c.push_back(coef(rng) / std::pow(2.0, k));
    auto value = [&](long double s) {
      long double v = 0;
      for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
      return v;
    };
    auto i1 = [&](long double s) {
      long double v = 0;
      for (std::size_t k = 0; k < c.size(); ++k) v += c[k] * std::pow(s, k + 1) / (k + 1);
      return v;
    };
    auto i2 = [&](long double s) {
      long double v = 0;
      for (std::size_t k = 0; k < c.size(); ++k)
        v += c[k] * std::pow(s, k + 2) / ((k + 1) * (k + 2));
      return v;
    };
    const long double tau_a = std::pow(t0, n);
    long double t = t0;
    double worst = 0;
    for (int k = 0; k < 3000; ++k) {
      if (k > 0) t += step(rng);
      const long double ts = static_cast<long double>(static_cast<double>(t));
      const long double s = std::pow(ts, n) - tau_a;
      ASSERT_TRUE(reg.push(double(ts), double(value(s))));
      if (k < nodes - 1) continue;
      worst = std::max(worst, double(std::abs(reg.i1() - i1(s)) / (1 + std::abs(i1(s)))));
      worst = std::max(worst, double(std::abs(reg.i2() - i2(s)) / (1 + std::abs(i2(s)))));
    }
    EXPECT_LT(worst, 1e-12) << "nodes " << nodes;
  }
}

// The extension filters only the 6 + 3 distinct products: [Psi | N] must come back with Psi
// exactly symmetric (the general path n = 2.5 and the integer path n = 3 alike).
TEST(ChirpFastPaths, the_packed_extension_gives_an_exactly_symmetric_psi) {
  for (const auto& r : {chirp_test::paper_example(), chirp_test::non_integer_case()}) {
    dremlib::chirp::Estimator<double, double> est(chirp_test::config_for<double>(r));
    const long n = std::min(r.samples(), 40000L);
    for (long k = 0; k < n; ++k) {
      const long double t = r.time(k);
      est.update({double(t), r.signal.value(t)});
      const auto ext = est.extension();
      ASSERT_TRUE((ext.leftCols<3>() - ext.leftCols<3>().transpose()).isZero(0)) << k;
    }
    EXPECT_TRUE(est.estimate().settled);
  }
}

}  // namespace

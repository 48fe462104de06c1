// The regressor of [Korotina2020]: running integrals I1, I2 in tau = t^n against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "chirp_cases.hpp"
#include "drem/models/chirp/regressor.hpp"

namespace {

using dremlib::chirp::Regressor;
using dremlib::sim::PowerLawChirp;

// y = sum_k c_k (tau - tau_a)^k in tau, integrated exactly in long double.
struct PolynomialInTau {
  std::vector<long double> c;
  long double value(long double s) const {
    long double v = 0;
    for (std::size_t k = c.size(); k-- > 0;) v = v * s + c[k];
    return v;
  }
  long double i1(long double s) const {  // int_0^s
    long double v = 0;
    for (std::size_t k = 0; k < c.size(); ++k) v += c[k] * std::pow(s, k + 1) / (k + 1);
    return v;
  }
  long double i2(long double s) const {  // int_0^s (s - u) p(u) du
    long double v = 0;
    for (std::size_t k = 0; k < c.size(); ++k) v += c[k] * std::pow(s, k + 2) / ((k + 1) * (k + 2));
    return v;
  }
};

template <typename S>
void polynomial_is_integrated_exactly(int nodes, double tol) {
  const long double n = 2.5L, t0 = 1.25L;
  Regressor<S> reg(S(n), S(t0), nodes);
  PolynomialInTau p;
  std::mt19937_64 rng(nodes);
  std::uniform_real_distribution<double> coef(-1.0, 1.0), step(0.5e-3, 1.5e-3);
  for (int k = 0; k < nodes; ++k) p.c.push_back(coef(rng) / std::pow(2.0, k));
  const long double tau_a = std::pow(t0, n);
  long double t = t0;
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k > 0) t += step(rng);  // unequal steps
    // Time stamps rounded to S first: the truth is taken at the time the regressor sees.
    const long double ts = static_cast<long double>(static_cast<S>(t));
    const long double s = std::pow(ts, n) - tau_a;
    ASSERT_TRUE(reg.push(S(ts), S(p.value(s))));
    if (k < nodes - 1) continue;  // provisional start-up values (regressor.hpp)
    const long double scale1 = 1 + std::abs(p.i1(s)), scale2 = 1 + std::abs(p.i2(s));
    worst = std::max(worst, double(std::abs(reg.i1() - p.i1(s)) / scale1));
    worst = std::max(worst, double(std::abs(reg.i2() - p.i2(s)) / scale2));
  }
  EXPECT_LT(worst, tol) << "nodes " << nodes;
}

TEST(ChirpRegressor, polynomials_in_tau_below_the_node_count_are_integrated_exactly_double) {
  for (int nodes = 2; nodes <= 8; ++nodes) polynomial_is_integrated_exactly<double>(nodes, 1e-12);
}

TEST(ChirpRegressor, polynomials_in_tau_below_the_node_count_are_integrated_exactly_float) {
  for (int nodes = 2; nodes <= 8; ++nodes) polynomial_is_integrated_exactly<float>(nodes, 2e-4);
}

// Largest error of I1 (relative to A/w0) and I2 (relative to A/w0^2) over a record.
template <typename S>
double worst_integral_error(const PowerLawChirp& sig, double rate, double t_end, int nodes) {
  Regressor<S, double> reg(sig.n, 1.0, nodes);
  const long count = std::lround((t_end - 1.0) * rate) + 1;
  double worst = 0;
  for (long k = 0; k < count; ++k) {
    const long double t = 1.0L + static_cast<long double>(k) / rate;
    reg.push(double(t), S(sig.value(t)));
    const double e1 = std::abs(reg.i1() - sig.i1(1.0L, t)) / (sig.A / sig.omega0);
    const double e2 = std::abs(reg.i2() - sig.i2(1.0L, t)) / (sig.A / (sig.omega0 * sig.omega0));
    worst = std::max({worst, e1, e2});
  }
  return worst;
}

TEST(ChirpRegressor, paper_example_integrals_at_10khz_with_8_nodes_stay_within_5e_11) {
  const double e = worst_integral_error<double>(PowerLawChirp{}, 1e4, 8.0, 8);
  std::printf("[ measured ] paper example, 8 nodes: max relative error of I1, I2 = %.2e\n", e);
  EXPECT_LT(e, 5e-11);  // measured 1.8e-11
}

TEST(ChirpRegressor, error_falls_with_the_node_count_at_omega_h_up_to_0_11) {
  // n = 2.5, w0 = 2.1 at 2 kHz to t = 12 s: omega h grows from 0.003 to 0.109.
  const PowerLawChirp sig{1.5, 2.1, 2.5, 1.0};
  const double e2 = worst_integral_error<double>(sig, 2000, 12, 2);
  const double e4 = worst_integral_error<double>(sig, 2000, 12, 4);
  const double e6 = worst_integral_error<double>(sig, 2000, 12, 6);
  const double e8 = worst_integral_error<double>(sig, 2000, 12, 8);
  std::printf("[ measured ] max relative error, nodes 2/4/6/8: %.2e %.2e %.2e %.2e\n", e2, e4, e6,
              e8);
  // (omega h)^2 / 12 ~ 1e-3 for the trapezoid; each two more nodes gain about (omega h)^2 / 10.
  EXPECT_GT(e2, 1e-4);
  EXPECT_LT(e4, e2 / 100);
  EXPECT_LT(e6, e4 / 50);
  EXPECT_LT(e8, e6 / 50);
  EXPECT_LT(e8, 5e-10);  // measured 1.9e-10
}

TEST(ChirpRegressor, start_up_is_integrated_at_full_order) {
  // Without the start-up pass the first steps (trapezoid, then 3, 4... nodes) would leave an
  // offset in I1 of ~2e-11 that grows linearly in I2 (~2e-8 by t = 8 s on the paper's example);
  // it is only there, provisionally, for the first 7 samples.
  const PowerLawChirp sig{};
  Regressor<double> reg(3.0, 1.0, 8);
  double worst_i1 = 0;
  for (long k = 0; k <= 20000; ++k) {
    const long double t = 1.0L + k / 1e4L;
    reg.push(double(t), sig.value(t));
    if (k < 7) continue;
    worst_i1 = std::max(worst_i1, std::abs(reg.i1() - sig.i1(1.0L, t)) / (sig.A / sig.omega0));
  }
  std::printf("[ measured ] start-up: max relative error of I1 to t = 3 s = %.2e\n", worst_i1);
  EXPECT_LT(worst_i1, 1e-13);  // measured 1.2e-14
}

TEST(ChirpRegressor, transition_maps_the_state_at_the_anchor_to_the_state_now) {
  // x'(t) = Phi' x'(t_a) with x' = (y, y' (t0/t)^(n-1), w0^2), here t0 = 1.
  const PowerLawChirp sig{1.5, 1.2, 2.5, 1.0};
  Regressor<double> reg(2.5, 1.0, 8);
  auto scaled = [&](long double t) {
    Eigen::Vector3d x = sig.state(t);
    x(1) /= std::pow(double(t), 1.5);
    return x;
  };
  double worst = 0;
  for (long k = 0; k <= 10000; ++k) {
    const long double t = 1.0L + k / 2000.0L;
    reg.push(double(t), sig.value(t));
    if (k % 500 == 0) {
      const Eigen::Vector3d want = scaled(t);
      const Eigen::Vector3d got = reg.transition() * scaled(1.0L);
      worst = std::max(worst, (got - want).cwiseAbs().maxCoeff() / want.norm());
      // and y = mu^T x'(t_a): the paper's regression (eq. 9)
      EXPECT_NEAR(reg.mu().dot(scaled(1.0L)), sig.value(t), 1e-9);
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(ChirpRegressor, reanchor_restarts_the_integrals_at_the_current_sample) {
  const PowerLawChirp sig{};
  Regressor<double> reg(3.0, 1.0, 8);
  long double ta = 1.0L;
  double worst = 0;
  for (long k = 0; k <= 60000; ++k) {
    const long double t = 1.0L + k / 1e4L;
    reg.push(double(t), sig.value(t));
    if (k == 30000) {
      reg.reanchor();
      ta = t;
      EXPECT_EQ(reg.i1(), 0.0);
      EXPECT_EQ(reg.i2(), 0.0);
      EXPECT_EQ(reg.anchor(), double(t));
      EXPECT_EQ(reg.mu(), Eigen::Vector3d(1, 0, 0));
    }
    if (k > 30000) {
      worst =
          std::max(worst, std::abs(reg.i2() - sig.i2(ta, t)) / (sig.A / (sig.omega0 * sig.omega0)));
    }
  }
  std::printf("[ measured ] after re-anchoring at t = 4 s: max relative error of I2 = %.2e\n",
              worst);
  EXPECT_LT(worst, 1e-11);  // full order from the first step after the move: measured 1.8e-12
}

TEST(ChirpRegressor, time_not_increasing_is_refused_and_changes_nothing) {
  Regressor<double> reg(3.0, 1.0, 8);
  for (int k = 0; k < 10; ++k) reg.push(1.0 + k * 1e-3, std::sin(double(k)));
  const double i1 = reg.i1(), i2 = reg.i2(), t = reg.t();
  EXPECT_FALSE(reg.push(t, 0.5));
  EXPECT_FALSE(reg.push(t - 1e-3, 0.5));
  EXPECT_EQ(reg.i1(), i1);
  EXPECT_EQ(reg.i2(), i2);
  EXPECT_EQ(reg.t(), t);
}

}  // namespace

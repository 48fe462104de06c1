// The Cramér-Rao bound of drem/models/chirp/cramer_rao.hpp: against the closed forms of a pure
// sinusoid (n = 1) and against a Monte Carlo of the exact least-squares fit of the chirp, which is
// efficient at high signal-to-noise ratio (its spread reaches the bound).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "chirp_cases.hpp"
#include "drem/models/chirp/cramer_rao.hpp"
#include "drem/sim/chirp.hpp"
#include "drem/sim/noise.hpp"

namespace {

namespace ch = dremlib::chirp;

// The asymptotic bounds of a real sinusoid A sin(w t + phi) from N samples h apart in real white
// noise: var A = 2 sigma^2 / N, var w = 24 sigma^2 / (A^2 h^2 N (N^2 - 1)), and the phase at the
// record's middle 2 sigma^2 / (A^2 N), uncorrelated with w (the Fisher information of each with
// cos^2 and sin^2 averaged to 1/2). The bound on w is that of omega0 for n = 1 whatever the phase
// reference.
TEST(ChirpCramerRao, a_sinusoid_has_the_closed_form_bounds_of_amplitude_and_frequency) {
  const double A = 0.7, w = 2 * 3.14159265358979 * 13.3, sigma = 0.05, rate = 1000;
  const double t0 = 1.0, t_end = 11.0;
  const auto b = ch::cramer_rao_bound(A, w, 1.0, 0.4, sigma, t0, t_end, rate);
  const double N = std::llround((t_end - t0) * rate) + 1, h = 1 / rate;
  EXPECT_NEAR(b(0), std::sqrt(2 * sigma * sigma / N), 1e-3 * b(0));
  EXPECT_NEAR(b(1), std::sqrt(24 * sigma * sigma / (A * A * h * h * N * (N * N - 1))), 1e-3 * b(1));
  // The phase at t = 0 carries the frequency's uncertainty over the 6 s from the record's middle.
  EXPECT_NEAR(b(2), std::hypot(std::sqrt(2 * sigma * sigma / (A * A * N)), 6.0 * b(1)),
              1e-3 * b(2));
}

TEST(ChirpCramerRao, the_bound_scales_with_sigma_and_inversely_with_A_for_the_phase) {
  const auto b1 = ch::cramer_rao_bound(1.5, 2.1, 3.0, 0.0, 0.01, 1.0, 3.0, 1000.0);
  const auto b2 = ch::cramer_rao_bound(1.5, 2.1, 3.0, 0.0, 0.03, 1.0, 3.0, 1000.0);
  const auto b3 = ch::cramer_rao_bound(15.0, 2.1, 3.0, 0.0, 0.01, 1.0, 3.0, 1000.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(b2(i), 3 * b1(i), 1e-12 * b2(i));
  EXPECT_NEAR(b3(0), b1(0), 1e-9 * b1(0));       // A's bound is absolute: independent of A
  EXPECT_NEAR(b3(1), b1(1) / 10, 1e-9 * b1(1));  // omega0 and phi: relative to the noise on A
  EXPECT_NEAR(b3(2), b1(2) / 10, 1e-9 * b1(2));
}

TEST(ChirpCramerRao, too_few_samples_give_nan) {
  ch::ChirpInformation<double> info(1.0, 2.0, 2.0, 0.0);
  EXPECT_TRUE(info.bound(0.1).array().isNaN().all());
  info.add(1.0);
  info.add(1.001);
  EXPECT_TRUE(info.bound(0.1).array().isNaN().all());
}

// The exact least-squares fit of (A, omega0, phi) by Gauss-Newton from the truth, over 400 noise
// seeds: its RMS errors equal the bound to the Monte Carlo's own spread (1/sqrt(2 x 400) = 3.5 %).
TEST(ChirpCramerRao, the_least_squares_fit_over_400_seeds_reaches_the_bound) {
  const dremlib::sim::PowerLawChirp sig{.A = 1.5, .omega0 = 2.1, .n = 3.0, .phi = 0.3};
  const double sigma = 0.05 * sig.A, t0 = 1.0, t_end = 2.5, rate = 2000.0;
  const auto bound =
      ch::cramer_rao_bound(sig.A, sig.omega0, sig.n, sig.phi, sigma, t0, t_end, rate);
  const long count = std::lround((t_end - t0) * rate) + 1;
  std::vector<double> t(static_cast<std::size_t>(count)), clean(t.size()), y(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = t0 + static_cast<double>(k) / rate;
    clean[k] = sig.value(t[k]);
  }
  const int seeds = chirp_test::kSanitized ? 100 : 400;
  Eigen::Array3d sum_sq = Eigen::Array3d::Zero();
  for (int seed = 1; seed <= seeds; ++seed) {
    dremlib::sim::GaussianNoise noise(static_cast<std::uint64_t>(seed));
    for (std::size_t k = 0; k < t.size(); ++k) y[k] = clean[k] + noise(sigma);
    Eigen::Vector3d p(sig.A, sig.omega0, sig.phi);
    for (int it = 0; it < 20; ++it) {
      Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
      Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < t.size(); ++k) {
        const double tau = std::pow(t[k], sig.n), psi = p(1) * tau + p(2);
        const Eigen::Vector3d g(std::sin(psi), p(0) * tau * std::cos(psi), p(0) * std::cos(psi));
        jtj.noalias() += g * g.transpose();
        jtr += g * (y[k] - p(0) * std::sin(psi));
      }
      const Eigen::Vector3d step = jtj.ldlt().solve(jtr);
      p += step;
      if (step.cwiseAbs().maxCoeff() < 1e-14 * (1 + p.cwiseAbs().maxCoeff())) break;
    }
    const Eigen::Vector3d err = p - Eigen::Vector3d(sig.A, sig.omega0, sig.phi);
    sum_sq += err.array().square();
  }
  const Eigen::Array3d rms = (sum_sq / seeds).sqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rms(i) / bound(i), 1.0, chirp_test::kSanitized ? 0.3 : 0.15)
        << "parameter " << i << ": RMS " << rms(i) << " bound " << bound(i);
  }
}

TEST(ChirpCramerRao, float_agrees_with_double) {
  const auto d = ch::cramer_rao_bound(1.5, 2.1, 3.0, 0.0, 0.015, 1.0, 3.0, 1000.0);
  const auto f = ch::cramer_rao_bound(1.5f, 2.1f, 3.0f, 0.0f, 0.015f, 1.0f, 3.0f, 1000.0f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(f(i), d(i), 1e-2 * d(i)) << i;
}

}  // namespace

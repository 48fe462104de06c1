// The mechanical model's error bars (FrictionEstimator::error_bars, DremStage::covariance) against
// the spread of its estimates over seeds of white torque noise, on axes integrated independently
// (sim/axis.hpp), with the model that fits each axis: no bias, so the +-2 sd intervals should
// cover the truth about 95 % of the time and noise_sd should be the noise's sd.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "drem/models/mechanical/mechanical.hpp"
#include "drem/sim/axis.hpp"
#include "drem/sim/noise.hpp"
#include "sanitized.hpp"

namespace {

using dremlib::mechanical::Config;
using dremlib::mechanical::Estimator;
using dremlib::mechanical::Friction;
using dremlib::sim::AxisParameters;
using dremlib::sim::AxisSample;

// Under the sanitizers: 4 seeds of the 1 kHz case, the code paths rather than the figures.
using dremlib::test::kSanitized;

struct BarsCase {
  std::string name;
  AxisParameters axis;
  Friction model = Friction::viscous;
  double rate = 1e3;
  double seconds = 20.0;
  double noise_sd = 1e-2;  // white torque noise [N m] (the torque's amplitude is about 0.1)
  bool measured = false;   // Config::measured() instead of the defaults
};

struct Spread {
  std::vector<double> rms_error, rms_sd, coverage;  // per parameter
  double noise_ratio = 0;                           // mean noise_sd / true sd
  double fit_min = 1e300, fit_max = 0, fit_mean = 0, relative_min = 1e300, relative_max = 0;
  int seeds = 0, with_bars = 0, poor_fits = 0;
};

AxisParameters viscous_axis() {
  AxisParameters p;
  p.f_c = p.f_s = 0.0;
  return p;
}

std::vector<double> truth(const AxisParameters& p, Friction f) {
  if (f == Friction::viscous) return {p.j, p.f_pos, p.tau_L};
  return {p.j, p.f_pos, p.f_c, p.tau_L};
}

template <typename E>
std::vector<double> values(const E& e, Friction f) {
  if (f == Friction::viscous) return {double(e.j), double(e.f), double(e.tau_L)};
  return {double(e.j), double(e.f), double(e.f_c), double(e.tau_L)};
}

Spread spread(const BarsCase& c, int seeds) {
  const auto rec =
      dremlib::sim::simulate_axis(c.axis, dremlib::sim::reversing_torque, c.rate, c.seconds);
  const auto tr = truth(c.axis, c.model);
  const std::size_t n = tr.size();
  Spread s;
  s.rms_error.assign(n, 0.0);
  s.rms_sd.assign(n, 0.0);
  s.coverage.assign(n, 0.0);
  for (int seed = 1; seed <= seeds; ++seed) {
    Config<double> cfg = c.measured ? Config<double>::measured() : Config<double>{};
    cfg.friction = c.model;
    Estimator<double> est(cfg);
    dremlib::sim::GaussianNoise noise(static_cast<std::uint64_t>(seed));
    for (const AxisSample& a : rec) est.update({a.t, a.theta, a.torque + noise(c.noise_sd)});
    const auto v = values(est.estimate(), c.model);
    const auto bars = est.error_bars();
    const auto sd = values(bars, c.model);
    ++s.seeds;
    if (!std::isfinite(bars.noise_sd)) continue;
    ++s.with_bars;
    s.noise_ratio += double(bars.noise_sd) / c.noise_sd;
    s.fit_min = std::min(s.fit_min, double(bars.fit));
    s.fit_max = std::max(s.fit_max, double(bars.fit));
    s.fit_mean += double(bars.fit);
    s.relative_min = std::min(s.relative_min, double(bars.relative_noise));
    s.relative_max = std::max(s.relative_max, double(bars.relative_noise));
    if (!(bars.fit <= dremlib::mechanical::poor_fit)) ++s.poor_fits;
    for (std::size_t i = 0; i < n; ++i) {
      const double err = v[i] - tr[i];
      s.rms_error[i] += err * err;
      s.rms_sd[i] += sd[i] * sd[i];
      s.coverage[i] += std::abs(err) <= 2.0 * sd[i] ? 1.0 : 0.0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    s.rms_error[i] = std::sqrt(s.rms_error[i] / std::max(1, s.with_bars));
    s.rms_sd[i] = std::sqrt(s.rms_sd[i] / std::max(1, s.with_bars));
    s.coverage[i] /= std::max(1, s.with_bars);
  }
  s.noise_ratio /= std::max(1, s.with_bars);
  s.fit_mean /= std::max(1, s.with_bars);
  return s;
}

void check(const BarsCase& c) {
  const int seeds = kSanitized ? 4 : 20;
  const Spread s = spread(c, seeds);
  ASSERT_EQ(s.with_bars, s.seeds) << c.name << ": every seed has error bars at the end";
  std::printf("%-34s noise_sd/sd %.3f fit %.2f [%.2f, %.2f]", c.name.c_str(), s.noise_ratio,
              s.fit_mean, s.fit_min, s.fit_max);
  for (std::size_t i = 0; i < s.rms_error.size(); ++i) {
    std::printf("  [%zu] sd/err %.2f cover %.0f%%", i, s.rms_sd[i] / s.rms_error[i],
                100.0 * s.coverage[i]);
  }
  std::printf("\n");
  // An RMS over 20 seeds is itself uncertain by about 16 %, over 4 by about 35 %.
  const double factor = kSanitized ? 3.0 : 2.0;
  for (std::size_t i = 0; i < s.rms_error.size(); ++i) {
    const double ratio = s.rms_sd[i] / s.rms_error[i];
    EXPECT_GT(ratio, 1.0 / factor) << c.name << " parameter " << i;
    EXPECT_LT(ratio, factor) << c.name << " parameter " << i;
    if (!kSanitized) {
      EXPECT_GE(s.coverage[i], 0.75) << c.name << " parameter " << i;
    }
  }
  EXPECT_NEAR(s.noise_ratio, 1.0, 0.1) << c.name;
  // The model fits: the residual is the torque's noise (fit about 1), no seed warns.
  EXPECT_NEAR(s.fit_mean, 1.0, 0.1) << c.name;
  EXPECT_EQ(s.poor_fits, 0) << c.name << ": false alarms";
}

// 1e-2 N m is a tenth of the torque's amplitude. Noise-free, the defaults leave j 2.7e-4 off at
// 1 kHz (the sampled regression's error, of order h^2) and the Coulomb model's residual is
// 2.8e-3 N m around the reversals: with noise of 1e-3 the first is a bias the sd does not
// describe and the second a third of noise_sd (docs/mechanical.md).
TEST(MechanicalErrorBars, viscous_axis_at_1_khz_match_the_spread_over_seeds) {
  check({"viscous, 1 kHz, 1e-2 N m", viscous_axis(), Friction::viscous, 1e3, 20.0, 1e-2});
}

TEST(MechanicalErrorBars, viscous_axis_at_10_khz_match_the_spread) {
  if (kSanitized) GTEST_SKIP() << "the release build's (10 kHz)";
  check({"viscous, 10 kHz, 1e-2 N m", viscous_axis(), Friction::viscous, 1e4, 20.0, 1e-2});
}

TEST(MechanicalErrorBars, coulomb_axis_with_the_measured_settings_match_the_spread) {
  if (kSanitized) GTEST_SKIP() << "the release build's";
  check({"coulomb, measured(), 1 kHz, 1e-2 N m", AxisParameters{}, Friction::coulomb, 1e3, 20.0,
         1e-2, true});
}

// The viscous model on the coulomb axis: f comes out 47 % high with converged = 1; the residual
// is what the missing f_c sign(theta') leaves, and fit says so on every seed.
TEST(MechanicalErrorBars, fit_flags_the_viscous_model_on_an_axis_with_coulomb_friction) {
  for (const double sd : {1e-2, 1e-3}) {
    const Spread s =
        spread({"viscous model, coulomb axis", AxisParameters{}, Friction::viscous, 1e3, 20.0, sd},
               kSanitized ? 2 : 20);
    std::printf("viscous model on the coulomb axis, noise %.0e: fit %.1f [%.1f, %.1f]\n", sd,
                s.fit_mean, s.fit_min, s.fit_max);
    EXPECT_EQ(s.poor_fits, s.seeds) << sd;
    EXPECT_GT(s.fit_min, 2.0 * dremlib::mechanical::poor_fit) << sd;
    EXPECT_GT(s.relative_min, dremlib::mechanical::fit_floor) << sd;
  }
}

// The coulomb model's own residual around the reversals (2.8e-3 N m on exact data) against noise
// of 1e-3 N m: fit is about 3, but the residual stays below fit_floor of the torque, so the
// right model does not warn.
TEST(MechanicalErrorBars, the_coulomb_models_reversal_residual_stays_under_the_floor) {
  const Spread s = spread({"coulomb, measured(), 1 kHz, 1e-3 N m", AxisParameters{},
                           Friction::coulomb, 1e3, 20.0, 1e-3, true},
                          kSanitized ? 2 : 20);
  std::printf(
      "coulomb model, measured(), noise 1e-3: fit %.2f [%.2f, %.2f], residual %.1f %% of "
      "the torque at most\n",
      s.fit_mean, s.fit_min, s.fit_max, 100.0 * s.relative_max);
  EXPECT_GT(s.fit_min, dremlib::mechanical::poor_fit);
  EXPECT_LT(s.relative_max, dremlib::mechanical::fit_floor);
}

TEST(MechanicalErrorBars, none_before_the_estimate_is_certified_nor_with_the_paper_settings) {
  const auto rec =
      dremlib::sim::simulate_axis(viscous_axis(), dremlib::sim::reversing_torque, 1e3, 2.0);
  Estimator<double> est{Config<double>{}};
  Estimator<double> paper{Config<double>::paper()};
  for (const AxisSample& a : rec) {
    est.update({a.t, a.theta, a.torque});
    paper.update({a.t, a.theta, a.torque});
    if (a.t < 0.3) {  // the automatic start: 15 time constants of beta = 50 rad/s
      EXPECT_TRUE(std::isnan(est.error_bars().j));
      EXPECT_TRUE(std::isnan(est.error_bars().noise_sd));
    }
  }
  EXPECT_TRUE(est.estimate().converged);
  EXPECT_TRUE(std::isfinite(est.error_bars().j));
  EXPECT_TRUE(std::isnan(paper.error_bars().j));
  EXPECT_TRUE(std::isnan(paper.error_bars().noise_sd));
}

}  // namespace

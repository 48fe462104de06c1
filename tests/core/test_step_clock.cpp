// StepClock (signal/step_clock.hpp): the step length of time stamps with their rounding taken out.
// The filters' implied sample instants (the running sum of the returned steps) must stay on the
// stamps to within a few ulps, and uniform sampling must need O(log N) distinct steps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "drem/signal/step_clock.hpp"

namespace {

using dremlib::StepClock;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Runs stamps t_k = t0 + k / rate through a clock; checks the implied instants and counts the
// distinct steps returned.
struct UniformRun {
  double worst_offset_ulps = 0.0;  // max |implied - t_k| / ulp(t_k)
  std::size_t distinct_steps = 0;
  long grids = 0, refits = 0;
};

UniformRun run_uniform(double t0, double rate, long n) {
  StepClock<double> clock;
  std::set<double> steps;
  // The filters' time, t0 + sum of the returned steps, summed with Neumaier's compensation (a
  // plain long double sum of 1e6 steps would itself drift by tens of ulps).
  long double implied = t0, carry = 0.0L;
  UniformRun r;
  double prev = t0;
  for (long k = 1; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) / rate;
    const double h = clock.step(prev, t);
    steps.insert(h);
    const long double sum = implied + h;
    carry += std::abs(implied) >= std::abs(static_cast<long double>(h)) ? (implied - sum) + h
                                                                        : (h - sum) + implied;
    implied = sum;
    const double ulp = std::nextafter(std::abs(t), INFINITY) - std::abs(t);
    r.worst_offset_ulps =
        std::max(r.worst_offset_ulps, static_cast<double>(std::abs(implied + carry - t)) / ulp);
    prev = t;
  }
  r.distinct_steps = steps.size();
  r.grids = clock.grids();
  r.refits = clock.refits();
  return r;
}

TEST(StepClock, UniformStampsGiveFewStepsAndStayOnTheStamps) {
  for (const double rate : {1e3, 1e4, 2e4, 1e5}) {
    for (const double t0 : {0.0, 1.0, 123.456}) {
      const long n = 1000000;
      const UniformRun r = run_uniform(t0, rate, n);
      SCOPED_TRACE(testing::Message() << "rate " << rate << " t0 " << t0);
      EXPECT_EQ(r.grids, 1);
      // Refits happen when the accumulated drift exceeds the tolerance: the mean spacing's error
      // shrinks like 1/n, so at most about log2(n) of them.
      EXPECT_LE(r.refits, 24);
      EXPECT_LE(r.distinct_steps, static_cast<std::size_t>(2 * r.refits + 1));
      // Literal differences would give thousands of distinct steps (the point of the clock).
      EXPECT_LE(r.worst_offset_ulps, 10.0);
    }
  }
}

TEST(StepClock, LiteralDifferencesOfUniformStampsChangeAtMostSamples) {
  // What the clock is for: at 100 kHz the raw difference t_k - t_{k-1} changes from one sample to
  // the next in most of them, and each change would recompute every filter's coefficients.
  long changes = 0;
  double prev = 0.0, h_prev = 0.0;
  for (long k = 1; k <= 100000; ++k) {
    const double t = static_cast<double>(k) / 1e5;
    changes += (t - prev) != h_prev;
    h_prev = t - prev;
    prev = t;
  }
  EXPECT_GT(changes, 10000);
}

TEST(StepClock, AChangeOfRateOrAGapGivesTheTrueStep) {
  StepClock<double> clock;
  double t = 0.0, prev = 0.0;
  for (int k = 0; k < 1000; ++k) {
    prev = t;
    t += 1e-3;
    clock.step(prev, t);
  }
  // A gap of 5 samples: the step is the gap itself.
  prev = t;
  t += 5e-3;
  // (to the stamps' rounding: the step lands the filters' time, within 4 eps t of t - h, on t)
  EXPECT_NEAR(clock.step(prev, t), t - prev, 8 * kEps * t);
  EXPECT_EQ(clock.grids(), 2);
  // A new rate: its first step exact, then the grid of the new rate.
  StepClock<double> c2;
  double a = 0.0;
  for (int k = 0; k < 100; ++k) {
    c2.step(a, a + 1e-3);
    a += 1e-3;
  }
  EXPECT_NEAR(c2.step(a, a + 2e-3), (a + 2e-3) - a, 8 * kEps * a);
  EXPECT_EQ(c2.grids(), 2);
}

TEST(StepClock, IrregularSamplingReturnsEveryDifference) {
  // Jitter far above the stamps' rounding (1e-9 relative, not linear in k): every step is the
  // literal difference, to the rounding of the stamps.
  StepClock<double> clock;
  double prev = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 1e-3 + ((k * k) % 13 - 6) * 1e-12;
    EXPECT_NEAR(clock.step(prev, t), t - prev, 4e-19) << "k = " << k;
    prev = t;
  }
  EXPECT_GT(clock.grids(), 900);
}

TEST(StepClock, FloatStepsFromDoubleStamps) {
  // Float filters with double stamps: one float step for the whole uniform run.
  StepClock<float, double> clock;
  std::set<float> steps;
  double prev = 0.0;
  for (long k = 1; k <= 200000; ++k) {
    const double t = static_cast<double>(k) / 2e4;
    steps.insert(clock.step(prev, t));
    prev = t;
  }
  EXPECT_LE(steps.size(), 3u);
  EXPECT_NEAR(*steps.begin(), 5e-5f, 1e-12f);
}

TEST(StepClock, ResetForgetsTheGrid) {
  StepClock<double> clock;
  clock.step(0.0, 1e-3);
  clock.step(1e-3, 2e-3);
  clock.reset();
  EXPECT_EQ(clock.step(10.0, 10.5), 0.5);
}

}  // namespace

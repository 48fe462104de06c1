// update() in two halves (pmsm::Estimator::update_filters in a drive's interrupt, update_estimate
// in its background loop): run every sample in turn they give update()'s estimate bit for bit
// (with the estimator's own cosine and sine of the electrical angle, or the caller's)
// where stage 2's torque does not carry stage 1's estimates; where it does, the torque lags one
// estimate and the results stay within the figures the tests below state; the background half
// run every N-th sample keeps the estimates' accuracy; and the halves run in two threads at once
// hand over whole samples. In double: the halves in float, bit for bit update() on the recorded
// drive, are the embedded program's (tests/embedded, on the host and on the Cortex-M4F), and
// each scalar's halves take about 55 s of this unit's compile time (docs/testing.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <thread>

#include "drive_cases.hpp"

namespace {

using pmsm_test::Row;

// Every field of the two estimates, bit for bit (NaN equal to NaN of the same pattern).
template <typename E>
::testing::AssertionResult same(const E& a, const E& b) {
  auto bits = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof(x)) == 0; };
  const char* bad = nullptr;
  if (!bits(a.t, b.t)) bad = "t";
  if (!bits(a.R, b.R)) bad = "R";
  if (!bits(a.L, b.L)) bad = "L";
  if (!bits(a.L_d, b.L_d)) bad = "L_d";
  if (!bits(a.L_q, b.L_q)) bad = "L_q";
  if (!bits(a.lambda_m, b.lambda_m)) bad = "lambda_m";
  if (!bits(a.j, b.j)) bad = "j";
  if (!bits(a.f, b.f)) bad = "f";
  if (!bits(a.f_pos, b.f_pos) || !bits(a.f_neg, b.f_neg) || !bits(a.f_c, b.f_c)) bad = "f_*";
  if (!bits(a.tau_L, b.tau_L)) bad = "tau_L";
  if (!bits(a.T_winding, b.T_winding)) bad = "T_winding";
  for (const auto* st : {&a.stage1, &a.stage2}) {
    const auto& o = st == &a.stage1 ? b.stage1 : b.stage2;
    if (!bits(st->w, o.w) || !bits(st->delta, o.delta) || st->active != o.active ||
        st->converged != o.converged || st->skipped != o.skipped) {
      bad = st == &a.stage1 ? "stage1 report" : "stage2 report";
    }
  }
  if (a.status != b.status) bad = "status";
  if (a.rejected != b.rejected) bad = "rejected";
  if (bad) return ::testing::AssertionFailure() << "differ in " << bad << " at t = " << a.t;
  return ::testing::AssertionSuccess();
}

template <typename S>
void halves_give_update_exactly(const dremlib::pmsm::Config<S>& cfg, const pmsm_test::Run& run) {
  dremlib::pmsm::Estimator<S> whole(cfg), split(cfg);
  long compared = 0;
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    auto s = pmsm_test::sample<S>(run.rows[k]);
    if (k == 3000) {  // rejected by both: a sample out of time order and one not finite
      const auto late = dremlib::pmsm::Sample<S>{s.t - 1.0, s.theta, 0, 0, 0, 0};
      whole.update(late);
      EXPECT_EQ(split.update_filters(late), dremlib::SampleStatus::rejected_time);
      auto nan = s;
      nan.u_alpha = std::numeric_limits<S>::quiet_NaN();
      whole.update(nan);
      EXPECT_EQ(split.update_filters(nan), dremlib::SampleStatus::rejected_non_finite);
      EXPECT_EQ(split.update_filters(s, std::numeric_limits<S>::infinity(), S(0)),
                dremlib::SampleStatus::rejected_non_finite);
      whole.update(nan);                      // the same count of rejections
      EXPECT_FALSE(split.update_estimate());  // nothing new handed over
    }
    const auto& a = whole.update(s);
    if (k % 2 == 0) {
      EXPECT_EQ(split.update_filters(s), a.status);
    } else {  // the FOC's cosine and sine of the electrical angle, here the same as the model's
      const S e = S(cfg.pole_pairs) * s.theta;
      EXPECT_EQ(split.update_filters(s, std::cos(e), std::sin(e)), a.status);
    }
    ASSERT_TRUE(split.update_estimate());
    ASSERT_TRUE(same(split.estimate(), a)) << "sample " << k;
    ++compared;
  }
  EXPECT_EQ(split.estimate().rejected, 3);
  EXPECT_TRUE(split.estimate().stage1.converged && split.estimate().stage2.converged);
  EXPECT_EQ(compared, long(run.rows.size()));
}

TEST(PmsmSplit, halves_every_sample_give_update_bit_for_bit_with_the_defaults) {
  const pmsm_test::Run& run = pmsm_test::motor_run(0);  // 1.2 Ohm, 20 kHz, 1 s
  const int pp = run.motor.pole_pairs;
  halves_give_update_exactly(pmsm_test::defaults<double>(pp), run);
  // The asymmetric friction model in stage 2 (its own direction and ridge rows in the halves).
  auto c = pmsm_test::defaults<double>(pp);
  c.stage2.friction = dremlib::mechanical::Friction::asymmetric;
  halves_give_update_exactly(c, run);
}

// The final relative errors of the six estimates and the times of convergence, with update() or
// with the halves, the background half taking every `every`-th sample.
struct Result {
  pmsm_test::Errors final;
  double converged1 = -1, converged2 = -1;
};

template <typename S>
Result run_whole(const dremlib::pmsm::Config<S>& cfg, const pmsm_test::Run& run) {
  dremlib::pmsm::Estimator<S> est(cfg);
  Result r;
  for (const Row& row : run.rows) {
    const auto& e = est.update(pmsm_test::sample<S>(row));
    if (r.converged1 < 0 && e.stage1.converged) r.converged1 = row.t;
    if (r.converged2 < 0 && e.stage2.converged) r.converged2 = row.t;
  }
  r.final = pmsm_test::errors(est.estimate(), run);
  return r;
}

template <typename S>
Result run_split(const dremlib::pmsm::Config<S>& cfg, const pmsm_test::Run& run, int every) {
  dremlib::pmsm::Estimator<S> est(cfg);
  Result r;
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    est.update_filters(pmsm_test::sample<S>(run.rows[k]));
    if ((k + 1) % std::size_t(every) != 0 && k + 1 != run.rows.size()) continue;
    EXPECT_TRUE(est.update_estimate());
    const auto& e = est.estimate();
    EXPECT_EQ(e.t, run.rows[k].t);  // the newest sample, not an older one
    if (r.converged1 < 0 && e.stage1.converged) r.converged1 = e.t;
    if (r.converged2 < 0 && e.stage2.converged) r.converged2 = e.t;
  }
  r.final = pmsm_test::errors(est.estimate(), run);
  return r;
}

void print(const char* what, const Result& r) {
  std::printf("%-34s R %.2e L %.2e lm %.2e j %.2e f %.2e tau_L %.2e; converged %.4f s, %.4f s\n",
              what, r.final.e[0], r.final.e[1], r.final.e[2], r.final.e[3], r.final.e[4],
              r.final.e[5], r.converged1, r.converged2);
}

// Where the torque carries stage 1's estimate (the salient model's, the paper's torque), the
// interrupt half uses the last update_estimate()'s, one sample older than update()'s, and gates
// stage 2 on stage 1's convergence one sample later.
TEST(PmsmSplit, a_torque_that_carries_stage_1_lags_one_estimate_and_keeps_the_accuracy) {
  const pmsm_test::Run& run = pmsm_test::motor_run(0);
  auto salient = pmsm_test::defaults<double>(run.motor.pole_pairs);
  salient.salient = true;
  auto paper_torque = pmsm_test::defaults<double>(run.motor.pole_pairs);
  paper_torque.stage2_torque = dremlib::pmsm::Stage2Torque::estimated_flux;
  const dremlib::pmsm::Config<double> cases[] = {salient, paper_torque};
  for (const auto& cfg : cases) {
    const Result a = run_whole(cfg, run), b = run_split(cfg, run, 1);
    print(cfg.salient ? "salient, update()" : "estimated torque, update()", a);
    print(cfg.salient ? "salient, halves" : "estimated torque, halves", b);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(b.final.e[i], 1.01 * a.final.e[i] + 1e-6) << "estimate " << i;
    }
    EXPECT_NEAR(b.converged1, a.converged1, 1e-9);
    EXPECT_NEAR(b.converged2, a.converged2, 2.0 / run.rate);
  }
}

// The background half every N-th sample: the extension has seen every sample, the estimator
// steps over N samples' time with the newest Delta and Z; the estimates stay as accurate, and
// converge within a few of its steps of update()'s.
TEST(PmsmSplit, the_background_half_every_nth_sample_keeps_the_accuracy) {
  for (int index : {0, 2}) {
    const pmsm_test::Run& run = pmsm_test::motor_run(index);
    const auto cfg = pmsm_test::defaults<double>(run.motor.pole_pairs);
    const Result a = run_whole(cfg, run);
    print("update()", a);
    for (int every : {4, 20}) {
      const Result b = run_split(cfg, run, every);
      char what[48];
      std::snprintf(what, sizeof what, "halves, estimate every %d", every);
      print(what, b);
      for (int i = 0; i < 6; ++i) {
        EXPECT_LE(b.final.e[i], 2.0 * a.final.e[i] + 1e-5)
            << "estimate " << i << ", every " << every;
      }
      ASSERT_GT(b.converged1, 0);
      ASSERT_GT(b.converged2, 0);
      EXPECT_LE(b.converged1, a.converged1 + 0.02);
      EXPECT_LE(b.converged2, a.converged2 + 0.02);
    }
  }
}

// The interrupt half in one thread, the background half in another, at once: each estimate the
// background reads is of one whole sample (its time one of the run's, its stages converged at the
// end as update()'s), and after the writer's last sample the reader gets the last.
TEST(PmsmSplit, the_halves_in_two_threads_hand_over_whole_samples) {
  const pmsm_test::Run& run = pmsm_test::motor_run(0);
  const auto cfg = pmsm_test::defaults<double>(run.motor.pole_pairs);
  dremlib::pmsm::Estimator<double> est(cfg);
  std::atomic<bool> done{false};
  long taken = 0, misplaced = 0;
  std::thread background([&] {
    double t_last = -1;
    for (;;) {
      const bool last = done.load(std::memory_order_acquire);
      if (est.update_estimate()) {
        ++taken;
        const double t = est.estimate().t;
        // A sample's time: k / rate for some k, later than the one before.
        const double k = t * run.rate;
        if (!(t > t_last) || std::abs(k - std::round(k)) > 1e-6) ++misplaced;
        t_last = t;
      } else if (last) {
        break;
      }
    }
  });
  for (const Row& row : run.rows) est.update_filters(pmsm_test::sample<double>(row));
  done.store(true, std::memory_order_release);
  background.join();
  EXPECT_GT(taken, 0);
  EXPECT_EQ(misplaced, 0);
  const auto& e = est.estimate();
  EXPECT_EQ(e.t, run.rows.back().t);
  EXPECT_TRUE(e.stage1.converged && e.stage2.converged);
  const auto err = pmsm_test::errors(e, run);
  const Result a = run_whole(cfg, run);
  std::printf("two threads: %ld of %zu samples taken; R %.2e j %.2e (update(): %.2e, %.2e)\n",
              taken, run.rows.size(), err.e[0], err.e[3], a.final.e[0], a.final.e[3]);
  EXPECT_LE(err.stage1(), 2.0 * a.final.stage1() + 1e-5);
  EXPECT_LE(err.stage2(), 2.0 * a.final.stage2() + 1e-5);
}

}  // namespace

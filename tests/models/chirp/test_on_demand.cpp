// The chirp estimator's recovery on demand (Estimator::update_state, recovered()): the state
// advances as update()'s, and recovered() gives update()'s estimate bit for bit, whether it is
// called at every sample or rarely, with the refinement running, re-anchoring, decorrelation
// and rejected samples among the updates, in double, float, and float with float time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "drem/models/chirp/estimator.hpp"
#include "drem/sim/chirp.hpp"
#include "drem/sim/noise.hpp"

namespace {

template <typename S>
bool same_bits(S a, S b) {
  return std::memcmp(&a, &b, sizeof(S)) == 0;
}

/// Every field of the two estimates equal, floating-point ones bit for bit (NaN included).
template <typename E>
::testing::AssertionResult same_estimates(const E& a, const E& b) {
  const bool floats = same_bits(a.t, b.t) && same_bits(a.A, b.A) && same_bits(a.omega0, b.omega0) &&
                      same_bits(a.phi, b.phi) && same_bits(a.theta(0), b.theta(0)) &&
                      same_bits(a.theta(1), b.theta(1)) && same_bits(a.theta(2), b.theta(2)) &&
                      same_bits(a.anchor, b.anchor) && same_bits(a.delta, b.delta) &&
                      same_bits(a.w, b.w) && same_bits(a.A_sd, b.A_sd) &&
                      same_bits(a.omega0_sd, b.omega0_sd) && same_bits(a.phi_sd, b.phi_sd) &&
                      same_bits(a.noise_sd, b.noise_sd);
  const bool rest = a.settled == b.settled && a.status == b.status && a.samples == b.samples &&
                    a.reanchors == b.reanchors && a.decorrelations == b.decorrelations &&
                    a.refined == b.refined && a.refine_status == b.refine_status &&
                    a.refine_starts == b.refine_starts;
  if (floats && rest) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "A " << a.A << " / " << b.A << ", omega0 " << a.omega0 << " / " << b.omega0 << ", phi "
         << a.phi << " / " << b.phi << ", w " << a.w << " / " << b.w << ", status " << int(a.status)
         << " / " << int(b.status);
}

struct Run {
  long compared = 0;
  bool refined = false;  // the refinement's estimate was published by the end
  long reanchors = 0;
};

/// The paper's chirp with white noise of 1 % of A at 10 kHz from t = 1 s to 9 s, and three
/// rejected samples (a repeated time stamp, a NaN, a time before t0), through update() and
/// through update_state(), recovered() every `every` samples; false at the first difference.
template <typename S, typename Time>
Run compare(const dremlib::chirp::Config<S>& cfg, long every) {
  using Estimator = dremlib::chirp::Estimator<S, Time>;
  Estimator full(cfg), lazy(cfg);
  const dremlib::sim::PowerLawChirp sig{};
  dremlib::sim::GaussianNoise noise(7);
  Run run;
  for (long k = 0; k <= 80000; ++k) {
    const long double tl = 1.0L + static_cast<long double>(k) / 10000.0L;
    typename Estimator::Sample s{Time(tl), S(sig.value(tl) + noise(0.015))};
    if (k == 500) s.t = Time(1.0L + 499.0L / 10000.0L);  // not after the last: rejected
    if (k == 20000) s.y = std::numeric_limits<S>::quiet_NaN();
    if (k == 40000) s.t = Time(0.5);
    const auto& e = full.update(s);
    const dremlib::SampleStatus status = lazy.update_state(s);
    EXPECT_EQ(int(status), int(e.status)) << "at k = " << k;
    if (k % every == every - 1 || k == 500 || k == 20000) {
      const ::testing::AssertionResult same = same_estimates(lazy.recovered(), e);
      EXPECT_TRUE(same) << "at k = " << k;
      if (!same) return run;
      ++run.compared;
    }
  }
  run.refined = full.estimate().refined;
  run.reanchors = long(full.estimate().reanchors);
  return run;
}

template <typename S, typename Time>
void check(long every) {
  dremlib::chirp::Config<S> defaults;  // the refinement on, re-anchoring and decorrelation on
  const Run d = compare<S, Time>(defaults, every);
  EXPECT_GE(d.compared, 80001 / every);
  EXPECT_TRUE(d.refined);
  EXPECT_GT(d.reanchors, 0);
  const Run p = compare<S, Time>(dremlib::chirp::Config<S>::paper(), every);
  EXPECT_GE(p.compared, 80001 / every);
  EXPECT_FALSE(p.refined);
}

TEST(ChirpOnDemand, recovered_at_every_sample_is_update_bit_for_bit) {
  check<double, double>(1);
  check<float, double>(1);
  check<float, float>(1);
}

TEST(ChirpOnDemand, recovered_every_1000th_sample_is_update_there_bit_for_bit) {
  check<double, double>(1000);
  check<float, double>(1000);
  check<float, float>(1000);
}

TEST(ChirpOnDemand, reset_leaves_nothing_to_recover) {
  dremlib::chirp::Estimator<double> lazy, full;
  lazy.update_state({1.0, 0.3});
  lazy.update_state({1.0001, 0.31});
  lazy.reset();
  EXPECT_TRUE(same_estimates(lazy.recovered(), full.estimate()));
}

}  // namespace

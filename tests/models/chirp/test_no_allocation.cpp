// The chirp estimator allocates nothing after construction: operator new is counted over
// updates that include re-anchoring, decorrelation, the refinement and rejected samples, float
// and double, through update() and through update_state() with recovered().
#include <gtest/gtest.h>

#include <cmath>

#include "count_allocations.hpp"
#include "drem/models/chirp/estimator.hpp"

using dremlib::test::g_allocations;

namespace {

/// update(), or update_state() with recovered() every 100th sample (OnDemand).
template <typename S, typename T, bool OnDemand = false>
void updates_do_not_allocate(dremlib::Refine refine = dremlib::Refine::none) {
  dremlib::chirp::Config<S> cfg;
  cfg.reanchor = S(0.5);
  cfg.refine = refine;
  dremlib::chirp::Estimator<S, T> est(cfg);
  const auto take = [&est](T t, S y, int k) {
    if constexpr (OnDemand) {
      est.update_state({t, y});
      if (k % 100 == 0) est.recovered();
    } else {
      est.update({t, y});
    }
  };
  const long before = g_allocations.load();
  for (int k = 0; k < 80000; ++k) {
    const T t = T(1) + T(k) * T(1e-4);
    take(t, S(1.5 * std::sin(2.1 * std::pow(double(t), 3.0))), k);
    if (k == 100) take(t, S(0), k);  // rejected: time not increasing
  }
  if constexpr (OnDemand) est.recovered();
  const bool refined = est.estimate().refined;  // the refinement's steps were among them
  est.reset();
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(est.config().reanchor, S(0));
  EXPECT_EQ(refined, refine == dremlib::Refine::rls);
}

TEST(ChirpNoAllocation, updates_reanchoring_and_decorrelation_allocate_nothing) {
  updates_do_not_allocate<double, double>();
  updates_do_not_allocate<float, float>();
  updates_do_not_allocate<float, double>();
}

TEST(ChirpNoAllocation, the_refinement_allocates_nothing) {
  updates_do_not_allocate<double, double>(dremlib::Refine::rls);
  updates_do_not_allocate<float, double>(dremlib::Refine::rls);
}

TEST(ChirpNoAllocation, recovery_on_demand_allocates_nothing) {
  updates_do_not_allocate<double, double, true>(dremlib::Refine::rls);
  updates_do_not_allocate<float, float, true>();
}

}  // namespace

// The PMSM model allocates nothing after construction: operator new is counted over updates that
// include a varying step length, rejected samples, the start of both stages and reset(), for
// the defaults (surface and salient) and the paper's settings, float and double, by update(), and
// in double by its halves (update_filters, update_estimate; in float the embedded program's link,
// which fails on any reference to the heap, tests/embedded; the mechanical model on its own:
// tests/models/mechanical/test_no_allocation.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "count_allocations.hpp"
#include "drem/models/pmsm/pmsm.hpp"

namespace {

using dremlib::test::allocations_during;

// update() or its halves (update_filters, update_estimate every third sample). Halves is a
// template argument: a runtime flag would instantiate the halves for every scalar the test uses.
template <bool Halves = false, typename S>
void pmsm_updates_do_not_allocate(const dremlib::pmsm::Config<S>& cfg) {
  dremlib::pmsm::Estimator<S> est(cfg);
  ASSERT_TRUE(est.valid());
  long given = 0;
  auto update = [&](const dremlib::pmsm::Sample<S>& s) {
    if constexpr (!Halves) {
      est.update(s);
    } else {
      est.update_filters(s);
      if (++given % 3 == 0) est.update_estimate();
    }
  };
  const long count = allocations_during([&] {
    double t = 0;
    for (int k = 0; k < 60000; ++k) {
      t += k % 997 == 0 ? 2e-5 : 1e-5;  // a varying step recomputes the discretisations
      const double th = 15 * t + 0.1 * std::sin(50 * t);
      const S e = S(5 * th);
      dremlib::pmsm::Sample<S> s{t,
                                 S(th),
                                 S(0.8 * -std::sin(e)),
                                 S(0.8 * std::cos(e)),
                                 S(20 * -std::sin(e + 0.3)),
                                 S(20 * std::cos(e + 0.3))};
      update(s);
      if (k == 100) {
        s.i_alpha = std::numeric_limits<S>::quiet_NaN();
        update(s);                         // rejected: not finite
        update({t - 1.0, 0, 0, 0, 0, 0});  // rejected: time
      }
    }
    est.reset();
    update({0.0, 0, 0, 0, 0, 0});
  });
  EXPECT_EQ(count, 0);
  EXPECT_GT(est.estimate().rejected, -1);
}

TEST(PmsmNoAllocation, updates_allocate_nothing) {
  dremlib::pmsm::Config<double> d;
  d.pole_pairs = 5;
  dremlib::pmsm::Config<float> f;
  f.pole_pairs = 5;
  pmsm_updates_do_not_allocate(d);
  pmsm_updates_do_not_allocate(f);
  pmsm_updates_do_not_allocate(dremlib::pmsm::Config<double>::paper());
  pmsm_updates_do_not_allocate(dremlib::pmsm::Config<float>::paper());
  d.salient = f.salient = true;  // the salient motor's stage 1 and torque
  pmsm_updates_do_not_allocate(d);
  pmsm_updates_do_not_allocate(f);
}

TEST(PmsmNoAllocation, the_halves_allocate_nothing) {
  dremlib::pmsm::Config<double> d;
  d.pole_pairs = 5;
  pmsm_updates_do_not_allocate<true>(d);
  d.salient = true;
  pmsm_updates_do_not_allocate<true>(d);
  pmsm_updates_do_not_allocate<true>(dremlib::pmsm::Config<double>::paper());
}

}  // namespace

// The mechanical model allocates nothing after construction: operator new is counted over
// updates that include a rejected sample, the start of the estimator and reset(), for the
// defaults and the paper's settings, float and double, and for each friction model (the motion
// reverses, so the direction's changes are in the count).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "count_allocations.hpp"
#include "drem/models/mechanical/mechanical.hpp"

namespace {

using dremlib::test::allocations_during;

template <typename S>
void mechanical_updates_do_not_allocate(const dremlib::mechanical::Config<S>& cfg) {
  dremlib::mechanical::Estimator<S> est(cfg);
  const long count = allocations_during([&] {
    for (int k = 0; k < 60000; ++k) {
      const double t = k * 5e-5;
      est.update({t, S(std::fmod(10 * t + std::sin(3 * t), 6.283)), S(0.1 + std::cos(3 * t))});
      if (k == 100) est.update({t, std::numeric_limits<S>::infinity(), S(0)});
    }
    est.reset();
  });
  EXPECT_EQ(count, 0);
}

TEST(MechanicalNoAllocation, updates_allocate_nothing) {
  mechanical_updates_do_not_allocate(dremlib::mechanical::Config<double>{});
  mechanical_updates_do_not_allocate(dremlib::mechanical::Config<float>{});
  mechanical_updates_do_not_allocate(dremlib::mechanical::Config<double>::paper());
}

TEST(MechanicalNoAllocation, friction_models_allocate_nothing) {
  for (auto f :
       {dremlib::mechanical::Friction::coulomb, dremlib::mechanical::Friction::asymmetric}) {
    dremlib::mechanical::Config<double> d;
    d.friction = f;
    mechanical_updates_do_not_allocate(d);
    dremlib::mechanical::Config<float> s;
    s.friction = f;
    mechanical_updates_do_not_allocate(s);
  }
}

}  // namespace

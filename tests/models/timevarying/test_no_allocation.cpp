// The timevarying model's update() allocates nothing: operator new is counted over whole runs of
// the largest configuration (8 generator states and e(0): 9 banks, 9 x 9 mixing by the pivoted
// LU), of the paper's, with variable steps (new coefficients) and rejected samples.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "count_allocations.hpp"
#include "drem/models/timevarying/estimator.hpp"

using dremlib::test::g_allocations;

namespace {

namespace tv = dremlib::timevarying;

template <typename S>
long allocations_in_a_run(const tv::Config<S>& cfg) {
  // Built outside the count, on the heap (the object is ~40 kB): construction may allocate.
  auto est = std::make_unique<tv::Estimator<S>>(cfg);
  EXPECT_TRUE(est->valid());
  const long before = g_allocations.load();
  double t = 0.0;
  double checksum = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const S y = S(std::sin(0.7 * t) + 0.3 * std::cos(2.1 * t));
    const S u = S(1.0 + std::sin(1.3 * t));
    const auto& e = est->update({S(t), y, {y * std::abs(y), u, S(std::cos(t)), S(1)}});
    checksum += double(e.value(0));
    if (k % 700 == 5) est->update({S(t), std::numeric_limits<S>::quiet_NaN(), {}});  // rejected
    if (k == 2000) est->reset();
    t += (k % 100 < 90) ? 1e-3 : 2.5e-3;  // a change of h now and then: new coefficients
  }
  const long used = g_allocations.load() - before;
  EXPECT_TRUE(std::isfinite(checksum));
  return used;
}

template <typename S>
void no_allocation_for_scalar() {
  tv::Config<S> largest;  // 4 + 2 + 1 + 1 = 8 states in 4 parameters, and e(0)
  largest.add(tv::Parameter<S>::polynomial(3))
      .add(tv::Parameter<S>::sinusoid(S(2), false))
      .add(tv::Parameter<S>::exponential(S(-0.5), false))
      .add(tv::Parameter<S>::polynomial(0, dremlib::Hold::zero_order));
  ASSERT_EQ(largest.states(), 8);
  EXPECT_EQ(allocations_in_a_run(largest), 0);
  tv::Config<S> sinus;
  sinus.add(tv::Parameter<S>::sinusoid(S(2))).add(tv::Parameter<S>::polynomial(1));
  EXPECT_EQ(allocations_in_a_run(sinus), 0);
  EXPECT_EQ(allocations_in_a_run(tv::Config<S>::paper()), 0);
  auto normal = tv::Config<S>::paper();
  normal.estimator.set_lambdas({S(1), S(2), S(3), S(4), S(5), S(6)});
  normal.estimator.normalized = true;
  EXPECT_EQ(allocations_in_a_run(normal), 0);
}

TEST(TimeVaryingNoAllocation, update_allocates_nothing_in_double) {
  no_allocation_for_scalar<double>();
}
TEST(TimeVaryingNoAllocation, update_allocates_nothing_in_float) {
  no_allocation_for_scalar<float>();
}

}  // namespace

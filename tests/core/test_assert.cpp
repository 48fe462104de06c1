// DREM_ASSERT (drem/assert.hpp) stops the program on a false condition when assertions are on,
// and a stated precondition (LagChain's l > 0) is checked by it. NDEBUG is undefined before any
// include, so that this file tests the debug behaviour in every build type.
#undef NDEBUG
#undef DREM_NO_ASSERT
#include <gtest/gtest.h>

#include "drem/assert.hpp"
#include "drem/signal/lag_chain.hpp"

namespace {

int evaluations = 0;
bool counted(bool value) {
  ++evaluations;
  return value;
}

TEST(Assert, a_true_condition_is_evaluated_once_and_passes) {
  evaluations = 0;
  DREM_ASSERT(counted(true));
  EXPECT_EQ(evaluations, 1);
}

TEST(AssertDeathTest, a_false_condition_aborts) {
  EXPECT_DEATH(DREM_ASSERT(counted(false)), "");
}

TEST(AssertDeathTest, a_lag_chain_with_a_filter_constant_of_zero_aborts) {
  // A size no other test instantiates: this file's definition is the one linked.
  using Chain = dremlib::LagChain<double, 3, 5>;
  EXPECT_DEATH(
      {
        const Chain bad(0.0, dremlib::Hold::first_order);
        (void)bad;
      },
      "");
  const Chain ok(2.0, dremlib::Hold::first_order);
  EXPECT_EQ(ok.state(1, 0), 0.0);
}

}  // namespace

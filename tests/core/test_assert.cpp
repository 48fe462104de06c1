// DREM_ASSERT (drem/assert.hpp) stops the program on a false condition when assertions are on (a
// build without NDEBUG: the debug and sanitize presets), and a stated precondition (LagChain's
// l > 0) is checked by it. With assertions off (the release preset) the tests of the checks are
// reported skipped, and the condition is not evaluated at all.
#include <gtest/gtest.h>

#include "drem/assert.hpp"
#include "drem/signal/lag_chain.hpp"

namespace {

#if !defined(NDEBUG) && !defined(DREM_NO_ASSERT)
constexpr bool asserts_on = true;
#else
constexpr bool asserts_on = false;
#endif

int evaluations = 0;
[[maybe_unused]] bool counted(bool value) {
  ++evaluations;
  return value;
}

TEST(Assert, a_true_condition_is_evaluated_once_and_passes) {
  if (!asserts_on) GTEST_SKIP() << "assertions are off in this build (NDEBUG)";
  evaluations = 0;
  DREM_ASSERT(counted(true));
  EXPECT_EQ(evaluations, 1);
}

TEST(Assert, with_assertions_off_the_condition_is_not_evaluated) {
  if (asserts_on) GTEST_SKIP() << "assertions are on in this build";
  evaluations = 0;
  DREM_ASSERT(counted(false));
  EXPECT_EQ(evaluations, 0);
}

TEST(AssertDeathTest, a_false_condition_aborts) {
  if (!asserts_on) GTEST_SKIP() << "assertions are off in this build (NDEBUG)";
  EXPECT_DEATH(DREM_ASSERT(counted(false)), "");
}

TEST(AssertDeathTest, a_lag_chain_with_a_filter_constant_of_zero_aborts) {
  if (!asserts_on) GTEST_SKIP() << "assertions are off in this build (NDEBUG)";
  using Chain = dremlib::LagChain<double, 2>;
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

// Unit tests of settled_at (src/cli/settle.hpp): the first time after which the relative error
// stays within the tolerance, found in one pass.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "settle.hpp"

namespace {

using dremcli::SettleTracker;

TEST(CliSettleTracker, settled_at_is_the_start_of_the_last_run_inside_the_tolerance) {
  SettleTracker s(0.01);
  s.add(0.0, 1.0, 0.0);    // 100 %
  s.add(0.1, 1.0, 0.995);  // inside
  s.add(0.2, 1.0, 1.02);   // out again
  s.add(0.3, 1.0, 1.009);  // inside from here on
  s.add(0.4, 1.0, 0.991);
  s.add(0.5, 1.0, 1.0);
  ASSERT_TRUE(s.settled_at().has_value());
  EXPECT_EQ(*s.settled_at(), 0.3);
  EXPECT_EQ(s.last_truth(), 1.0);
  EXPECT_EQ(s.last_estimate(), 1.0);
  EXPECT_EQ(s.last_rel_error(), 0.0);
  EXPECT_EQ(s.rows(), 6u);
}

TEST(CliSettleTracker, never_settled_when_the_last_row_is_outside) {
  SettleTracker s(0.01);
  s.add(0.0, 2.0, 2.0);
  s.add(1.0, 2.0, 2.1);
  EXPECT_FALSE(s.settled_at().has_value());
  EXPECT_NEAR(s.last_rel_error(), 0.05, 1e-15);
}

TEST(CliSettleTracker, settled_from_the_first_row_when_always_inside) {
  SettleTracker s(0.01);
  for (int k = 0; k < 5; ++k) s.add(0.5 + k, -3.0, -3.0 * (1 + 0.001 * k));
  EXPECT_EQ(*s.settled_at(), 0.5);
}

TEST(CliSettleTracker, no_rows_means_not_settled) {
  SettleTracker s;
  EXPECT_FALSE(s.settled_at().has_value());
  EXPECT_TRUE(std::isnan(s.last_rel_error()));
}

TEST(CliSettleTracker, a_non_finite_estimate_is_outside) {
  SettleTracker s(0.01);
  s.add(0.0, 1.0, 1.0);
  s.add(1.0, 1.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(s.settled_at().has_value());
  EXPECT_TRUE(std::isinf(s.last_rel_error()));
}

TEST(CliSettleTracker, a_zero_truth_needs_a_scale) {
  SettleTracker plain(0.01);
  plain.add(0.0, 0.0, 1e-9);
  EXPECT_FALSE(plain.settled_at().has_value());
  plain.add(1.0, 0.0, 0.0);
  EXPECT_EQ(*plain.settled_at(), 1.0);

  SettleTracker scaled(0.01, 2.0);  // |error| / 2
  scaled.add(0.0, 0.0, 0.03);
  EXPECT_FALSE(scaled.settled_at().has_value());
  scaled.add(1.0, 0.0, 0.019);
  EXPECT_EQ(*scaled.settled_at(), 1.0);
  EXPECT_NEAR(scaled.last_rel_error(), 0.0095, 1e-15);
}

}  // namespace

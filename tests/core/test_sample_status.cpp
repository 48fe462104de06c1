// The one SampleStatus of every model (estimator/sample_status.hpp): which states are taken, and
// that every state has its own text.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "drem/estimator/sample_status.hpp"

namespace {

using dremlib::SampleStatus;

constexpr SampleStatus all[] = {SampleStatus::first,
                                SampleStatus::accepted,
                                SampleStatus::out_of_range,
                                SampleStatus::rejected_non_finite,
                                SampleStatus::rejected_before_t0,
                                SampleStatus::rejected_time,
                                SampleStatus::invalid_config};

TEST(SampleStatus, taken_is_true_for_first_accepted_and_out_of_range_only) {
  for (const SampleStatus s : all) {
    const bool expected =
        s == SampleStatus::first || s == SampleStatus::accepted || s == SampleStatus::out_of_range;
    EXPECT_EQ(dremlib::taken(s), expected) << dremlib::to_string(s);
  }
}

TEST(SampleStatus, every_state_has_its_own_text) {
  std::set<std::string> texts;
  for (const SampleStatus s : all) texts.insert(dremlib::to_string(s));
  EXPECT_EQ(texts.size(), std::size(all));
  EXPECT_EQ(texts.count("unknown"), 0u);
}

}  // namespace

// timevarying::Config::validate(): every bad value is reported under the key the drem command
// uses for it, and an estimator built from a bad configuration takes no sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "drem/models/timevarying/estimator.hpp"

namespace {

namespace tv = dremlib::timevarying;

template <typename S>
class TimeVaryingConfig : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TimeVaryingConfig, Scalars);

/// A problem's field: "scope.key" ("estimator.lambdas", "parameter.1.omega"), or the key.
std::string field(const dremlib::Problem& item) {
  return (item.scope ? std::string(item.scope) + "." : std::string()) + item.key;
}

/// Whether the problems include one under key whose message contains `words`.
bool has(const dremlib::Problems& p, const char* key, const char* words = "") {
  for (const auto& item : p) {
    if (field(item) == key && std::strstr(item.message, words) != nullptr) return true;
  }
  return false;
}

std::string dump(const dremlib::Problems& p) {
  std::string s;
  for (const auto& item : p) s += field(item) + ": " + item.message + "\n";
  return s;
}

template <typename S>
tv::Config<S> two_lines() {  // a and b linear in t: q = 4 generator states
  tv::Config<S> c;
  c.add(tv::Parameter<S>::polynomial(1)).add(tv::Parameter<S>::polynomial(1));
  return c;
}

TYPED_TEST(TimeVaryingConfig, defaults_and_the_paper_preset_are_valid) {
  using S = TypeParam;
  EXPECT_TRUE(two_lines<S>().validate().ok()) << dump(two_lines<S>().validate());
  EXPECT_TRUE(tv::Config<S>::paper().validate().ok());
  const auto paper = tv::Settings<S>::paper();
  EXPECT_EQ(paper.gamma, S(1000));
  EXPECT_EQ(paper.rho, S(1));
  EXPECT_FALSE(paper.normalized);
  EXPECT_EQ(paper.extension, tv::Extension::none);
  EXPECT_FALSE(paper.initial_error);
  EXPECT_EQ(tv::Config<S>::paper().banks(), 4);  // lambdas 1..4 by default
  EXPECT_EQ(tv::Config<S>::paper().lambda(3), S(4));
  EXPECT_EQ(two_lines<S>().unknowns(), 5);  // q = 4 and e(0) by default
}

TYPED_TEST(TimeVaryingConfig, sinusoid_without_frequency_names_its_omega_key) {
  using S = TypeParam;
  auto c = two_lines<S>();
  c.parameter[1] = tv::Parameter<S>{};
  c.parameter[1].generator = dremlib::GeneratorKind::sinusoid;  // omega left out
  const auto p = c.validate();
  EXPECT_TRUE(has(p, "parameter.1.omega", "frequency")) << dump(p);
  c.parameter[1].omega = S(-2);
  EXPECT_TRUE(has(c.validate(), "parameter.1.omega", "> 0")) << dump(c.validate());
  c.parameter[1].omega = S(2);
  EXPECT_TRUE(c.validate().ok()) << dump(c.validate());
}

TYPED_TEST(TimeVaryingConfig, exponential_without_rate_names_its_rate_key) {
  using S = TypeParam;
  auto c = two_lines<S>();
  c.parameter[0] = tv::Parameter<S>{};
  c.parameter[0].generator = dremlib::GeneratorKind::exponential;
  EXPECT_TRUE(has(c.validate(), "parameter.0.rate", "rate")) << dump(c.validate());
  c.parameter[0].rate = std::numeric_limits<S>::infinity();
  EXPECT_TRUE(has(c.validate(), "parameter.0.rate", "finite"));
  c.parameter[0].rate = S(-0.5);
  EXPECT_TRUE(c.validate().ok());
}

TYPED_TEST(TimeVaryingConfig, negative_degree_names_its_degree_key) {
  using S = TypeParam;
  auto c = two_lines<S>();
  c.parameter[0].degree = -1;
  const auto p = c.validate();
  EXPECT_TRUE(has(p, "parameter.0.degree", "0 or more")) << dump(p);
  EXPECT_FALSE(has(p, "parameter.1.degree"));
}

TYPED_TEST(TimeVaryingConfig, fewer_lambdas_than_unknowns_names_the_lambdas_key) {
  using S = TypeParam;
  auto paper = tv::Config<S>::paper();  // q = 4 unknowns
  paper.estimator.set_lambdas({S(1), S(2), S(3)});
  EXPECT_TRUE(has(paper.validate(), "estimator.lambdas", "fewer")) << dump(paper.validate());
  paper.estimator.set_lambdas({S(1), S(2), S(3), S(4)});
  EXPECT_TRUE(paper.validate().ok());
  auto c = two_lines<S>();  // q = 4 and e(0): five unknowns
  c.estimator.set_lambdas({S(1), S(2), S(3), S(4)});
  EXPECT_TRUE(has(c.validate(), "estimator.lambdas", "fewer")) << dump(c.validate());
}

TYPED_TEST(TimeVaryingConfig, duplicate_or_nonpositive_lambdas_name_the_lambdas_key) {
  using S = TypeParam;
  auto c = tv::Config<S>::paper();
  c.estimator.set_lambdas({S(1), S(2), S(2), S(4)});
  EXPECT_TRUE(has(c.validate(), "estimator.lambdas", "distinct")) << dump(c.validate());
  c.estimator.set_lambdas({S(1), S(0), S(3), S(4)});
  EXPECT_TRUE(has(c.validate(), "estimator.lambdas", "> 0"));
  c.estimator.set_lambdas({S(1), S(2), S(3), std::numeric_limits<S>::quiet_NaN()});
  EXPECT_TRUE(has(c.validate(), "estimator.lambdas", "finite"));
  c.estimator.set_lambdas({S(1), S(2), S(3), S(4), S(5), S(6), S(7), S(8), S(9), S(10)});
  EXPECT_TRUE(has(c.validate(), "estimator.lambdas", "more filter constants"));
}

TYPED_TEST(TimeVaryingConfig, estimator_settings_are_checked_not_clamped) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  auto c = two_lines<S>();
  c.estimator.gamma = S(0);
  c.estimator.rho = S(1.5);
  c.estimator.forgetting = S(-1);
  c.estimator.peak_decay = nan;
  const auto p = c.validate();
  EXPECT_TRUE(has(p, "estimator.gamma")) << dump(p);
  EXPECT_TRUE(has(p, "estimator.rho"));
  EXPECT_TRUE(has(p, "estimator.forgetting"));
  EXPECT_TRUE(has(p, "estimator.peak_decay"));
  EXPECT_EQ(p.size(), 4u);
  c = two_lines<S>();
  c.estimator.rho = S(0);
  EXPECT_TRUE(has(c.validate(), "estimator.rho"));
  c.estimator.rho = S(1);
  EXPECT_TRUE(c.validate().ok());
}

TYPED_TEST(TimeVaryingConfig, prior_must_have_one_finite_value_per_state) {
  using S = TypeParam;
  auto c = two_lines<S>();
  c.estimator.set_prior({S(1), S(2), S(3)});
  EXPECT_TRUE(has(c.validate(), "estimator.prior", "one value per"));
  c.estimator.set_prior({S(1), S(2), S(3), std::numeric_limits<S>::infinity()});
  EXPECT_TRUE(has(c.validate(), "estimator.prior", "finite"));
  c.estimator.set_prior({S(1), S(2), S(3), S(4)});
  EXPECT_TRUE(c.validate().ok());
}

TYPED_TEST(TimeVaryingConfig, parameter_counts_beyond_the_capacities_are_reported) {
  using S = TypeParam;
  tv::Config<S> none;
  EXPECT_TRUE(has(none.validate(), "parameter", "at least one"));
  tv::Config<S> five;
  for (int k = 0; k < 5; ++k) five.add(tv::Parameter<S>::polynomial(0));
  EXPECT_TRUE(has(five.validate(), "parameter", "max_parameters"));
  tv::Config<S> big;  // 5 + 4 = 9 generator states > max_states = 8
  big.add(tv::Parameter<S>::polynomial(4)).add(tv::Parameter<S>::polynomial(3));
  EXPECT_TRUE(has(big.validate(), "parameter", "max_states"));
  tv::Config<S> full;  // 8 states and e(0): the largest model, lambdas 1..9
  full.add(tv::Parameter<S>::polynomial(4)).add(tv::Parameter<S>::polynomial(2));
  EXPECT_TRUE(full.validate().ok()) << dump(full.validate());
  EXPECT_EQ(full.banks(), 9);
}

TYPED_TEST(TimeVaryingConfig, estimator_from_a_bad_config_takes_no_sample) {
  using S = TypeParam;
  auto c = two_lines<S>();
  c.parameter[0].degree = -3;
  tv::Estimator<S> est(c);
  EXPECT_FALSE(est.valid());
  EXPECT_TRUE(has(est.problems(), "parameter.0.degree"));
  EXPECT_FALSE(est.update({S(0), S(1), {S(1), S(1)}}).accepted);
  EXPECT_FALSE(est.update({S(0.1), S(1), {S(1), S(1)}}).accepted);
}

}  // namespace

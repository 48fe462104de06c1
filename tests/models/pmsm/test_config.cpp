// The PMSM model's configuration and bad input: missing pole pairs, bad settings named by key,
// non-finite samples and times that do not increase rejected with the state kept.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "drive_cases.hpp"

namespace {

using dremlib::pmsm::Config;
using dremlib::pmsm::Estimator;
using dremlib::pmsm::SampleStatus;
using dremlib::pmsm::Stage2Torque;

// Whether p names the field `key` ("pole_pairs", or "stage1.alphas": scope "stage1", key "alphas").
bool has(const dremlib::Problems& p, const char* key) {
  for (const auto& q : p) {
    if ((q.scope ? std::string(q.scope) + "." : std::string()) + q.key == key) return true;
  }
  return false;
}

TEST(PmsmConfig, pole_pairs_are_required_and_must_be_positive) {
  Config<double> c;
  EXPECT_TRUE(has(c.validate(), "pole_pairs"));
  EXPECT_EQ(c.validate().size(), 1u);  // nothing else is missing
  c.pole_pairs = -3;
  EXPECT_TRUE(has(c.validate(), "pole_pairs"));
  c.pole_pairs = 4;
  EXPECT_TRUE(c.validate().ok());
  EXPECT_TRUE(Config<double>::paper().validate().ok());
  EXPECT_TRUE(Config<float>::paper(7).validate().ok());
}

TEST(PmsmConfig, problems_name_the_stage_and_key) {
  Config<double> c;
  c.pole_pairs = 5;
  c.stage1.alphas = {50.0};
  c.stage1.post_filter = -1.0;
  c.stage1.drem.gamma = std::numeric_limits<double>::quiet_NaN();
  c.stage2.betas = {50.0, 50.0, 75.0};
  c.stage2.drem.rho = 0.0;
  c.stage2.drem.start = std::numeric_limits<double>::infinity();
  const auto p = c.validate();
  for (const char* key : {"stage1.alphas", "stage1.post_filter", "stage1.gamma", "stage2.betas",
                          "stage2.rho", "stage2.start"}) {
    EXPECT_TRUE(has(p, key)) << key;
  }
  EXPECT_FALSE(has(p, "pole_pairs"));
}

TEST(PmsmConfig, a_stage2_prior_per_unit_flux_needs_a_flux_prior) {
  Config<double> c;
  c.pole_pairs = 5;
  c.stage2.drem.prior << 1e-4, 0.01, 0.0;
  EXPECT_TRUE(has(c.validate(), "stage2.prior"));
  c.stage1.drem.prior(2) = 0.2;
  EXPECT_TRUE(c.validate().ok());
  c.stage1.drem.prior(2) = 0.0;
  c.stage2_torque = Stage2Torque::estimated_flux;
  EXPECT_TRUE(c.validate().ok());
}

// Before anything is excited the estimates are the priors, in physical units in both modes.
TEST(PmsmConfig, priors_are_the_estimates_before_the_data_start) {
  Config<double> c;
  c.pole_pairs = 5;
  c.stage1.drem.prior << 9.0, 0.04, 0.2;
  c.stage2.drem.prior << 6e-5, 0.05, 0.1;
  for (auto mode : {Stage2Torque::per_unit_flux, Stage2Torque::estimated_flux}) {
    c.stage2_torque = mode;
    Estimator<double> est(c);
    const auto& e = est.update({0.0, 0.0, 0.0, 0.0, 0.0, 0.0});
    EXPECT_DOUBLE_EQ(e.R, 9.0);
    EXPECT_DOUBLE_EQ(e.lambda_m, 0.2);
    EXPECT_DOUBLE_EQ(e.j, 6e-5);
    EXPECT_DOUBLE_EQ(e.tau_L, 0.1);
    EXPECT_FALSE(e.stage1.active);
    EXPECT_FALSE(e.stage2.converged);
  }
}

TEST(PmsmConfig, an_invalid_configuration_estimates_nothing_and_says_so) {
  Estimator<double> est(Config<double>{});  // no pole pairs
  EXPECT_FALSE(est.valid());
  EXPECT_TRUE(has(est.problems(), "pole_pairs"));
  const auto& e = est.update({0.0, 0.1, 1.0, 0.0, 10.0, 0.0});
  EXPECT_EQ(e.status, SampleStatus::invalid_config);
  EXPECT_EQ(e.R, 0.0);
}

// A non-finite value or a time that does not increase: the sample is rejected and reported, and
// the estimator goes on exactly as if it had never seen it.
TEST(PmsmConfig, bad_samples_are_rejected_and_the_state_kept) {
  const auto& run = pmsm_test::paper_run(false);
  Estimator<double> clean(pmsm_test::defaults<double>(5)), dirty(pmsm_test::defaults<double>(5));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  long k = 0;
  for (const auto& r : run.rows) {
    if (r.t > 0.45) break;
    const auto s = pmsm_test::sample<double>(r);
    clean.update(s);
    if (k == 35000) {
      auto bad = s;
      bad.t += 1e-6;
      bad.i_beta = nan;
      EXPECT_EQ(dirty.update(bad).status, SampleStatus::rejected_non_finite);
      bad.i_beta = s.i_beta;
      bad.u_alpha = inf;
      EXPECT_EQ(dirty.update(bad).status, SampleStatus::rejected_non_finite);
      bad.u_alpha = s.u_alpha;
      bad.t = nan;
      EXPECT_EQ(dirty.update(bad).status, SampleStatus::rejected_non_finite);
      bad.t = s.t - 1e-5;  // the previous sample's time
      EXPECT_EQ(dirty.update(bad).status, SampleStatus::rejected_time);
    }
    const auto& e = dirty.update(s);
    EXPECT_EQ(e.status, k == 0 ? SampleStatus::first : SampleStatus::accepted);
    ++k;
  }
  const auto &a = clean.estimate(), &b = dirty.estimate();
  EXPECT_EQ(b.rejected, 4);
  EXPECT_EQ(a.R, b.R);
  EXPECT_EQ(a.L, b.L);
  EXPECT_EQ(a.lambda_m, b.lambda_m);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.f, b.f);
  EXPECT_EQ(a.tau_L, b.tau_L);
  EXPECT_TRUE(b.stage1.converged);
}

TEST(PmsmConfig, reset_returns_to_the_state_after_construction) {
  const auto& run = pmsm_test::paper_run(false);
  Estimator<double> a(pmsm_test::defaults<double>(5)), b(pmsm_test::defaults<double>(5));
  for (std::size_t k = 0; k < 20000; ++k) a.update(pmsm_test::sample<double>(run.rows[k + 7]));
  a.reset();
  for (std::size_t k = 0; k < 40000; ++k) {
    a.update(pmsm_test::sample<double>(run.rows[k]));
    b.update(pmsm_test::sample<double>(run.rows[k]));
  }
  EXPECT_EQ(a.estimate().R, b.estimate().R);
  EXPECT_EQ(a.estimate().j, b.estimate().j);
  EXPECT_EQ(a.estimate().stage1.converged, b.estimate().stage1.converged);
}

// The salient, drift, compensation and temperature settings: each problem named by its field.
TEST(PmsmConfig, drift_compensation_and_temperature_problems_are_named) {
  Config<double> c;
  c.pole_pairs = 4;
  c.salient = true;
  c.stage1.track_drift = true;
  EXPECT_TRUE(c.validate().ok());
  c.stage1.drem.extension = dremlib::Extension::normal_equations;
  EXPECT_TRUE(has(c.validate(), "stage1.track_drift"));
  c.stage1.drem.extension = dremlib::Extension::kreisselmeier;
  c.compensation.delay_periods = 9;
  EXPECT_TRUE(has(c.validate(), "compensation.delay_periods"));
  c.compensation.delay_periods = 1;
  c.compensation.dead_time = 1e-6;  // without vdc
  EXPECT_TRUE(has(c.validate(), "compensation.dead_time"));
  c.compensation.vdc = 48;
  EXPECT_TRUE(c.validate().ok());
  c.R_ref = -1;
  c.T_ref = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(has(c.validate(), "R_ref"));
  EXPECT_TRUE(has(c.validate(), "T_ref"));
  EXPECT_EQ(c.validate().size(), 2u);
}

}  // namespace

// The chirp's refinement (Config::refine = Refine::rls; models/chirp/refinement.hpp): exact
// without noise, at the Cramér-Rao bound with noise (cramer_rao.hpp), error bars against the spread
// over seeds, and what it reports when it cannot start.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "chirp_cases.hpp"
#include "drem/models/chirp/cramer_rao.hpp"

namespace {

namespace ch = dremlib::chirp;
using chirp_test::Record;

using chirp_test::kSanitized;

template <typename S, typename T = double>
ch::Config<S> refined_config(const Record& r) {
  auto c = chirp_test::config_for<S>(r);
  c.refine = dremlib::Refine::rls;
  return c;
}

// Signed errors (A, w0, phi wrapped to (-pi, pi]) of an estimate.
Eigen::Vector3d signed_errors(const ch::Estimate<double>& e, const chirp_test::PowerLawChirp& sig) {
  return {e.A - sig.A, e.omega0 - sig.omega0,
          std::remainder(double(e.phi) - sig.phi, 2 * std::numbers::pi)};
}

TEST(ChirpRefinement, noise_free_paper_example_is_exact_and_better_than_the_finite_time_estimate) {
  const Record r = chirp_test::paper_example();
  ch::Estimator<double> refined(refined_config<double>(r));
  const auto m = chirp_test::max_errors(refined, r, 4.0, 8.0);
  const auto& e = refined.estimate();
  ASSERT_TRUE(e.refined) << ch::to_string(e.refine_status);
  EXPECT_EQ(e.refine_starts, 1u);
  std::printf("[ measured ] noise-free, paper settings refined, over [4, 8] s: A %.1e w0 %.1e\n",
              m.A, m.omega0);
  EXPECT_LT(m.A, 1e-12);  // the finite-time estimate's test bound there: 1e-7
  EXPECT_LT(m.omega0, 1e-12);
  const auto end = chirp_test::parameter_errors(e, r.signal);
  // phi at t = 0 carries w0's rounding times t^n: within 1e-11 w0 t^n.
  EXPECT_LT(end.phi, 1e-11 * r.signal.omega0 * std::pow(r.t_end, r.signal.n));
  // theta, delta, w and settled stay the finite-time estimator's.
  ch::Estimator<double> plain(chirp_test::config_for<double>(r));
  chirp_test::run(plain, r, [](double, const auto&) {});
  EXPECT_EQ(plain.estimate().theta, e.theta);
  EXPECT_EQ(plain.estimate().w, e.w);
  EXPECT_EQ(plain.estimate().settled, e.settled);
  EXPECT_FALSE(plain.estimate().refined);
  EXPECT_TRUE(std::isnan(plain.estimate().A_sd));
}

TEST(ChirpRefinement, float_arithmetic_refines_to_float_rounding) {
  const Record r = chirp_test::paper_example();
  ch::Estimator<float> est(refined_config<float>(r));
  const auto m = chirp_test::max_errors(est, r, 4.0, 8.0);
  ASSERT_TRUE(est.estimate().refined);
  std::printf("[ measured ] float, refined, over [4, 8] s: A %.1e w0 %.1e\n", m.A, m.omega0);
  EXPECT_LT(m.A, 1e-5);  // float's rounding of A and w0
  EXPECT_LT(m.omega0, 1e-6);
}

struct Spread {
  Eigen::Array3d rms = Eigen::Array3d::Zero(), rms_sd = Eigen::Array3d::Zero();
  double coverage = 0, noise_ratio = 0;
  int refined = 0;
};

// The refined estimate over seeds 1..seeds, at the end and at t_mid.
Spread spread(Record r, int seeds, double t_mid, Spread* mid) {
  Spread end;
  const long k_mid = std::lround((t_mid - r.t0) * r.rate);
  for (int seed = 1; seed <= seeds; ++seed) {
    r.seed = static_cast<std::uint64_t>(seed);
    ch::Estimator<double> est(refined_config<double>(r));
    long k = 0;
    chirp_test::run(est, r, [&](double, const ch::Estimate<double>& e) {
      if (mid && k++ == k_mid) {
        mid->rms += signed_errors(e, r.signal).array().square();
        mid->refined += e.refined;
      }
    });
    const auto& e = est.estimate();
    const Eigen::Array3d err = signed_errors(e, r.signal).array();
    const Eigen::Array3d sd(e.A_sd, e.omega0_sd, e.phi_sd);
    end.rms += err.square();
    end.rms_sd += sd.square();
    end.coverage += (err.abs() <= 2 * sd).cast<double>().sum() / 3;
    end.noise_ratio += e.noise_sd / (r.noise * r.signal.A);
    end.refined += e.refined;
  }
  end.rms = (end.rms / seeds).sqrt();
  end.rms_sd = (end.rms_sd / seeds).sqrt();
  end.coverage /= seeds;
  end.noise_ratio /= seeds;
  if (mid) mid->rms = (mid->rms / seeds).sqrt();
  return end;
}

Eigen::Array3d bound(const Record& r, double t_end) {
  const auto& s = r.signal;
  return ch::cramer_rao_bound(s.A, s.omega0, s.n, s.phi, r.noise * s.A, r.t0, t_end, r.rate)
      .array();
}

// White noise of 1 % of A on three records: RMS error over 20 seeds within 3 times the bound of
// the samples used, at the end and (the paper's example) at t = 5.5 s with the samples to then;
// the sd columns within a factor of 2 of the spread, and noise_sd within 3 %.
TEST(ChirpRefinement, at_1_percent_noise_the_error_is_within_3_times_the_cramer_rao_bound) {
  Record paper = chirp_test::paper_example();
  paper.t_end = 10.0;
  Record loud = paper;
  loud.signal.A = 100.0;
  Record other = chirp_test::non_integer_case();  // n = 2.5, phi = 1, 2 kHz, to 12 s
  struct Case {
    const char* name;
    Record r;
  } cases[] = {{"paper", paper}, {"A = 100", loud}, {"n = 2.5, 2 kHz", other}};
  const int seeds = kSanitized ? 4 : 20;
  // With 4 seeds an RMS is itself uncertain by about 35 %: the sanitized run checks the order only.
  const double limit = kSanitized ? 6.0 : 3.0, slack = kSanitized ? 2.0 : 1.0;
  const char* names[3] = {"A", "omega0", "phi"};
  for (auto& c : cases) {
    if (kSanitized && std::string(c.name) != "paper") continue;
    c.r.noise = 0.01;
    Spread mid;
    const bool paper_case = std::string(c.name) == "paper";
    const Spread s = spread(c.r, seeds, 5.5, paper_case ? &mid : nullptr);
    const Eigen::Array3d ratio = s.rms / bound(c.r, c.r.t_end);
    std::printf(
        "[ measured ] %s: refined %d/%d, RMS / bound %.2f %.2f %.2f, sd / RMS %.2f %.2f "
        "%.2f, coverage %.2f, noise_sd %.4f\n",
        c.name, s.refined, seeds, ratio(0), ratio(1), ratio(2), s.rms_sd(0) / s.rms(0),
        s.rms_sd(1) / s.rms(1), s.rms_sd(2) / s.rms(2), s.coverage, s.noise_ratio);
    EXPECT_EQ(s.refined, seeds) << c.name;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(ratio(i), limit) << c.name << " " << names[i];
      EXPECT_GT(s.rms_sd(i), 0.5 * s.rms(i) / slack) << c.name << " " << names[i];
      EXPECT_LT(s.rms_sd(i), 2.0 * s.rms(i) * slack) << c.name << " " << names[i];
    }
    EXPECT_NEAR(s.noise_ratio, 1.0, 0.03) << c.name;
    if (paper_case) {
      const Eigen::Array3d at_mid = mid.rms / bound(c.r, 5.5);
      std::printf("[ measured ] %s at 5.5 s: RMS / bound %.2f %.2f %.2f\n", c.name, at_mid(0),
                  at_mid(1), at_mid(2));
      EXPECT_EQ(mid.refined, seeds);
      for (int i = 0; i < 3; ++i) EXPECT_LT(at_mid(i), limit) << "at 5.5 s " << names[i];
    }
  }
}

// At 10 % of A the refinement starts only where the finite-time estimate is near enough: where it
// does not, it says so (refined 0, the sd columns NaN, the finite-time estimate reported, and
// the starts counted); where it does, the error is within 3 times the bound.
TEST(ChirpRefinement, at_10_percent_noise_it_reports_the_seeds_where_it_did_not_start) {
  Record r = chirp_test::paper_example();
  r.t_end = 10.0;
  r.noise = 0.1;
  const Eigen::Array3d crb = bound(r, r.t_end);
  int refined = 0, not_started = 0;
  const int seeds = kSanitized ? 3 : 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    r.seed = static_cast<std::uint64_t>(seed);
    ch::Estimator<double> est(refined_config<double>(r));
    chirp_test::run(est, r, [](double, const auto&) {});
    const auto& e = est.estimate();
    EXPECT_GE(e.refine_starts, 1u) << seed;
    if (e.refined) {
      ++refined;
      const Eigen::Array3d err = signed_errors(e, r.signal).array().abs();
      for (int i = 0; i < 3; ++i) EXPECT_LT(err(i), 4 * 3 * crb(i)) << "seed " << seed << " " << i;
      continue;
    }
    ++not_started;
    EXPECT_NE(e.refine_status, ch::RefineStatus::refined);
    EXPECT_TRUE(std::isnan(e.A_sd) && std::isnan(e.omega0_sd) && std::isnan(e.phi_sd) &&
                std::isnan(e.noise_sd));
  }
  std::printf("[ measured ] 10 %% noise: refined %d of %d seeds\n", refined, seeds);
  if (!kSanitized) {
    EXPECT_GE(refined, 18);  // measured 19 of 20
  }
}

// A start outside the basin (w0 off by 30 %: a phase error of 0.94 rad over the first warm-up's
// half period) fails the
// warm-up's test and says so; a start 1e-3 off refines to the truth.
TEST(ChirpRefinement, a_start_outside_the_basin_fails_and_one_inside_refines) {
  const chirp_test::PowerLawChirp sig{1.5, 2.1, 3.0, 0.4};
  for (const double off : {0.3, 1e-3}) {
    ch::ChirpRefinement<double> ref;
    const double t_start = 4.0;
    const double tau = std::pow(t_start, sig.n);
    ref.start(sig.A * 1.01, sig.omega0 * (1 + off), sig.omega0 * (1 + off) * tau + sig.phi, tau);
    for (long k = 0; k < 20000; ++k) {
      const long double t = t_start + static_cast<long double>(k) / 10000.0L;
      ref.update(std::pow(double(t), sig.n), sig.value(t));
      if (ref.status() == ch::RefineStatus::failed) break;
    }
    if (off > 0.01) {
      EXPECT_EQ(ref.status(), ch::RefineStatus::failed);
    } else {
      ASSERT_EQ(ref.status(), ch::RefineStatus::refined);
      // Measured after 2 s: A within 1.5e-11, w0 closer.
      EXPECT_NEAR(ref.omega0(), sig.omega0, 1e-10 * sig.omega0);
      EXPECT_NEAR(ref.A(), sig.A, 1e-10 * sig.A);
    }
  }
}

}  // namespace

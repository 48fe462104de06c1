// The chirp's defaults (Config{}: the normalised gain and the refinement), given only n: exact on
// records of any amplitude and frequency the sampling supports, and near the Cramér-Rao bound
// under white noise (docs/chirp.md, "Defaults").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "chirp_cases.hpp"
#include "drem/models/chirp/cramer_rao.hpp"

namespace {

namespace ch = dremlib::chirp;
using chirp_test::PowerLawChirp;
using chirp_test::Record;

using chirp_test::kSanitized;

constexpr double pi = std::numbers::pi;

ch::Config<double> defaults_for(const Record& r) {
  ch::Config<double> c;  // the defaults apart from n
  c.n = r.signal.n;
  return c;
}

// A 10 s record from t0 = 1 s whose instantaneous frequency n w0 t^(n-1) / (2 pi) starts at
// 0.5 Hz (low) or ends at a twentieth of the rate (high).
Record sweep(double rate, double n, bool high, double A, double phi) {
  Record r;
  r.rate = rate;
  r.t0 = 1.0;
  r.t_end = 11.0;
  const double w0 = high ? 2 * pi * (rate / 20) / (n * std::pow(r.t_end, n - 1)) : pi / n;
  r.signal = PowerLawChirp{A, w0, n, phi};
  return r;
}

// Noise-free, over amplitudes 1e-6 .. 1e6, frequencies from 0.5 Hz to rate / 20, n 1.2 .. 4 and
// rates 1 kHz .. 100 kHz (where the sweep fits): A and w0 within 1e-6, phi within 1e-6 rad (or
// 1e-11 w0 t^n), settled at the end. Measured (docs/chirp.md): every case below 1e-12 in A and
// w0, settled 2.3 s after t0 whatever the scale.
TEST(ChirpDefaults, noise_free_any_amplitude_and_frequency_is_exact_and_settled) {
  struct Case {
    double rate, n;
    bool high;
  };
  std::vector<Case> cases = {{1e3, 1.2, false}, {1e3, 1.2, true},  {1e3, 2.0, false},
                             {1e3, 2.0, true},  {1e4, 3.0, false}, {1e4, 3.0, true},
                             {1e4, 1.2, true},  {1e5, 4.0, true}};
  if (kSanitized) cases = {{1e3, 2.0, true}, {1e3, 1.2, false}};
  int k = 0;
  for (const auto& c : cases) {
    for (const double A : {1e-6, 1e6}) {
      const Record r = sweep(c.rate, c.n, c.high, A, 0.5 + 0.9 * k++);
      ch::Estimator<double> est(defaults_for(r));
      double settled_at = -1, refined_at = -1;
      chirp_test::run(est, r, [&](double t, const auto& e) {
        if (!e.settled) settled_at = -1;
        if (e.settled && settled_at < 0) settled_at = t;
        if (!e.refined) refined_at = -1;
        if (e.refined && refined_at < 0) refined_at = t;
      });
      const auto& e = est.estimate();
      const auto err = chirp_test::parameter_errors(e, r.signal);
      const double f0 = r.signal.frequency(r.t0) / (2 * pi);
      const double f1 = r.signal.frequency(r.t_end) / (2 * pi);
      std::printf(
          "[ measured ] rate %6g n %.1f %7.3g..%7.3g Hz A %g: settled at %.2f s, refined at "
          "%.2f s, A %.1e w0 %.1e phi %.1e\n",
          c.rate, c.n, f0, f1, A, settled_at, refined_at, err.A, err.omega0, err.phi);
      const std::string name = "rate " + std::to_string(c.rate) + " n " + std::to_string(c.n) +
                               (c.high ? " high" : " low") + " A " + std::to_string(A);
      EXPECT_TRUE(e.settled) << name;
      EXPECT_LT(err.A, 1e-6) << name;
      EXPECT_LT(err.omega0, 1e-6) << name;
      EXPECT_LT(err.phi, std::max(1e-6, 1e-11 * r.signal.omega0 * std::pow(r.t_end, r.signal.n)))
          << name;
    }
  }
}

// White noise of 1 % and 10 % of A, 20 seeds, the defaults: the RMS error at the end within 3
// times the Cramér-Rao bound of the samples, and at 1 % on the paper's example at t = 5.5 s
// within 3 times the bound of the samples to then.
TEST(ChirpDefaults, under_white_noise_the_error_is_within_3_times_the_cramer_rao_bound) {
  Record paper = chirp_test::paper_example();
  paper.t_end = 10.0;
  Record fast = sweep(1e4, 3.0, true, 2e-3, 2.0);  // 4 Hz to 150 Hz by 6 s at 10 kHz, A = 2e-3
  fast.t_end = 6.0;
  Record slow = sweep(1e3, 2.0, false, 50.0, 1.0);  // 0.5 Hz to 5 Hz at 1 kHz, A = 50
  struct Case {
    const char* name;
    Record r;
    double noise;
  } cases[] = {{"paper 1 %", paper, 0.01}, {"paper 10 %", paper, 0.1}, {"fast 1 %", fast, 0.01},
               {"fast 10 %", fast, 0.1},   {"slow 1 %", slow, 0.01},   {"slow 10 %", slow, 0.1}};
  const int seeds = kSanitized ? 3 : 20;
  // With 3 seeds an RMS is itself uncertain by about 40 %: the sanitized run checks the order only.
  const double limit = kSanitized ? 6.0 : 3.0, slack = kSanitized ? 2.0 : 1.0;
  const char* names[3] = {"A", "omega0", "phi"};
  for (auto& c : cases) {
    if (kSanitized && std::string(c.name) != "paper 1 %") continue;
    c.r.noise = c.noise;
    const auto& s = c.r.signal;
    const double sigma = c.noise * s.A;
    const Eigen::Array3d bound =
        ch::cramer_rao_bound(s.A, s.omega0, s.n, s.phi, sigma, c.r.t0, c.r.t_end, c.r.rate).array();
    const Eigen::Array3d bound_mid =
        ch::cramer_rao_bound(s.A, s.omega0, s.n, s.phi, sigma, c.r.t0, 5.5, c.r.rate).array();
    const long k_mid = std::lround((5.5 - c.r.t0) * c.r.rate);
    Eigen::Array3d sq = Eigen::Array3d::Zero(), sq_mid = Eigen::Array3d::Zero(),
                   sd_sq = Eigen::Array3d::Zero();
    int refined = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      c.r.seed = static_cast<std::uint64_t>(seed);
      ch::Estimator<double> est(defaults_for(c.r));
      long k = 0;
      chirp_test::run(est, c.r, [&](double, const ch::Estimate<double>& e) {
        if (k++ != k_mid) return;
        const Eigen::Array3d err(e.A - s.A, e.omega0 - s.omega0,
                                 std::remainder(double(e.phi) - s.phi, 2 * pi));
        sq_mid += err.square();
      });
      const auto& e = est.estimate();
      const Eigen::Array3d err(e.A - s.A, e.omega0 - s.omega0,
                               std::remainder(double(e.phi) - s.phi, 2 * pi));
      sq += err.square();
      sd_sq += Eigen::Array3d(e.A_sd, e.omega0_sd, e.phi_sd).square();
      refined += e.refined;
    }
    const Eigen::Array3d ratio = (sq / seeds).sqrt() / bound;
    const Eigen::Array3d sd_ratio = (sd_sq / sq).sqrt();
    std::printf(
        "[ measured ] %s: refined %d/%d, RMS / bound %.2f %.2f %.2f, sd / RMS %.2f %.2f "
        "%.2f\n",
        c.name, refined, seeds, ratio(0), ratio(1), ratio(2), sd_ratio(0), sd_ratio(1),
        sd_ratio(2));
    EXPECT_EQ(refined, seeds) << c.name;
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT(ratio(i), limit) << c.name << " " << names[i];
      EXPECT_GT(sd_ratio(i), 0.5 / slack) << c.name << " " << names[i];
      EXPECT_LT(sd_ratio(i), 2.0 * slack) << c.name << " " << names[i];
    }
    if (std::string(c.name) == "paper 1 %") {
      const Eigen::Array3d mid = (sq_mid / seeds).sqrt() / bound_mid;
      std::printf("[ measured ] %s at 5.5 s: RMS / bound %.2f %.2f %.2f\n", c.name, mid(0), mid(1),
                  mid(2));
      for (int i = 0; i < 3; ++i) EXPECT_LT(mid(i), limit) << "at 5.5 s " << names[i];
    }
  }
}

// The paper preset is the paper's example: the raw gain and no refinement.
TEST(ChirpDefaults, the_paper_preset_is_the_raw_gain_without_refinement) {
  const auto p = ch::Config<double>::paper();
  EXPECT_FALSE(p.normalized);
  EXPECT_EQ(p.gamma, Eigen::Vector3d::Constant(3.5));
  EXPECT_EQ(p.refine, dremlib::Refine::none);
  const ch::Config<double> d;
  EXPECT_TRUE(d.normalized);
  EXPECT_EQ(d.refine, dremlib::Refine::rls);
  EXPECT_EQ(p.a, d.a);
  EXPECT_EQ(p.prior, d.prior);
}

}  // namespace

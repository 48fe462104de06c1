// The models (timevarying, chirp, mechanical, pmsm) at the edges: inputs scaled to 1e-300 and
// 1e+300, loss of excitation (a motor that stops, an input that goes constant) and its return,
// and a time gap. Exact synthetic data in closed form (synthetic.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "drem/models/chirp/estimator.hpp"
#include "drem/models/mechanical/mechanical.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "synthetic.hpp"

namespace {

using dremtest::Motion;
using dremtest::wrapped;
namespace tv = dremlib::timevarying;
namespace ch = dremlib::chirp;
namespace me = dremlib::mechanical;
namespace pm = dremlib::pmsm;

double rel(double est, double truth) {
  return std::abs(est - truth) / std::abs(truth);
}

// ---- timevarying: y' = a u1 + b u2, constant a, b ----------------------------------------------

// u1 = sin(w1 t), u2 = sin(w2 t) with w1 = 2 pi / 5, w2 = 2 pi / 2: both are 0 at t = 10 s, where
// the input can stop (u = 0, y holds) without a jump, and y repeats every 10 s, so the signals
// resume from t_go as from t = 0.
struct TvData {
  double a = -0.8, b = 0.6, scale = 1.0;
  double w1 = dremtest::kTwoPi / 5, w2 = dremtest::kTwoPi / 2;
  long k_stop = -1, k_go = -1;  // samples (1 kHz) of the stop and of the restart
  tv::Sample<double> at(long k) const {
    tv::Sample<double> s;
    s.t = double(k) * 1e-3;
    long j = k;
    if (k_stop >= 0 && k >= k_stop) j = k < k_go ? k_stop : k - k_go;
    const double tau = double(j) * 1e-3;
    s.y = scale * (0.2 + a * (1 - std::cos(w1 * tau)) / w1 + b * (1 - std::cos(w2 * tau)) / w2);
    if (k_stop >= 0 && k >= k_stop && k < k_go) return s;  // stopped: f = 0
    s.f[0] = scale * std::sin(w1 * tau);
    s.f[1] = scale * std::sin(w2 * tau);
    return s;
  }
};

tv::Config<double> tv_config() {
  tv::Config<double> c;
  c.add(tv::Parameter<double>::polynomial(0)).add(tv::Parameter<double>::polynomial(0));
  return c;
}

bool finite(const tv::Estimate<double>& e) {
  return e.theta.allFinite() && std::isfinite(e.w);
}

tv::Estimate<double> run_tv(double scale, long n) {
  static tv::Estimator<double> est(tv_config());  // 116 kB: not on the stack
  est.reset();
  TvData d;
  d.scale = scale;
  tv::Estimate<double> e;
  for (long k = 0; k <= n; ++k) {
    e = est.update(d.at(k));
    EXPECT_TRUE(e.accepted) << scale;
    if (!finite(e)) {
      ADD_FAILURE() << "scale " << scale << " sample " << k;
      break;
    }
  }
  return e;
}

// y and f scaled alike leave a and b unchanged; Delta, a 2 x 2 determinant of products, scales as
// scale^4: it underflows to 0 at 1e-300 and overflows at 1e+300 (the core refuses the step), so
// the estimate stays the prior, finite and not converged. 1e-100 .. 1e100: exact as at 1.
TEST(ModelEdges, timevarying_inputs_of_1e_minus_300_and_1e_300_stay_finite) {
  for (const double scale : {1e-300, 1e300}) {
    const auto e = run_tv(scale, 20000);
    EXPECT_FALSE(e.converged) << scale;
    EXPECT_EQ(e.value(0), 0.0) << scale;
    EXPECT_EQ(e.value(1), 0.0) << scale;
  }
  const TvData d;
  for (const double scale : {1e-100, 1e100}) {
    const auto e = run_tv(scale, 20000);
    EXPECT_TRUE(e.converged) << scale;
    EXPECT_LT(rel(e.value(0), d.a), 1e-6) << scale;
    EXPECT_LT(rel(e.value(1), d.b), 1e-6) << scale;
  }
}

// The input stops at 10 s (u = 0, y constant) for 60 s, then resumes: the estimate holds, stays
// converged, w does not rise; after the restart it is as exact as before.
TEST(ModelEdges, timevarying_constant_input_holds_the_estimate_and_w_then_resumes) {
  static tv::Estimator<double> est(tv_config());
  est.reset();
  TvData d;
  d.k_stop = 10000;
  d.k_go = 70000;
  tv::Estimate<double> at_stop;
  double moved = 0, err_before = 0, err_after = 0;
  for (long k = 0; k <= 90000; ++k) {
    const auto& e = est.update(d.at(k));
    ASSERT_TRUE(e.accepted && finite(e)) << k;
    if (k == d.k_stop) {
      at_stop = e;
      ASSERT_TRUE(e.converged);
      err_before = std::max(rel(e.value(0), d.a), rel(e.value(1), d.b));
    }
    if (k > d.k_stop && k < d.k_go) {
      EXPECT_TRUE(e.converged);
      EXPECT_LE(e.w, at_stop.w);
      moved =
          std::max({moved, rel(e.value(0), at_stop.value(0)), rel(e.value(1), at_stop.value(1))});
    }
    if (k > d.k_go + 10000) {
      err_after = std::max({err_after, rel(e.value(0), d.a), rel(e.value(1), d.b)});
    }
  }
  std::printf(
      "timevarying: error %.3g at the stop, estimate moved %.3g while stopped, error "
      "%.3g after the restart\n",
      err_before, moved, err_after);
  EXPECT_LT(moved, 1e-7);      // measured 3.8e-8 (the regression error settling)
  EXPECT_LT(err_after, 2e-6);  // measured 8.3e-7, as before the stop (8.6e-7)
}

// ---- chirp: y = A sin(w0 t^n + phi) ----------------------------------------------------------

ch::Estimate<double, double> run_chirp(double A, long n) {
  ch::Config<double> cfg;
  cfg.n = 1.5;
  cfg.t0 = 1.0;
  ch::Estimator<double, double> est(cfg);
  ch::Estimate<double, double> e;
  for (long k = 0; k <= n; ++k) {
    const double t = 1.0 + double(k) * 1e-3;
    e = est.update({t, A * std::sin(2.1 * std::pow(t, 1.5) + 0.4)});
    if (!(std::isfinite(e.A) && std::isfinite(e.omega0) && std::isfinite(e.phi) &&
          std::isfinite(e.w) && e.theta.allFinite())) {
      ADD_FAILURE() << "amplitude " << A << " sample " << k;
      break;
    }
  }
  return e;
}

// 1e+300: Delta and Z overflow, every step is refused (status out_of_range) and the estimate
// stays finite and not settled (A formed as sqrt(x1^2 + ...) would overflow to inf). 1e-300:
// the unnormalised gain gamma Delta^2 is nothing, not settled. 1e30 .. 1e100: settled and exact.
TEST(ModelEdges, chirp_amplitudes_of_1e_minus_300_and_1e_300_stay_finite) {
  for (const double A : {1e-300, 1e300}) {
    const auto e = run_chirp(A, 20000);
    EXPECT_FALSE(e.settled) << A;
  }
  for (const double A : {1e30, 1e100}) {
    const auto e = run_chirp(A, 20000);
    EXPECT_TRUE(e.settled) << A;
    EXPECT_LT(rel(e.A, A), 1e-6) << A;
    EXPECT_LT(rel(e.omega0, 2.1), 1e-6) << A;
  }
}

// ---- mechanical: j theta'' + f theta' + tau_L = T ----------------------------------------------

bool finite(const me::Estimate<double>& e) {
  return std::isfinite(e.j) && std::isfinite(e.f) && std::isfinite(e.tau_L) && std::isfinite(e.w) &&
         std::isfinite(e.delta);
}

TEST(ModelEdges, mechanical_torques_of_1e_minus_300_and_1e_300_stay_finite) {
  for (const double scale : {1e-300, 1e300}) {
    me::Estimator<double> est{me::Config<double>{}};
    Motion m;
    me::Estimate<double> e;
    for (int k = 0; k <= 30000; ++k) {
      const double t = k * 1e-4;
      e = est.update({t, wrapped(m.theta(t)), scale * m.torque(t)});
      ASSERT_TRUE(finite(e)) << scale << " sample " << k;
    }
    std::printf("mechanical, torque x %g: converged %d, j %.6g f %.6g tau_L %.6g, skipped %ld\n",
                scale, e.converged, e.j / scale, e.f / scale, e.tau_L / scale, e.skipped);
    EXPECT_TRUE(e.converged) << scale;  // j, f, tau_L scale with the torque
    EXPECT_LT(rel(e.j, scale * m.j), 1e-4) << scale;
    EXPECT_LT(rel(e.tau_L, scale * m.tau), 1e-4) << scale;
  }
}

// A rotor that starts from rest, theta = a (tau - sin(w tau) / w): omega = a (1 - cos w tau) and
// the acceleration a w sin(w tau) are both 0 at every whole period, where it can stop without a
// jump (theta held, the torque holding the load: T = tau_L) and start again as from t = 0.
struct StopGo {
  double a = 20.0, w = dremtest::kTwoPi, j = 2e-4, f = 3e-3, tau = 0.05, h = 1e-4;
  long k_stop = 30000, k_go = 90000;  // 3 s of motion, 6 s at rest
  me::Sample<double> at(long k) const {
    const double t = double(k) * h;
    double th0 = 0.0;
    long i = k;
    if (k >= k_stop) {
      th0 = angle(double(k_stop) * h);
      if (k < k_go) return {t, wrapped(th0), tau};
      i = k - k_go;
    }
    const double s = double(i) * h;
    const double omega = a * (1 - std::cos(w * s)), accel = a * w * std::sin(w * s);
    return {t, wrapped(th0 + angle(s)), j * accel + f * omega + tau};
  }
  double angle(double s) const { return a * (s - std::sin(w * s) / w); }
};

// Throughout the stop: finite, still converged, j, f, tau_L held; after the restart as exact as
// before it.
TEST(ModelEdges, mechanical_stopped_motor_holds_the_estimate_then_resumes) {
  me::Estimator<double> est{me::Config<double>{}};
  const StopGo d;
  me::Estimate<double> at_stop;
  double moved = 0, err_before = 0, err_after = 0;
  for (long k = 0; k <= 150000; ++k) {
    const auto& e = est.update(d.at(k));
    ASSERT_TRUE(finite(e)) << k;
    const double err = std::max({rel(e.j, d.j), rel(e.f, d.f), rel(e.tau_L, d.tau)});
    if (k == d.k_stop) {
      at_stop = e;
      ASSERT_TRUE(e.converged);
      err_before = err;
    }
    if (k > d.k_stop && k < d.k_go) {
      EXPECT_TRUE(e.converged) << k;
      EXPECT_LE(e.w, at_stop.w) << k;
      moved =
          std::max({moved, rel(e.j, at_stop.j), rel(e.f, at_stop.f), rel(e.tau_L, at_stop.tau_L)});
    }
    if (k > d.k_go + 30000) err_after = std::max(err_after, err);
  }
  std::printf(
      "mechanical: error %.3g at the stop, estimate moved %.3g while stopped, error %.3g "
      "after the restart\n",
      err_before, moved, err_after);
  EXPECT_LT(moved, 1e-6);      // measured 2.6e-7
  EXPECT_LT(err_after, 5e-6);  // measured 2.8e-6, as before the stop (2.8e-6)
}

// A gap: the samples of 0.5 s are missing (a logger that dropped them). The model takes it as
// one step under its first-order holds (docs/reliability.md): accepted, no flag, finite. That
// step is not what happened: measured, the estimate is off by 7.4e-2 just after and still by
// 2.3e-2 5.5 s later (no forgetting: the wrong equation stays in the accumulation). This test pins
// what is guaranteed (finite, accepted) and prints the damage; the models do not detect gaps.
TEST(ModelEdges, mechanical_time_gap_is_taken_as_one_long_step_and_stays_finite) {
  me::Estimator<double> est{me::Config<double>{}};
  const Motion m;
  const double h = 1e-4;
  double err_before = 0, err_jump = 0, err_late = 0;
  for (long k = 0; k <= 100000; ++k) {
    if (k > 30000 && k < 35000) continue;  // missing
    const double t = double(k) * h;
    const auto& e = est.update({t, wrapped(m.theta(t)), m.torque(t)});
    ASSERT_TRUE(finite(e)) << k;
    if (k > 0) {
      ASSERT_EQ(e.status, me::SampleStatus::accepted);
    }
    const double err = std::max({rel(e.j, m.j), rel(e.f, m.f), rel(e.tau_L, m.tau)});
    if (k == 30000) err_before = err;
    if (k >= 35000 && k < 36000) err_jump = std::max(err_jump, err);
    if (k > 90000) err_late = std::max(err_late, err);
  }
  std::printf("mechanical, 0.5 s gap: error %.3g before, up to %.3g just after, %.3g 5.5 s later\n",
              err_before, err_jump, err_late);
  EXPECT_TRUE(std::isfinite(err_jump) && std::isfinite(err_late));
}

// ---- pmsm -----------------------------------------------------------------------------------

bool finite(const pm::Estimate<double>& e) {
  return std::isfinite(e.R) && std::isfinite(e.L) && std::isfinite(e.lambda_m) &&
         std::isfinite(e.j) && std::isfinite(e.f) && std::isfinite(e.tau_L) &&
         std::isfinite(e.stage1.w) && std::isfinite(e.stage2.w);
}

pm::Estimate<double> run_pmsm(double scale) {
  const double R = 0.5, L = 2e-3, lam = 0.02, np = 4;
  pm::Config<double> cfg;
  cfg.pole_pairs = 4;
  pm::Estimator<double> est(cfg);
  const Motion m;
  pm::Estimate<double> e;
  for (long k = 0; k <= 40000; ++k) {
    const double t = double(k) * 5e-5;
    const auto x = dremtest::pmsm_signals(m, t, R, L, lam, np);
    e = est.update(
        {t, wrapped(m.theta(t)), scale * x.ia, scale * x.ib, scale * x.ua, scale * x.ub});
    // The estimates and w stay finite; Delta itself may overflow (reported as it is, the step
    // refused and counted in skipped).
    if (!finite(e)) {
      ADD_FAILURE() << "scale " << scale << " sample " << k;
      break;
    }
  }
  return e;
}

// 1e+300: Delta overflows and the stages refuse their steps; each model reports such a sample as
// out_of_range, a taken sample, and the PMSM model exactly at the steps its stages count as
// skipped.
TEST(ModelEdges, steps_refused_for_a_non_finite_delta_are_reported_as_out_of_range) {
  const double scale = 1e300, R = 0.5, L = 2e-3, lam = 0.02, np = 4;
  pm::Config<double> cfg;
  cfg.pole_pairs = 4;
  pm::Estimator<double> est(cfg);
  const Motion m;
  long refused = 0;
  for (long k = 0; k <= 20000; ++k) {
    const double t = double(k) * 5e-5;
    const auto x = dremtest::pmsm_signals(m, t, R, L, lam, np);
    const long before = est.estimate().stage1.skipped + est.estimate().stage2.skipped;
    const auto& e = est.update(
        {t, wrapped(m.theta(t)), scale * x.ia, scale * x.ib, scale * x.ua, scale * x.ub});
    const bool skipped = e.stage1.skipped + e.stage2.skipped > before;
    ASSERT_TRUE(dremlib::taken(e.status)) << k;
    ASSERT_EQ(e.status == pm::SampleStatus::out_of_range, skipped) << k;
    refused += skipped;
  }
  EXPECT_GT(refused, 0);

  static tv::Estimator<double> tv_est(tv_config());  // 116 kB: not on the stack
  TvData d;
  d.scale = scale;
  long tv_refused = 0;
  for (long k = 0; k <= 2000; ++k) {
    const auto& e = tv_est.update(d.at(k));
    ASSERT_TRUE(e.accepted) << k;
    ASSERT_EQ(e.accepted, dremlib::taken(e.status)) << k;
    tv_refused += e.status == tv::SampleStatus::out_of_range;
  }
  EXPECT_GT(tv_refused, 0);
  EXPECT_EQ(tv_est.estimate().value(0), 0.0);  // the prior: every step with Delta = inf refused
}

// i and u scaled alike: R and L do not change, lambda_m scales with them (the torque per unit
// flux too, so j, f, tau_L scale as scale^2). 1e+-300: Delta overflows or underflows, the stages
// never converge and the estimates stay finite. 1e+-100: the estimates of scale 1, scaled.
TEST(ModelEdges, pmsm_currents_and_voltages_of_1e_minus_300_and_1e_300_stay_finite) {
  for (const double scale : {1e-300, 1e300}) {
    const auto e = run_pmsm(scale);
    EXPECT_FALSE(e.stage1.converged) << scale;
  }
  const auto one = run_pmsm(1.0);
  ASSERT_TRUE(one.stage1.converged && one.stage2.converged);
  for (const double scale : {1e-100, 1e100}) {
    const auto e = run_pmsm(scale);
    EXPECT_TRUE(e.stage1.converged && e.stage2.converged) << scale;
    EXPECT_LT(rel(e.R, one.R), 1e-9) << scale;
    EXPECT_LT(rel(e.L, one.L), 1e-9) << scale;
    EXPECT_LT(rel(e.lambda_m / scale, one.lambda_m), 1e-9) << scale;
    EXPECT_LT(rel(e.j / (scale * scale), one.j), 1e-9) << scale;
  }
}

}  // namespace

// Coulomb and direction-dependent friction (mechanical::Config::friction) on an axis integrated
// independently (sim/axis.hpp: odeint, each friction switch located, Karnopp's stick rule).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "drem/baselines/inverse_model.hpp"
#include "drem/models/mechanical/mechanical.hpp"
#include "drem/sim/axis.hpp"
#include "sanitized.hpp"

namespace {

using dremlib::mechanical::Config;
using dremlib::mechanical::Estimator;
using dremlib::mechanical::Friction;
using dremlib::sim::AxisParameters;
using dremlib::sim::AxisSample;
using dremlib::sim::reversing_torque;
using dremlib::sim::sticking_torque;

constexpr double kPi = std::numbers::pi;

// The sanitizer build (clang, ASan + UBSan, -O1) runs the 1 kHz records only: the same code paths
// at a tenth of the samples; the 10 kHz records are the release build's.
using dremlib::test::kSanitized;

std::vector<double> rates() {
  if (kSanitized) return {1e3};
  return {1e3, 1e4};
}

struct Errors {
  double j = 0, f = 0, f_pos = 0, f_neg = 0, f_c = 0, tau_L = 0;
  bool converged = false;
  long reversals = 0, guarded = 0, active = 0;
};

AxisParameters asymmetric_axis() {
  AxisParameters p;
  p.f_pos = 1.5e-3;
  p.f_neg = 0.9e-3;
  return p;
}

double rel(double v, double truth) {
  return std::abs(v / truth - 1.0);
}

template <typename S = double>
Errors run(const Config<S>& cfg, const AxisParameters& p, const std::vector<AxisSample>& rec,
           double quantum = 0.0, double torque_noise = 0.0) {
  Estimator<S> est(cfg);
  EXPECT_TRUE(est.valid());
  Errors e;
  unsigned seed = 12345;
  auto uniform = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) / double(1u << 24) - 0.5;
  };
  for (const auto& s : rec) {
    double th = s.theta;
    if (quantum > 0) th = quantum * std::floor(th / quantum);
    const double T = s.torque * (1.0 + torque_noise * 2.0 * std::sqrt(3.0) * uniform());
    const auto& r = est.update({s.t, S(th), S(T)});
    if (r.active) ++e.active;
  }
  const auto& r = est.estimate();
  e.j = rel(r.j, p.j);
  e.f = rel(r.f, 0.5 * (p.f_pos + p.f_neg));
  e.f_pos = rel(r.f_pos, p.f_pos);
  e.f_neg = rel(r.f_neg, p.f_neg);
  e.f_c = rel(r.f_c, p.f_c);
  e.tau_L = rel(r.tau_L, p.tau_L);
  e.converged = r.converged;
  e.reversals = r.reversals;
  e.guarded = r.guarded_samples;
  return e;
}

void print(const char* what, const Errors& e) {
  std::printf(
      "%-40s j %.2e f %.2e f+ %.2e f- %.2e fc %.2e tau %.2e conv %d rev %ld guarded %.1f%%\n", what,
      e.j, e.f, e.f_pos, e.f_neg, e.f_c, e.tau_L, int(e.converged), e.reversals,
      100.0 * double(e.guarded) / double(std::max(1L, e.active)));
}

const std::vector<AxisSample>& record(double rate, bool stick, bool asym = false) {
  static std::vector<AxisSample> cache[2][2][2];
  auto& r = cache[rate > 5e3][stick][asym];
  if (r.empty())
    r = dremlib::sim::simulate_axis(asym ? asymmetric_axis() : AxisParameters{},
                                    stick ? sticking_torque : reversing_torque, rate, 20.0);
  return r;
}

Config<double> with(Friction f, Config<double> c = Config<double>{}) {
  c.friction = f;
  return c;
}

constexpr double kCount = 2 * kPi / 65536;  // a 16-bit encoder

TEST(MechanicalFriction, coulomb_exact_data_within_one_percent_at_1_and_10_khz) {
  for (double rate : rates()) {
    const Errors e = run(with(Friction::coulomb), AxisParameters{}, record(rate, false));
    print(rate > 5e3 ? "coulomb, 10 kHz" : "coulomb, 1 kHz", e);
    EXPECT_TRUE(e.converged);
    // Measured 1 kHz: 3.4e-4, 4.0e-4, 6.8e-4, 1.5e-6; 10 kHz: 8.2e-6, 2.9e-5, 6.4e-5, 9e-9.
    EXPECT_LT(e.j, 0.01);
    EXPECT_LT(e.f, 0.01);
    EXPECT_LT(e.f_c, 0.01);
    EXPECT_LT(e.tau_L, 0.01);
    EXPECT_GT(e.reversals, 40);
  }
}

TEST(MechanicalFriction, asymmetric_exact_data_within_two_percent) {
  for (double rate : rates()) {
    const Errors e = run(with(Friction::asymmetric), asymmetric_axis(), record(rate, false, true));
    print(rate > 5e3 ? "asymmetric, 10 kHz" : "asymmetric, 1 kHz", e);
    EXPECT_TRUE(e.converged);
    // Measured 1 kHz: j 3.8e-4, f_pos 3.7e-5, f_neg 9.6e-4, f_c 7.7e-4, tau_L 2.1e-3.
    EXPECT_LT(e.j, 0.02);
    EXPECT_LT(e.f_pos, 0.02);
    EXPECT_LT(e.f_neg, 0.02);
    EXPECT_LT(e.f_c, 0.02);
    EXPECT_LT(e.tau_L, 0.02);
  }
}

TEST(MechanicalFriction, coulomb_quantised_encoder_and_noisy_torque_within_3_and_5_percent) {
  for (double rate : rates()) {
    for (const auto& cfg :
         {with(Friction::coulomb), with(Friction::coulomb, Config<double>::measured())}) {
      const Errors e = run(cfg, AxisParameters{}, record(rate, false), kCount, 0.01);
      print("coulomb, 2^16 counts, 1 % torque noise", e);
      EXPECT_LT(e.j, 0.03);
      EXPECT_LT(e.f_c, 0.03);
      EXPECT_LT(e.f, 0.05);
      EXPECT_LT(e.tau_L, 0.05);
    }
  }
}

TEST(MechanicalFriction, sticking_axis_within_twice_the_bounds) {
  for (double rate : rates()) {
    const auto& rec = record(rate, true);
    const Errors exact = run(with(Friction::coulomb), AxisParameters{}, rec);
    const Errors noisy = run(with(Friction::coulomb), AxisParameters{}, rec, kCount, 0.01);
    print("coulomb, sticking, exact", exact);
    print("coulomb, sticking, 2^16 counts, 1 % noise", noisy);
    // Measured 1 kHz exact: 2.2e-3, 3.2e-3, 3.4e-3, 1.8e-4 (no guard: 6 %, 39 %, 39 %, 1.3 %).
    EXPECT_LT(exact.j, 0.02);
    EXPECT_LT(exact.f, 0.02);
    EXPECT_LT(exact.f_c, 0.02);
    EXPECT_LT(exact.tau_L, 0.02);
    EXPECT_LT(noisy.j, 0.06);
    EXPECT_LT(noisy.f_c, 0.06);
    EXPECT_LT(noisy.f, 0.1);
    EXPECT_LT(noisy.tau_L, 0.1);
  }
}

TEST(MechanicalFriction, the_guard_is_what_keeps_a_sticking_axis_right) {
  Config<double> c = with(Friction::coulomb);
  c.reversal_guard = 0.0;
  const Errors none = run(c, AxisParameters{}, record(1e3, true));
  const Errors guarded = run(with(Friction::coulomb), AxisParameters{}, record(1e3, true));
  print("sticking, no guard", none);
  EXPECT_EQ(none.guarded, 0);
  EXPECT_GT(guarded.guarded, 0);
  EXPECT_GT(none.f_c, 5 * guarded.f_c);
}

TEST(MechanicalFriction, viscous_model_folds_coulomb_friction_into_f) {
  const Errors e = run(with(Friction::viscous), AxisParameters{}, record(1e3, false));
  print("viscous model on the coulomb axis", e);
  EXPECT_GT(e.f, 0.2);  // measured 47 % off: the reason for the friction models
}

TEST(MechanicalFriction, float_coulomb_and_asymmetric_within_the_bounds) {
  Config<float> c;
  c.friction = Friction::coulomb;
  const Errors e = run(c, AxisParameters{}, record(1e3, false));
  print("float coulomb", e);
  EXPECT_LT(std::max({e.j, e.f, e.f_c, e.tau_L}), 0.01);
  c.friction = Friction::asymmetric;
  const Errors a = run(c, asymmetric_axis(), record(1e3, false, true));
  print("float asymmetric", a);
  EXPECT_LT(std::max({a.j, a.f_pos, a.f_neg, a.f_c, a.tau_L}), 0.02);
}

// A linear axis in its own units: the position x = 100 theta (centi-radians, say) moves up to 7
// units a sample at 1 kHz, beyond pi, so it must not be unwrapped; j and f scale by 1/100.
TEST(MechanicalFriction, linear_axis_position_is_not_unwrapped) {
  std::vector<AxisSample> rec = record(1e3, false);
  double largest = 0, prev = 0;
  for (auto& s : rec) {
    s.theta *= 100.0;
    largest = std::max(largest, std::abs(s.theta - prev));
    prev = s.theta;
  }
  ASSERT_GT(largest, kPi);
  AxisParameters scaled;
  scaled.j /= 100;
  scaled.f_pos /= 100;
  scaled.f_neg /= 100;
  Config<double> c = with(Friction::coulomb);
  c.theta_wrapped = false;
  const Errors e = run(c, scaled, rec);
  print("linear axis", e);
  EXPECT_LT(std::max({e.j, e.f, e.f_c, e.tau_L}), 0.01);
  c.theta_wrapped = true;  // the same steps taken as wraps of 2 pi: wrong
  EXPECT_GT(run(c, scaled, rec).j, 0.1);
}

// One way only: f_c sign + tau_L is one constant, so neither is identified; j and f are.
TEST(MechanicalFriction, one_way_motion_leaves_f_c_and_tau_L_not_identified) {
  const auto rec = dremlib::sim::simulate_axis(
      AxisParameters{}, [](double t) { return 0.05 + 0.03 * std::sin(2 * kPi * 1.3 * t); }, 1e3,
      10.0);
  Estimator<double> est(with(Friction::coulomb));
  for (const auto& s : rec) est.update({s.t, s.theta, s.torque});
  const auto id = est.identified();
  EXPECT_EQ(est.estimate().reversals, 0);  // from rest, one way
  EXPECT_EQ(est.estimate().direction, 1);
  EXPECT_TRUE(id[0]);   // j
  EXPECT_TRUE(id[1]);   // f
  EXPECT_FALSE(id[2]);  // f_c
  EXPECT_FALSE(id[3]);  // tau_L
  // And a reversing record identifies all four.
  Estimator<double> both(with(Friction::coulomb));
  for (const auto& s : record(1e3, false)) both.update({s.t, s.theta, s.torque});
  const auto all = both.identified();
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(all[std::size_t(i)]) << i;
}

TEST(MechanicalFriction, an_axis_that_never_moves_identifies_nothing_and_does_not_fail) {
  Estimator<double> est(with(Friction::coulomb));
  for (int k = 0; k <= 5000; ++k) {
    const auto& e = est.update({k * 1e-3, 1.0, 0.01 * std::sin(k * 1e-3)});
    EXPECT_TRUE(std::isfinite(e.j) && std::isfinite(e.f_c) && std::isfinite(e.tau_L));
  }
  const auto id = est.identified();
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(id[std::size_t(i)]) << i;
  EXPECT_EQ(est.estimate().direction, 0);
}

// The offline standard on the same records (baselines/inverse_model.hpp, IDIM-LS): drem's final
// estimate of each parameter within 2 % of it, or closer to the truth than it.
TEST(MechanicalFriction, drem_agrees_with_the_inverse_model_least_squares_or_is_closer) {
  struct Case {
    const char* name;
    double rate;
    bool stick, asym;
    double quantum, noise;
  };
  const Case cases[] = {
      {"1 kHz exact", 1e3, false, false, 0, 0},
      {"10 kHz exact", 1e4, false, false, 0, 0},
      {"1 kHz 2^16 counts, 1 % noise", 1e3, false, false, kCount, 0.01},
      {"10 kHz 2^16 counts, 1 % noise", 1e4, false, false, kCount, 0.01},
      {"1 kHz sticking, counts, noise", 1e3, true, false, kCount, 0.01},
      {"1 kHz asymmetric exact", 1e3, false, true, 0, 0},
  };
  for (const Case& c : cases) {
    if (kSanitized && c.rate > 5e3) continue;
    const AxisParameters p = c.asym ? asymmetric_axis() : AxisParameters{};
    const Friction fr = c.asym ? Friction::asymmetric : Friction::coulomb;
    std::vector<double> t, th, tq;
    unsigned seed = 777;
    for (const auto& s : record(c.rate, c.stick, c.asym)) {
      seed = seed * 1664525u + 1013904223u;
      const double u = (seed >> 8) / double(1u << 24) - 0.5;
      t.push_back(s.t);
      th.push_back(c.quantum > 0 ? c.quantum * std::floor(s.theta / c.quantum) : s.theta);
      tq.push_back(s.torque * (1.0 + c.noise * 2.0 * std::sqrt(3.0) * u));
    }
    Estimator<double> est(with(fr));
    for (std::size_t k = 0; k < t.size(); ++k) est.update({t[k], th[k], tq[k]});
    dremlib::baselines::InverseModelOptions o;
    o.friction = fr;
    const auto fit = dremlib::baselines::inverse_model_ls(t, th, tq, o);
    ASSERT_TRUE(fit.ok) << c.name << ": " << fit.message;
    const auto& e = est.estimate();
    const std::vector<double> truth =
        c.asym ? std::vector<double>{p.j, p.f_pos, p.f_neg, p.f_c, p.tau_L}
               : std::vector<double>{p.j, p.f_pos, p.f_c, p.tau_L};
    const std::vector<double> drem =
        c.asym ? std::vector<double>{e.j, e.f_pos, e.f_neg, e.f_c, e.tau_L}
               : std::vector<double>{e.j, e.f, e.f_c, e.tau_L};
    std::printf("%-32s cut-off %.1f Hz, decimation %d, %zu rows\n", c.name, fit.cutoff,
                fit.decimation, fit.rows);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const double idim = fit.theta[i];
      std::printf("    %zu: drem %+.2e  idim %+.2e\n", i, drem[i] / truth[i] - 1,
                  idim / truth[i] - 1);
      EXPECT_TRUE(std::abs(drem[i] - idim) <= 0.02 * std::abs(idim) ||
                  std::abs(drem[i] - truth[i]) <= std::abs(idim - truth[i]))
          << c.name << " parameter " << i << ": drem " << drem[i] << ", idim " << idim << ", truth "
          << truth[i];
    }
  }
}

}  // namespace

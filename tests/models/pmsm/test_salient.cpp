// Salient motors (L_d != L_q): stage 1 estimates (R, L_d, L_q, lambda_m) and stage 2 gets the
// reluctance torque. Three motors from 0.05 to 10 Ohm with L_q / L_d from 1.5 to 3, driven by the
// simulator's FOC at 20 kHz with a varying i_d (the injection) and a varying speed, estimated with
// the defaults and only pole_pairs and salient set (target: stage 1 within 1 %, stage 2 within
// 5 % at the end); and which unknowns a record determines when i_d does not vary. L_q is seen
// through i_q's dynamics only: the 0.05 Ohm motor's speed varies at 20 Hz (at 2 Hz its L_q is 4.7 %
// off, the current's hold error at 1050 rad/s electrical, docs/pmsm.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>

#include "drive_cases.hpp"

namespace pmsm_salient_test {

using pmsm_test::MotorCase;
using Record = pmsm_test::Run;

dremlib::sim::MotorParams salient(dremlib::sim::MotorParams m, double l_d, double l_q) {
  m.L_d = l_d;
  m.L_q = l_q;
  return m;
}

std::vector<MotorCase> salient_motors() {
  using dremlib::sim::MotorParams;
  return {
      {"0.05 Ohm, Ld 20 uH, Lq 50 uH, 7 pp",
       salient(MotorParams{0.05, 35e-6, 0.005, 7, 2e-5, 1e-5}, 20e-6, 50e-6), 150.0, 2.0, 600.0,
       0.02, 20.0},
      {"1.2 Ohm, Ld 3 mH, Lq 4.5 mH, 4 pp",
       salient(MotorParams{1.2, 3.75e-3, 0.05, 4, 1e-4, 1e-3}, 3e-3, 4.5e-3), 100.0, 1.0, 300.0,
       0.05},
      {"10 Ohm, Ld 30 mH, Lq 90 mH, 2 pp",
       salient(MotorParams{10.0, 60e-3, 0.3, 2, 5e-4, 5e-3}, 30e-3, 90e-3), 50.0, 0.5, 200.0, 0.5},
  };
}

/// Relative errors of R, L_d, L_q, lambda_m, j, f, tau_L.
using Errors7 = std::array<double, 7>;

template <typename E>
Errors7 errors7(const E& e, const Record& run) {
  const auto& m = run.motor;
  const double truth[7] = {m.R, m.ld(), m.lq(), m.lambda_m, m.j, m.f, run.tau_L};
  const double v[7] = {double(e.R), double(e.L_d), double(e.L_q),  double(e.lambda_m),
                       double(e.j), double(e.f),   double(e.tau_L)};
  Errors7 out{};
  for (int i = 0; i < 7; ++i) out[std::size_t(i)] = std::abs(v[i] - truth[i]) / truth[i];
  return out;
}

struct Outcome {
  Errors7 final{};
  std::array<bool, 4> identified{};
  bool converged1 = false, converged2 = false;
  double stage1() const { return *std::max_element(final.begin(), final.begin() + 4); }
  double stage2() const { return *std::max_element(final.begin() + 4, final.end()); }
};

template <typename S>
Outcome evaluate(const Record& run, bool salient = true) {
  auto cfg = pmsm_test::defaults<S>(run.motor.pole_pairs);
  cfg.salient = salient;
  dremlib::pmsm::Estimator<S> est(cfg);
  Outcome o;
  for (const auto& r : run.rows) {
    const auto& e = est.update(pmsm_test::sample<S>(r));
    o.final = errors7(e, run);
    o.converged1 = e.stage1.converged;
    o.converged2 = e.stage2.converged;
  }
  o.identified = est.stage1_identified();
  return o;
}

const Record& salient_run(int index) {
  static std::map<int, Record> cache;
  auto it = cache.find(index);
  if (it == cache.end()) {
    const MotorCase c = salient_motors()[static_cast<std::size_t>(index)];
    it =
        cache.emplace(index, pmsm_test::record(pmsm_test::motor_drive(c, 20e3), 1.0, c.load)).first;
  }
  return it->second;
}

void print(const char* what, const Outcome& o) {
  std::printf("%s: R %.1e Ld %.1e Lq %.1e lm %.1e j %.1e f %.1e tau_L %.1e; identified %d%d%d%d\n",
              what, o.final[0], o.final[1], o.final[2], o.final[3], o.final[4], o.final[5],
              o.final[6], o.identified[0], o.identified[1], o.identified[2], o.identified[3]);
}

class PmsmSalient : public ::testing::TestWithParam<int> {};

TEST_P(PmsmSalient, defaults_identify_Ld_Lq_and_both_stages_with_a_varying_i_d) {
  const MotorCase c = salient_motors()[static_cast<std::size_t>(GetParam())];
  for (const bool is_float : {false, true}) {
    const Outcome o = is_float ? evaluate<float>(salient_run(GetParam()))
                               : evaluate<double>(salient_run(GetParam()));
    print((std::string(c.name) + (is_float ? " (float)" : " (double)")).c_str(), o);
    EXPECT_LT(o.stage1(), 0.01);
    EXPECT_LT(o.stage2(), 0.05);
    EXPECT_TRUE(o.converged1 && o.converged2);
    for (bool id : o.identified) EXPECT_TRUE(id);
  }
}

INSTANTIATE_TEST_SUITE_P(ThreeMotors, PmsmSalient, ::testing::Values(0, 1, 2));

// A surface motor estimated as salient: L_d = L_q = L within 1 %, the rest as the surface model.
TEST(PmsmSalientSurface, a_surface_motor_gives_equal_Ld_and_Lq) {
  const Record& run = pmsm_test::motor_run(0);
  const Outcome o = evaluate<double>(run);
  print("surface 1.2 Ohm motor, salient estimator", o);
  EXPECT_LT(o.stage1(), 0.01);
  EXPECT_LT(o.stage2(), 0.05);
}

// i_d held at zero (no injection) and at a constant: L_d is not determined and says so; L_q, R
// and the torque (hence stage 2) are as good as the data allow.
Record constant_i_d_run(double i_d, bool noise = false) {
  MotorCase c = salient_motors()[1];
  auto d = pmsm_test::motor_drive(c, 20e3);
  d.foc.d_current_reference = [i_d](double) { return i_d; };
  if (noise) d.noise = {0.05, 0.1, 1.0, 1};  // the paper's amplitudes, no voltage scale
  return pmsm_test::record(d, 1.0, c.load);
}

// With the paper's noise and i_d* = 0 the noise does not pass for an excitation of L_d: L_d is
// still flagged (its estimate is then meaningless), the others determined.
TEST(PmsmSalientIdentifiability, noise_does_not_make_Ld_determined) {
  const Record run = constant_i_d_run(0.0, true);
  const Outcome o = evaluate<double>(run);
  print("i_d* = 0, the paper's noise", o);
  EXPECT_FALSE(o.identified[1]);
  EXPECT_TRUE(o.identified[0] && o.identified[2] && o.identified[3]);
  EXPECT_LT(std::max({o.final[0], o.final[2], o.final[3]}), 0.03);
}

TEST(PmsmSalientIdentifiability, i_d_zero_leaves_Ld_undetermined) {
  const Record run = constant_i_d_run(0.0);
  const Outcome o = evaluate<double>(run);
  print("i_d* = 0", o);
  EXPECT_FALSE(o.identified[1]);
  EXPECT_TRUE(o.identified[0] && o.identified[2] && o.identified[3]);
  EXPECT_LT(std::max({o.final[0], o.final[2], o.final[3]}), 0.01);
  EXPECT_LT(o.stage2(), 0.05);
}

TEST(PmsmSalientIdentifiability, a_constant_i_d_leaves_Ld_and_lambda_m_undetermined) {
  const Record run = constant_i_d_run(-1.0);
  const Outcome o = evaluate<double>(run);
  print("i_d* = -1 A", o);
  EXPECT_FALSE(o.identified[1]);
  EXPECT_FALSE(o.identified[3]);
  EXPECT_TRUE(o.identified[0] && o.identified[2]);
  EXPECT_LT(std::max(o.final[0], o.final[2]), 0.01);
  EXPECT_LT(o.stage2(), 0.05);
}

}  // namespace pmsm_salient_test

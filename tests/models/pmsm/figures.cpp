// The tables of docs/pmsm.md: every number there is printed by this program.
//   drem_pmsm_figures [paper|holds|noise|levers|motors|all]
// (Release build: `all` takes about a minute.)
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "drive_cases.hpp"

namespace {

using dremlib::Hold;
using dremlib::pmsm::Config;
using dremlib::pmsm::Extension;
using dremlib::pmsm::Stage2Torque;
using pmsm_test::evaluate;
using pmsm_test::Outcome;
using pmsm_test::Run;

using Cfg = Config<double>;

Cfg defaults() {
  return pmsm_test::defaults<double>(5);
}

void row(const char* label, const Outcome& o) {
  std::printf("| %s | %.1e | %.1e | %.1e | %.1e | %.1e | %.1e | %.4f | %.4f |\n", label,
              o.max_after1.e[0], o.max_after1.e[1], o.max_after1.e[2], o.max_after2.e[3],
              o.max_after2.e[4], o.max_after2.e[5], o.converged1, o.converged2);
}
void header(const char* what) {
  std::printf(
      "| %s | R | L | lambda_m | j | f | tau_L | stage 1 converged [s] | stage 2 converged [s] "
      "|\n|---|---|---|---|---|---|---|---|---|\n",
      what);
}

void paper() {
  for (double rate : {100e3, 20e3}) {
    std::printf(
        "\n## Paper scenario without noise, %.0f kHz: largest relative error, stage 1 from 0.5 s, "
        "stage 2 from 0.6 s\n\n",
        rate / 1e3);
    header("settings");
    const Run& run = pmsm_test::paper_run(false, rate);
    row("defaults", evaluate<double>(defaults(), run, 0.5, 0.6));
    row("defaults, float", evaluate<float>(pmsm_test::defaults<float>(5), run, 0.5, 0.6));
    Cfg est = defaults();
    est.stage2_torque = Stage2Torque::estimated_flux;
    row("defaults, torque from lambda-hat (eq. 13)", evaluate<double>(est, run, 0.5, 0.7));
    row("paper", evaluate<double>(Cfg::paper(), run, 0.5, 0.6));
    row("paper, float", evaluate<float>(Config<float>::paper(), run, 0.5, 0.6));
  }
  std::printf(
      "\n(the estimated-flux row counts stage 2 from 0.7 s: it starts 0.3 s after stage 1 "
      "converges)\n");
}

void holds() {
  std::printf(
      "\n## Hold of the current (defaults, paper scenario without noise): relative error of L at "
      "1 s; largest error of stage 1 from 0.5 s and of stage 2 from 0.6 s\n\n"
      "| rate | current hold | L at 1 s | stage 1 max | stage 2 max |\n|---|---|---|---|---|\n");
  for (double rate : {10e3, 20e3, 100e3}) {
    const Run& run = pmsm_test::paper_run(false, rate);
    for (Hold h : {Hold::zero_order, Hold::first_order}) {
      Cfg c = defaults();
      c.stage1.current_hold = h;
      const Outcome o = evaluate<double>(c, run, 0.5, 0.6);
      std::printf("| %.0f kHz | %s | %+.2e | %.1e | %.1e |\n", rate / 1e3,
                  h == Hold::zero_order ? "zero-order" : "first-order", o.final_signed.e[1],
                  o.max_after1.stage1(), o.max_after2.stage2());
    }
  }
  std::printf(
      "\n## Other holds at 100 kHz (defaults, no noise): largest error from 0.5 s / 0.6 s\n\n"
      "| held piecewise constant | stage 1 max | stage 2 max | j | f | tau_L |\n"
      "|---|---|---|---|---|---|\n");
  const Run& run = pmsm_test::paper_run(false);
  const auto line = [&](const char* label, const Cfg& c) {
    const Outcome o = evaluate<double>(c, run, 0.5, 0.6);
    std::printf("| %s | %.1e | %.1e | %.1e | %.1e | %.1e |\n", label, o.max_after1.stage1(),
                o.max_after2.stage2(), o.max_after2.e[3], o.max_after2.e[4], o.max_after2.e[5]);
  };
  line("nothing (defaults)", defaults());
  Cfg c = defaults();
  c.stage1.angle_hold = Hold::zero_order;
  line("C(theta)", c);
  c.stage1.current_hold = Hold::zero_order;
  line("current and C(theta)", c);
  c = defaults();
  c.stage2.theta_hold = Hold::zero_order;
  c.stage2.torque_hold = Hold::zero_order;
  line("theta and torque (stage 2)", c);
  c = Cfg::paper();
  c.stage2.theta_hold = Hold::zero_order;
  c.stage2.torque_hold = Hold::zero_order;
  line("theta and torque, paper settings", c);
}

const Run& seeded(int seed) {
  static std::vector<Run> runs;
  if (runs.empty()) {
    for (int s = 1; s <= 9; ++s) {
      auto cfg = pmsm_test::paper_drive(true);
      cfg.noise.seed = static_cast<std::uint64_t>(s);
      runs.push_back(pmsm_test::record(cfg, 1.0, 0.1));
    }
  }
  return runs[static_cast<std::size_t>(seed - 1)];
}

// Over the nine seeds: the largest |relative error| at 1 s of each parameter, and the mean signed.
void seeds_row(const char* label, const Cfg& c) {
  double worst[6] = {0, 0, 0, 0, 0, 0}, mean[6] = {0, 0, 0, 0, 0, 0};
  for (int s = 1; s <= 9; ++s) {
    const Outcome o = evaluate<double>(c, seeded(s), 0.5, 0.6);
    for (int i = 0; i < 6; ++i) {
      worst[i] = std::max(worst[i], std::abs(o.final_signed.e[i]));
      mean[i] += o.final_signed.e[i] / 9;
    }
  }
  std::printf("| %s |", label);
  for (int i = 0; i < 6; ++i) std::printf(" %.2f (%+.2f) |", 100 * worst[i], 100 * mean[i]);
  std::printf("\n");
}

void noise() {
  std::printf(
      "\n## Paper's noise, seed 1: signed relative error at 1 s [%%]\n\n"
      "| settings | R | L | lambda_m | j | f | tau_L |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [label, c] : std::vector<std::pair<const char*, Cfg>>{
           {"paper", Cfg::paper()}, {"defaults", defaults()}}) {
    const Outcome o = evaluate<double>(c, pmsm_test::paper_run(true), 0.5, 0.6);
    std::printf("| %s |", label);
    for (int i = 0; i < 6; ++i) std::printf(" %+.2f |", 100 * o.final_signed.e[i]);
    std::printf("\n");
  }
  std::printf(
      "\n## Paper's noise, seed 1: largest relative error, stage 1 from 0.5 s, stage 2 "
      "from 0.6 s\n\n");
  header("settings");
  row("paper", evaluate<double>(Cfg::paper(), pmsm_test::paper_run(true), 0.5, 0.6));
  row("defaults", evaluate<double>(defaults(), pmsm_test::paper_run(true), 0.5, 0.6));
  row("defaults, float",
      evaluate<float>(pmsm_test::defaults<float>(5), pmsm_test::paper_run(true), 0.5, 0.6));
}

void levers() {
  std::printf(
      "\n## Paper's noise, seeds 1-9: largest |relative error| at 1 s over the seeds [%%] (mean "
      "signed error in brackets)\n\n"
      "| settings | R | L | lambda_m | j | f | tau_L |\n|---|---|---|---|---|---|---|\n");
  seeds_row("paper", Cfg::paper());
  Cfg c = Cfg::paper();
  c.stage1.drem.scaling.normalized = c.stage2.drem.scaling.normalized = true;
  seeds_row("paper + normalised gain", c);
  c.stage1.drem.equilibrated = c.stage2.drem.equilibrated = true;
  seeds_row("paper + normalised + equilibrated", c);
  c.stage1.drem.extension = c.stage2.drem.extension = Extension::kreisselmeier;
  seeds_row("... + accumulated (Kreisselmeier, a = 0), gamma 5", c);
  c.stage1.drem.gamma = c.stage2.drem.gamma = 500;
  seeds_row("... + gamma 500, starts 0.2 / 0.4 s", c);
  seeds_row("defaults (the above, automatic starts 0.3 s, per-unit-flux torque)", defaults());
  c = defaults();
  c.stage1.drem.forgetting = c.stage2.drem.forgetting = 2.0;
  seeds_row("defaults, forgetting 2 /s", c);
  c = defaults();
  c.stage1.post_filter = 0;
  seeds_row("defaults, no post-filter", c);
  c = defaults();
  c.stage1.drem.gamma = c.stage2.drem.gamma = 5;
  seeds_row("defaults, gamma 5", c);
  c = defaults();
  c.stage1.drem.extension = c.stage2.drem.extension = Extension::normal_equations;
  c.stage1.drem.refine = c.stage2.drem.refine = dremlib::Refine::none;
  seeds_row("defaults, instantaneous normal equations", c);
  c = defaults();
  c.stage2_torque = Stage2Torque::estimated_flux;
  seeds_row("defaults, torque from lambda-hat (eq. 13)", c);
}

void motors() {
  std::printf(
      "\n## Other motors, defaults with only pole_pairs: relative error at 1 s, largest of each "
      "stage from 0.5 s\n\n"
      "| motor | rate | scalar | R | L | lambda_m | j | f | tau_L | stage 1 max | stage 2 max "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  const auto ms = pmsm_test::other_motors();
  for (int m = 0; m < int(ms.size()); ++m) {
    for (double rate : {10e3, 20e3, 100e3}) {
      const Run& run = pmsm_test::motor_run(m, rate);
      for (bool fl : {false, true}) {
        if (fl && rate != 20e3) continue;
        const int np = ms[size_t(m)].motor.pole_pairs;
        const Outcome o = fl ? evaluate<float>(pmsm_test::defaults<float>(np), run, 0.5, 0.5)
                             : evaluate<double>(pmsm_test::defaults<double>(np), run, 0.5, 0.5);
        std::printf("| %s | %.0f kHz | %s |", ms[size_t(m)].name, rate / 1e3,
                    fl ? "float" : "double");
        for (int i = 0; i < 6; ++i) std::printf(" %+.1e |", o.final_signed.e[i]);
        std::printf(" %.1e | %.1e |\n", o.max_after1.stage1(), o.max_after2.stage2());
      }
    }
  }
  std::printf("\n| motor | max |i| [A] | max |u| [V] | max speed [rad/s] |\n|---|---|---|---|\n");
  for (int m = 0; m < int(ms.size()); ++m) {
    double mi = 0, mu = 0, mw = 0;
    for (const auto& r : pmsm_test::motor_run(m).rows) {
      mi = std::max(mi, std::hypot(r.i_alpha, r.i_beta));
      mu = std::max(mu, std::hypot(r.u_alpha, r.u_beta));
      mw = std::max(mw, std::abs(r.omega));
    }
    std::printf("| %s | %.2f | %.1f | %.0f |\n", ms[size_t(m)].name, mi, mu, mw);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  const std::vector<std::pair<std::string, std::function<void()>>> parts = {
      {"paper", paper}, {"holds", holds}, {"noise", noise}, {"levers", levers}, {"motors", motors}};
  bool any = false;
  for (const auto& [name, f] : parts) {
    if (what == "all" || what == name) {
      f();
      any = true;
    }
  }
  if (!any) {
    std::fprintf(stderr, "usage: drem_pmsm_figures [paper|holds|noise|levers|motors|all]\n");
    return 2;
  }
  return 0;
}

// embedded/program.hpp: what the Cortex-M4F program computes, shared with the host float build
// that checks it. It runs the PMSM estimator (both stages, drem's defaults, float) over the
// recorded drive samples of DREM_SAMPLES_INC, as the surface model and as the salient one
// (motor.salient) side by side, and emits one line per reported sample,
// "k R L lambda_m j f tau_L R' Ld Lq lambda_m' j' f' tau_L'" (the primed: the salient model's),
// each value as its float bit pattern. Each update is timed by the sink's tick counter (the
// target's SysTick, which under qemu's -icount advances with the instructions executed; the host
// counts nothing), and the totals and largest counts per update of each estimator close the
// output: "cost NAME updates total_ticks worst_ticks worst_ticks_after_warm_up", then the ticks of
// a loop of known length ("calibration INSTRUCTIONS TICKS", main.cpp).
#pragma once

#include <cmath>
#include <cstdint>

#include "drem/models/pmsm/pmsm.hpp"
#include "semihosting.hpp"

namespace dremlib::embedded {

namespace samples {
#include DREM_SAMPLES_INC  // defines: constexpr int count; constexpr double rate; data[][5]
}

/// Ticks per update of one estimator: their sum, the largest, and the largest after the first
/// `warm` updates (the start-up: the filters' coefficients for the first steps, the first
/// extension).
struct Cost {
  static constexpr int warm = 1000;
  std::uint64_t total = 0;
  std::uint32_t worst = 0, worst_after_warm = 0;
  void add(int k, std::uint32_t ticks) {
    total += ticks;
    if (ticks > worst) worst = ticks;
    if (k >= warm && ticks > worst_after_warm) worst_after_warm = ticks;
  }
};

template <typename Sink>
void put_cost(Sink& sink, const char* name, int updates, const Cost& c) {
  char buf[96] = "cost ";
  char* p = buf + 5;
  while (*name) *p++ = *name++;
  *p++ = ' ';
  p = put_uint(p, static_cast<std::uint32_t>(updates));
  *p++ = ' ';
  p = put_uint(p, static_cast<std::uint32_t>(c.total));
  *p++ = ' ';
  p = put_uint(p, c.worst);
  *p++ = ' ';
  p = put_uint(p, c.worst_after_warm);
  *p++ = '\n';
  *p = '\0';
  sink.line(buf);
}

/// Sink: line(const char*) prints a line; ticks() reads a free-running counter of 24 bits
/// (elapsed counts are taken modulo 2^24).
template <typename Sink>
int run_program(Sink& sink) {
  using S = float;
  pmsm::Config<S> cfg;
  cfg.pole_pairs = 5;
  pmsm::Estimator<S> est(cfg);
  cfg.salient = true;
  pmsm::Estimator<S> salient(cfg);
  char buf[160];
  bool finite = true;
  Cost surface_cost, salient_cost;
  constexpr std::uint32_t mask = 0xFFFFFFu;
  for (int k = 0; k < samples::count; ++k) {
    const float* d = samples::data[k];
    const pmsm::Sample<S> s{k / samples::rate, d[0], d[1], d[2], d[3], d[4]};
    const std::uint32_t t0 = sink.ticks();
    const auto& e = est.update(s);
    const std::uint32_t t1 = sink.ticks();
    const auto& q = salient.update(s);
    const std::uint32_t t2 = sink.ticks();
    surface_cost.add(k, (t1 - t0) & mask);
    salient_cost.add(k, (t2 - t1) & mask);
    if (k % 1000 == 999 || k == samples::count - 1) {
      const S v[13] = {e.R,   e.L,   e.lambda_m, e.j, e.f, e.tau_L, q.R,
                       q.L_d, q.L_q, q.lambda_m, q.j, q.f, q.tau_L};
      char* p = put_uint(buf, static_cast<std::uint32_t>(k));
      for (S x : v) {
        *p++ = ' ';
        p = put_hex(p, x);
        finite = finite && std::isfinite(x);
      }
      *p++ = '\n';
      *p = '\0';
      sink.line(buf);
    }
  }
  put_cost(sink, "surface", samples::count, surface_cost);
  put_cost(sink, "salient", samples::count, salient_cost);
  return finite ? 0 : 1;
}

}  // namespace dremlib::embedded

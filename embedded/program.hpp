// embedded/program.hpp: what the Cortex-M4F program computes, shared with the host float build
// that checks it. It runs the PMSM estimator (both stages, drem's defaults, float) over the
// recorded drive samples of DREM_SAMPLES_INC, as the surface model and as the salient one
// (motor.salient) side by side, and emits one line per reported sample,
// "k R L lambda_m j f tau_L R' Ld Lq lambda_m' j' f' tau_L' j'' f'' tau_L''" (the primed: the
// salient model's; the doubly primed: the mechanical model's on its own, drem's defaults, from the
// angle and the electromagnetic torque of the measured currents and the motor's flux linkage),
// each value as its float bit pattern. Each update is timed by the sink's tick counter (the
// target's SysTick, which under qemu's -icount advances with the instructions executed; the host
// counts nothing), and the totals and largest counts per update of each estimator close the
// output: "cost NAME updates total_ticks worst_ticks worst_ticks_after_warm_up", then the ticks of
// a loop of known length ("calibration INSTRUCTIONS TICKS", main.cpp). A third estimator runs the
// surface model by its two halves (update_filters, update_estimate, both every sample), each
// timed ("cost surface_filters", "cost surface_estimate"), its estimate held to update()'s bit for
// bit ("split_mismatches N", which must be 0) and the interrupt half's stack measured
// ("filters_stack_bytes N"); and the cosine and sine of the electrical angle are timed alone
// ("cost cosf_sinf"). (What the interrupt half costs with float time stamps, without the
// software double, is the profile's: embedded/profile.cpp.) Then the chirp estimator and the
// timevarying one, each with drem's defaults in float, over their recorded samples (the chirp of
// [Korotina2020]'s example with noise; the Nomoto example of [Dang2021]), each timed ("cost
// chirp", "cost timevarying") and reported every 1000th sample as "chirp k A omega0 phi w" and
// "timevarying k a a' b b' e0 w".
#pragma once

#include <cmath>
#include <cstdint>

#include "drem/models/chirp/estimator.hpp"
#include "drem/models/mechanical/mechanical.hpp"
#include "drem/models/pmsm/pmsm.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "semihosting.hpp"

namespace dremlib::embedded {

namespace samples {
// defines: count, rate, pole_pairs, lambda_m, data[][5]; chirp_count, chirp_rate, chirp_t0,
// chirp_y[]; nomoto_count, nomoto_rate, nomoto_data[][2]
#include DREM_SAMPLES_INC
}  // namespace samples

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
void put_count(Sink& sink, const char* name, std::uint32_t value) {
  char buf[64];
  char* p = buf;
  while (*name) *p++ = *name++;
  *p++ = ' ';
  p = put_uint(p, value);
  *p++ = '\n';
  *p = '\0';
  sink.line(buf);
}

/// The estimates of two estimators agree bit for bit (the fields the program reports, and the
/// reports of both stages).
template <typename E>
bool same_bits(const E& a, const E& b) {
  const float x[] = {a.R, a.L, a.lambda_m, a.j, a.f, a.tau_L, a.stage1.w, a.stage2.w};
  const float y[] = {b.R, b.L, b.lambda_m, b.j, b.f, b.tau_L, b.stage1.w, b.stage2.w};
  for (int i = 0; i < 8; ++i) {
    if (float_bits(x[i]) != float_bits(y[i])) return false;
  }
  return a.stage1.converged == b.stage1.converged && a.stage2.converged == b.stage2.converged;
}

/// Prints "NAME k v..." ("k v..." without a name), each value as its bit pattern; false if a
/// value is not finite.
template <typename Sink, int N>
bool put_row(Sink& sink, const char* name, int k, const float (&v)[N]) {
  char buf[192];
  char* p = buf;
  if (name) {
    while (*name) *p++ = *name++;
    *p++ = ' ';
  }
  p = put_uint(p, static_cast<std::uint32_t>(k));
  bool finite = true;
  for (float x : v) {
    *p++ = ' ';
    p = put_hex(p, x);
    finite = finite && std::isfinite(x);
  }
  *p++ = '\n';
  *p = '\0';
  sink.line(buf);
  return finite;
}

/// The chirp (defaults, float values, double time stamps) over the recorded chirp; its cost.
template <typename Sink>
bool run_chirp(Sink& sink) {
  static chirp::Estimator<float> est{chirp::Config<float>{}};  // n = 3, t0 = 1: the example's
  Cost cost;
  bool finite = true;
  constexpr std::uint32_t mask = 0xFFFFFFu;
  for (int k = 0; k < samples::chirp_count; ++k) {
    const chirp::Sample<float> s{samples::chirp_t0 + k / samples::chirp_rate, samples::chirp_y[k]};
    const std::uint32_t t0 = sink.ticks();
    const auto& e = est.update(s);
    const std::uint32_t t1 = sink.ticks();
    cost.add(k, (t1 - t0) & mask);
    if (k % 1000 == 999 || k == samples::chirp_count - 1) {
      const float v[] = {e.A, e.omega0, e.phi, e.w};
      finite = put_row(sink, "chirp", k, v) && finite;
    }
  }
  put_cost(sink, "chirp", samples::chirp_count, cost);
  return finite;
}

/// The timevarying model (the example's a, b linear in t, f = (y|y|, u), drem's default
/// settings, float values, double time stamps) over the recorded Nomoto run; its cost.
template <typename Sink>
bool run_timevarying(Sink& sink) {
  static timevarying::Estimator<float> est{[] {
    auto c = timevarying::Config<float>::paper();
    c.estimator = timevarying::Settings<float>{};
    return c;
  }()};
  Cost cost;
  bool finite = true;
  constexpr std::uint32_t mask = 0xFFFFFFu;
  for (int k = 0; k < samples::nomoto_count; ++k) {
    const float y = samples::nomoto_data[k][0];
    timevarying::Sample<float> s;
    s.t = k / samples::nomoto_rate;
    s.y = y;
    s.f[0] = y * std::abs(y);
    s.f[1] = samples::nomoto_data[k][1];
    const std::uint32_t t0 = sink.ticks();
    const auto& e = est.update(s);
    const std::uint32_t t1 = sink.ticks();
    cost.add(k, (t1 - t0) & mask);
    if (k % 1000 == 999 || k == samples::nomoto_count - 1) {
      const float v[] = {e.value(0),    e.value(0, 1),   e.value(1),
                         e.value(1, 1), e.initial_error, e.w};
      finite = put_row(sink, "timevarying", k, v) && finite;
    }
  }
  put_cost(sink, "timevarying", samples::nomoto_count, cost);
  return finite;
}

/// Sink: line(const char*) prints a line; ticks() reads a free-running counter of 24 bits
/// (elapsed counts are taken modulo 2^24); paint_stack() and stack_used() measure the stack a
/// call between them takes (bytes; the host: 0).
template <typename Sink>
int run_program(Sink& sink) {
  using S = float;
  pmsm::Config<S> cfg;
  cfg.pole_pairs = samples::pole_pairs;
  // Static, as a drive would keep them: the stack is the calls' own (.bss holds the estimators).
  static pmsm::Estimator<S> est(cfg);
  // The same surface model run by the halves, both every sample: update_filters (the interrupt's
  // part) and update_estimate (the background loop's) timed apart, their result against
  // update()'s, and the interrupt half's stack.
  static pmsm::Estimator<S> split(cfg);
  cfg.salient = true;
  static pmsm::Estimator<S> salient(cfg);
  // The mechanical model on its own ("cost mechanical"): the same class as the PMSM's stage 2.
  static mechanical::Estimator<S> mech{mechanical::Config<S>{}};
  // Its torque from the currents: p lambda_m i_q times the Clarke convention's factor.
  const float k_t =
      float(samples::pole_pairs * samples::lambda_m) * pmsm::torque_factor<S>(cfg.clarke);
  // What the cosine and sine of the electrical angle cost on this core (newlib's), which a
  // drive's FOC has computed already.
  Cost trig_cost, mech_cost;
  float trig_sum = 0.0f;  // used below, so that the calls are kept
  bool finite = true;
  Cost surface_cost, salient_cost, filters_cost, estimate_cost;
  std::uint32_t mismatches = 0, filters_stack = 0;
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
    const bool measure_stack = k % 1000 == 500 || k < 2;
    if (measure_stack) sink.paint_stack();
    const std::uint32_t t3 = sink.ticks();
    split.update_filters(s);
    const std::uint32_t t4 = sink.ticks();
    if (measure_stack) {
      const std::uint32_t used = sink.stack_used();
      if (used > filters_stack) filters_stack = used;
    }
    const std::uint32_t t5 = sink.ticks();
    split.update_estimate();
    const std::uint32_t t6 = sink.ticks();
    filters_cost.add(k, (t4 - t3) & mask);
    estimate_cost.add(k, (t6 - t5) & mask);
    if (!same_bits(split.estimate(), e)) ++mismatches;
    // Through volatile variables, so that the compiler keeps the two calls between the counter's
    // reads (they are pure: it may move them otherwise).
    static volatile float trig_in, trig_cos, trig_sin;
    trig_in = float(cfg.pole_pairs) * d[0];
    const std::uint32_t t7 = sink.ticks();
    const float electrical = trig_in;
    trig_cos = std::cos(electrical);
    trig_sin = std::sin(electrical);
    const std::uint32_t t8 = sink.ticks();
    const float cos_e = trig_cos, sin_e = trig_sin;
    trig_sum += cos_e + sin_e;
    trig_cost.add(k, (t8 - t7) & mask);
    // The torque (the caller's computation, not timed), i_q = -sin(e) i_alpha + cos(e) i_beta.
    const float i_q = -sin_e * d[1] + cos_e * d[2];
    const mechanical::Sample<S> m{s.t, d[0], k_t * i_q};
    const std::uint32_t t9 = sink.ticks();
    const auto& me = mech.update(m);
    const std::uint32_t t10 = sink.ticks();
    mech_cost.add(k, (t10 - t9) & mask);
    if (k % 1000 == 999 || k == samples::count - 1) {
      const S v[16] = {e.R,   e.L,        e.lambda_m, e.j, e.f,     e.tau_L, q.R,  q.L_d,
                       q.L_q, q.lambda_m, q.j,        q.f, q.tau_L, me.j,    me.f, me.tau_L};
      finite = put_row(sink, nullptr, k, v) && finite;
    }
  }
  put_cost(sink, "surface", samples::count, surface_cost);
  put_cost(sink, "salient", samples::count, salient_cost);
  put_cost(sink, "surface_filters", samples::count, filters_cost);
  put_cost(sink, "surface_estimate", samples::count, estimate_cost);
  finite = finite && std::isfinite(trig_sum);
  put_cost(sink, "cosf_sinf", samples::count, trig_cost);
  put_cost(sink, "mechanical", samples::count, mech_cost);
  put_count(sink, "split_mismatches", mismatches);
  put_count(sink, "filters_stack_bytes", filters_stack);
  finite = run_chirp(sink) && finite;
  finite = run_timevarying(sink) && finite;
  return finite && mismatches == 0 ? 0 : 1;
}

}  // namespace dremlib::embedded

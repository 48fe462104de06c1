// embedded/program.hpp: what the Cortex-M4F program computes, shared with the host float build
// that checks it. It runs the PMSM estimator (both stages, drem's defaults, float) over the
// recorded drive samples of DREM_SAMPLES_INC, as the surface model and as the salient one
// (motor.salient) side by side, and emits one line per reported sample,
// "k R L lambda_m j f tau_L R' Ld Lq lambda_m' j' f' tau_L'" (the primed: the salient model's),
// each value as its float bit pattern.
#pragma once

#include <cmath>
#include <cstdint>

#include "drem/models/pmsm/pmsm.hpp"
#include "semihosting.hpp"

namespace dremlib::embedded {

namespace samples {
#include DREM_SAMPLES_INC  // defines: constexpr int count; constexpr double rate; data[][5]
}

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
  for (int k = 0; k < samples::count; ++k) {
    const float* d = samples::data[k];
    const pmsm::Sample<S> s{k / samples::rate, d[0], d[1], d[2], d[3], d[4]};
    const auto& e = est.update(s);
    const auto& q = salient.update(s);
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
  return finite ? 0 : 1;
}

}  // namespace dremlib::embedded

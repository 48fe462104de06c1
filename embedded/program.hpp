// embedded/program.hpp: what the Cortex-M4F program computes, shared with the host float build
// that checks it. It runs a DREM estimator in float over the recorded samples of DREM_SAMPLES_INC
// and emits one line per reported sample: "k v1 v2 ..." with each value as its float bit pattern.
#pragma once

#include <cstdint>

#include "drem/drem.hpp"
#include "semihosting.hpp"

namespace dremlib::embedded {

namespace samples {
#include DREM_SAMPLES_INC  // defines: constexpr int count; constexpr float h; const float data[][4];
}

/// Generic DREM (Kreisselmeier, mixing, finite-time) on y = phi^T theta, phi = (s0, s1, s2).
template <typename Sink>
int run_program(Sink& sink) {
  using S = float;
  Kreisselmeier<S, 3> ext(S(1));
  typename FiniteTime<S, 3>::Config cfg(3, S(50));
  cfg.scaling.normalized = true;
  FiniteTime<S, 3> est(cfg);
  if (!est.valid()) return 1;
  const auto row = [](int k) {
    return Eigen::Matrix<S, 1, 3>(samples::data[k][0], samples::data[k][1], samples::data[k][2]);
  };
  ext.reset(row(0), Eigen::Matrix<S, 1, 1>(samples::data[0][3]));
  char buf[64];
  for (int k = 1; k < samples::count; ++k) {
    const auto& sq = ext.step(row(k), Eigen::Matrix<S, 1, 1>(samples::data[k][3]), samples::h);
    const auto mixed = mix(sq.m, sq.n);
    est.update(mixed.delta, mixed.z, samples::h);
    if (k % 500 == 0 || k == samples::count - 1) {
      char* p = put_uint(buf, static_cast<std::uint32_t>(k));
      for (int i = 0; i < 3; ++i) {
        *p++ = ' ';
        p = put_hex(p, est.theta()(i));
      }
      *p++ = '\n';
      *p = '\0';
      sink.line(buf);
    }
  }
  return est.converged() ? 0 : 1;
}

}  // namespace dremlib::embedded

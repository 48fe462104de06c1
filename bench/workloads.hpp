// bench/workloads.hpp: the per-sample workloads that both the Google Benchmark suite and the
// instruction counter (count_instructions.cpp, run under callgrind) measure. Each workload owns
// recorded samples and a warmed-up estimator; step() is one update on the next sample.
#pragma once

#include <cmath>
#include <vector>

#include "drem/drem.hpp"

namespace dremlib::bench {

/// generic_drem_p3: y = phi^T theta, phi = (sin t, cos 2t, 1), theta = (1, 2, 3), Kreisselmeier
/// extension a = 1, dt = 1e-4, gradient gain 1e3: extension + mixing + estimator per sample.
template <typename S>
class GenericDremP3 {
 public:
  static constexpr int n = 4096;
  GenericDremP3() : phi_(n), y_(n), ext_(S(1)), est_(GradientConfig<S, 3>(3, S(1e3))) {
    const Eigen::Matrix<S, 3, 1> theta(1, 2, 3);
    for (int k = 0; k < n; ++k) {
      const double t = k * 1e-4;
      phi_[k] << S(std::sin(t)), S(std::cos(2 * t)), S(1);
      y_[k] = phi_[k] * theta;
    }
    ext_.reset(phi_[0], y_[0]);
    for (int k = 1; k < n; ++k) step();  // warm up
  }
  void step() {
    const auto& sq = ext_.step(phi_[k_], y_[k_], h_);
    const auto mixed = mix(sq.m, sq.n);
    est_.update(mixed.delta, mixed.z, h_);
    k_ = (k_ + 1) & (n - 1);
  }
  const auto& theta() const { return est_.theta(); }

 private:
  std::vector<Eigen::Matrix<S, 1, 3>> phi_;
  std::vector<Eigen::Matrix<S, 1, 1>> y_;
  Kreisselmeier<S, 3> ext_;
  Gradient<S, 3> est_;
  S h_ = S(1e-4);
  int k_ = 0;
};

}  // namespace dremlib::bench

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

/// euler_drem_p3: generic_drem_p3's loop as a textbook writes it, the reference of its time: the
/// same samples, extension, gain and mixing, with forward-Euler steps of the extension and the
/// gradient instead of the exact ones, the symmetric extension's 6 distinct entries written out
/// and mixed by their closed-form cofactors (mix_symmetric), fixed sizes throughout. What
/// generic_drem_p3 adds is what exactness costs: the exact steps' exponentials and divisions, the
/// checks of non-finite input, and the state they keep.
template <typename S>
class EulerDremP3 {
 public:
  static constexpr int n = GenericDremP3<S>::n;
  EulerDremP3() : phi_(n), y_(n) {
    const Eigen::Matrix<S, 3, 1> theta(1, 2, 3);
    for (int k = 0; k < n; ++k) {
      const double t = k * 1e-4;
      phi_[k] << S(std::sin(t)), S(std::cos(2 * t)), S(1);
      y_[k] = phi_[k].dot(theta);
    }
    e_.setZero();
    theta_.setZero();
    for (int k = 1; k < n; ++k) step();  // warm up
  }
  void step() {
    const Eigen::Matrix<S, 1, 3>& p = phi_[k_];
    const S y = y_[k_];
    // Psi' = -a Psi + phi^T phi, N' = -a N + phi^T y (a = 1), PackedKreisselmeier's order.
    const S prod[9] = {p(0) * p(0), p(1) * p(0), p(2) * p(0), p(1) * p(1), p(2) * p(1),
                       p(2) * p(2), p(0) * y,    p(1) * y,    p(2) * y};
    for (int i = 0; i < 9; ++i) e_(i) += h_ * (prod[i] - e_(i));
    Eigen::Matrix<S, 3, 1> z;
    const S delta = mix_symmetric(e_, z);
    theta_ += (h_ * gain_ * delta) * (z - delta * theta_);  // theta' = g Delta (Z - Delta theta)
    k_ = (k_ + 1) & (n - 1);
  }
  const Eigen::Matrix<S, 3, 1>& theta() const { return theta_; }

 private:
  std::vector<Eigen::Matrix<S, 1, 3>> phi_;
  std::vector<S> y_;
  Eigen::Matrix<S, 9, 1> e_;
  Eigen::Matrix<S, 3, 1> theta_;
  S h_ = S(1e-4), gain_ = S(1e3);
  int k_ = 0;
};

}  // namespace dremlib::bench

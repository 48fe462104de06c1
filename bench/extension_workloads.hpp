// bench/extension_workloads.hpp: the Kreisselmeier extension and the mixing of a q x q regression
// (q = 3, 4, 5), in two forms on the same samples, so that benchmarks and instruction counts
// compare them (regression/kreisselmeier.hpp): `full`, Kreisselmeier and mix(); `packed`,
// PackedKreisselmeier with mix_symmetric() for q = 3, with mix() of the unpacked Psi beyond.
// y = phi theta, phi = (sin t, cos 2t, ..., sin((q-1) t) or cos, 1), theta = (1, ..., q), a = 1,
// dt = 1e-4.
#pragma once

#include <cmath>
#include <vector>

#include "drem/drem.hpp"

namespace dremlib::bench {

template <typename S, int Q, bool Packed>
class ExtensionMix {
 public:
  static constexpr int n = 4096;
  using Row = Eigen::Matrix<S, 1, Q>;
  using Vec = Vector<S, Q>;
  using Entries = typename PackedKreisselmeier<S, Q>::Packed;

  ExtensionMix() : phi_(n), y_(n), full_(S(1)), packed_(S(1)) {
    Vec theta;
    for (int i = 0; i < Q; ++i) theta(i) = S(i + 1);
    for (int k = 0; k < n; ++k) {
      const double t = k * 1e-4;
      for (int i = 0; i + 1 < Q; ++i)
        phi_[k](i) = S(i % 2 == 0 ? std::sin((i + 1) * t) : std::cos((i + 1) * t));
      phi_[k](Q - 1) = S(1);
      y_[k] = phi_[k].dot(theta);
    }
    if constexpr (Packed) {
      packed_.reset(phi_[0].transpose(), y_[0]);
    } else {
      full_.reset(phi_[0], Eigen::Matrix<S, 1, 1>(y_[0]));
    }
    for (int k = 1; k < n; ++k) step();  // warm up
  }

  void step() {
    if constexpr (Packed) {
      const Entries& e = packed_.step(phi_[k_].transpose(), y_[k_], h_);
      if constexpr (Q == 3) {
        delta_ = mix_symmetric(e, z_);
      } else {
        const auto mixed = mix(PackedKreisselmeier<S, Q>::psi(e), e.template tail<Q>());
        delta_ = mixed.delta;
        z_ = mixed.z;
      }
    } else {
      const auto& sq = full_.step(phi_[k_], Eigen::Matrix<S, 1, 1>(y_[k_]), h_);
      const auto mixed = mix(sq.m, sq.n);
      delta_ = mixed.delta;
      z_ = mixed.z;
    }
    k_ = (k_ + 1) & (n - 1);
  }
  const Vec& theta() const { return z_; }
  S value() const { return delta_; }

 private:
  std::vector<Row> phi_;
  std::vector<S> y_;
  Kreisselmeier<S, Q> full_;
  PackedKreisselmeier<S, Q> packed_;
  Vec z_ = Vec::Zero();
  S delta_ = S(0);
  S h_ = S(1e-4);
  int k_ = 0;
};

}  // namespace dremlib::bench

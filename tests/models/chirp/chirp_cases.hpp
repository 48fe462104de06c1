// Records of y = A sin(w0 t^n + phi) for the chirp tests and figures: the paper's example and the
// cases it does not have, run through an estimator, errors measured against the closed form.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "drem/models/chirp/estimator.hpp"
#include "drem/sim/chirp.hpp"
#include "sanitized.hpp"

namespace chirp_test {

using dremlib::sim::PowerLawChirp;

/// Under AddressSanitizer the statistical tests run fewer seeds and cases.
using dremlib::test::kSanitized;

/// A sampled record: signal, rate, span, white noise (standard deviation as a share of A).
struct Record {
  PowerLawChirp signal;
  double rate = 10000.0;  // Hz
  double t0 = 1.0;
  double t_end = 8.0;
  double noise = 0.0;  // sd / A
  std::uint64_t seed = 1;

  long samples() const { return std::lround((t_end - t0) * rate) + 1; }
  /// t_k = t0 + k / rate in long double, so that the time stamps are exact to double rounding.
  long double time(long k) const { return t0 + static_cast<long double>(k) / rate; }
};

/// The paper's example ([Korotina2020]): n = 3, A = 1.5, w0 = 2.1, phi = 0, from t0 = 1, at 10 kHz.
inline Record paper_example() {
  return Record{};
}

/// A case the paper does not have: non-integer n, phi != 0, 2 kHz to t = 12 s.
inline Record non_integer_case() {
  Record r;
  r.signal = PowerLawChirp{1.5, 1.2, 2.5, 1.0};
  r.rate = 2000.0;
  r.t_end = 12.0;
  return r;
}

/// The long record: n = 1.5, A = 1, w0 = 2.1, 1 kHz from t = 1 s to 1e4 s (~1e7 samples).
inline Record long_record() {
  Record r;
  r.signal = PowerLawChirp{1.0, 2.1, 1.5, 0.0};
  r.rate = 1000.0;
  r.t_end = 1e4;
  return r;
}

/// Paper settings with n (and t0) of the record.
template <typename S>
dremlib::chirp::Config<S> config_for(const Record& r) {
  auto c = dremlib::chirp::Config<S>::paper();
  c.n = S(r.signal.n);
  c.t0 = S(r.t0);
  return c;
}

/// Errors of one estimate: relative for A and w0, wrapped to [0, pi] for phi, and the largest
/// error of theta = x(anchor) relative to the truth at the estimate's anchor.
struct Errors {
  double A = 0, omega0 = 0, phi = 0;
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();
};

/// Errors of A, omega0 and phi only (cheap: no closed form to evaluate).
template <typename E>
Errors parameter_errors(const E& e, const PowerLawChirp& sig) {
  Errors r;
  r.A = std::abs(double(e.A) - sig.A) / sig.A;
  r.omega0 = std::abs(double(e.omega0) - sig.omega0) / sig.omega0;
  r.phi = std::abs(std::remainder(double(e.phi) - sig.phi, 2 * std::numbers::pi));
  return r;
}

template <typename E>
Errors errors(const E& e, const PowerLawChirp& sig) {
  Errors r = parameter_errors(e, sig);
  const Eigen::Vector3d truth = sig.state(static_cast<long double>(e.anchor));
  for (int i = 0; i < 3; ++i) r.theta(i) = std::abs(double(e.theta(i)) - truth(i));
  return r;
}

/// Largest errors over [from, to].
struct MaxErrors {
  double A = 0, omega0 = 0, phi = 0;
  long counted = 0;
  bool all_finite = true;
  void take(const Errors& e) {
    A = std::max(A, e.A);
    omega0 = std::max(omega0, e.omega0);
    phi = std::max(phi, e.phi);
    ++counted;
  }
};

/// Runs the record through an estimator; on_sample(t, estimate) sees every update.
template <typename Est, typename F>
void run(Est& est, const Record& r, F&& on_sample) {
  dremlib::sim::GaussianNoise noise(r.seed);
  using Sample = typename Est::Sample;
  using S = decltype(Sample{}.y);
  using T = decltype(Sample{}.t);
  const long n = r.samples();
  for (long k = 0; k < n; ++k) {
    const long double t = r.time(k);
    double y = r.signal.value(t);
    if (r.noise > 0) y += noise(r.noise * r.signal.A);
    const auto& e = est.update(Sample{static_cast<T>(t), static_cast<S>(y)});
    on_sample(static_cast<double>(t), e);
  }
}

/// Max errors of A, w0, phi over [from, to] and whether every estimate stayed finite.
template <typename Est>
MaxErrors max_errors(Est& est, const Record& r, double from, double to) {
  MaxErrors m;
  run(est, r, [&](double t, const auto& e) {
    if (!std::isfinite(double(e.A)) || !std::isfinite(double(e.omega0)) ||
        !std::isfinite(double(e.phi)))
      m.all_finite = false;
    if (t >= from && t <= to) m.take(errors(e, r.signal));
  });
  return m;
}

}  // namespace chirp_test

// Core benchmarks: one iteration is one update of a warmed-up estimator on recorded samples.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "drem/drem.hpp"

namespace {

// generic_drem_p3: y = phi^T theta, phi = (sin t, cos 2t, 1), theta = (1, 2, 3), Kreisselmeier
// extension a = 1, dt = 1e-4, gradient gain 1e3: extension + mixing + estimator per sample.
template <typename S>
void generic_drem_p3(benchmark::State& state) {
  constexpr int n = 4096;
  const S h = S(1e-4);
  std::vector<Eigen::Matrix<S, 1, 3>> phi(n);
  std::vector<Eigen::Matrix<S, 1, 1>> y(n);
  const Eigen::Matrix<S, 3, 1> theta(1, 2, 3);
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-4;
    phi[k] << S(std::sin(t)), S(std::cos(2 * t)), S(1);
    y[k] = phi[k] * theta;
  }
  dremlib::Kreisselmeier<S, 3> ext(S(1));
  dremlib::Gradient<S, 3> est(dremlib::GradientConfig<S, 3>(3, S(1e3)));
  ext.reset(phi[0], y[0]);
  for (int k = 1; k < n; ++k) {  // warm up
    const auto& sq = ext.step(phi[k], y[k], h);
    const auto mixed = dremlib::mix(sq.m, sq.n);
    est.update(mixed.delta, mixed.z, h);
  }
  int k = 0;
  for (auto _ : state) {
    const auto& sq = ext.step(phi[k], y[k], h);
    const auto mixed = dremlib::mix(sq.m, sq.n);
    est.update(mixed.delta, mixed.z, h);
    benchmark::DoNotOptimize(est.theta().data());
    k = (k + 1) & (n - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(generic_drem_p3<double>)->Name("generic_drem_p3/double");
BENCHMARK(generic_drem_p3<float>)->Name("generic_drem_p3/float");

template <typename S>
void mix_q(benchmark::State& state) {
  const int q = static_cast<int>(state.range(0));
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> m(q, q);
  Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 6, 1> nv(q);
  for (int i = 0; i < q; ++i) {
    nv(i) = S(1 + i);
    for (int j = 0; j < q; ++j) m(i, j) = S(1) / S(1 + i + j);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.data());
    const auto mixed = dremlib::mix(m, nv);
    benchmark::DoNotOptimize(mixed.delta);
  }
}
BENCHMARK(mix_q<double>)->Name("mix_runtime_q/double")->DenseRange(1, 6);

template <typename S>
void finite_time_generator_step(benchmark::State& state) {
  dremlib::Generator<S, 4> gen;
  gen.add_polynomial(1).add_polynomial(1);
  dremlib::FiniteTime<S, 4> est(typename dremlib::FiniteTime<S, 4>::Config(gen, S(1000)));
  const Eigen::Matrix<S, 4, 1> z(S(0.1), S(0.2), S(0.3), S(0.4));
  for (auto _ : state) {
    est.update(S(0.01), z, S(1e-3));
    benchmark::DoNotOptimize(est.theta().data());
  }
}
BENCHMARK(finite_time_generator_step<double>)->Name("finite_time_generator_q4/double");

}  // namespace

// Core benchmarks: one iteration is one update of a warmed-up estimator on recorded samples. The
// generic DREM loop, the PMSM and the core blocks here; the chirp, timevarying and mechanical
// models in bench_models.cpp (two units, which the two cores of the test machine compile at once).
#include <benchmark/benchmark.h>

#include "model_workloads.hpp"
#include "run_model.hpp"
#include "workloads.hpp"

namespace {

template <typename W>
void run(benchmark::State& state) {
  W w;
  for (auto _ : state) {
    w.step();
    benchmark::DoNotOptimize(w.theta().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(run<dremlib::bench::GenericDremP3<double>>)->Name("generic_drem_p3/double");
BENCHMARK(run<dremlib::bench::GenericDremP3<float>>)->Name("generic_drem_p3/float");
BENCHMARK(run<dremlib::bench::EulerDremP3<double>>)->Name("euler_drem_p3/double");

using dremlib::bench::run_model;
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double>>)->Name("pmsm_update/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<float>>)->Name("pmsm_update/float");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double, false>>)
    ->Name("pmsm_update_defaults/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double, false, true>>)
    ->Name("pmsm_update_salient/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<float, false, true>>)
    ->Name("pmsm_update_salient/float");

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

// Core benchmarks: one iteration is one update of a warmed-up estimator on recorded samples.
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

using dremlib::bench::run_model;
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double>>)->Name("pmsm_update/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<float>>)->Name("pmsm_update/float");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double, false>>)
    ->Name("pmsm_update_defaults/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<double, false, true>>)
    ->Name("pmsm_update_salient/double");
BENCHMARK(run_model<dremlib::bench::PmsmUpdate<float, false, true>>)
    ->Name("pmsm_update_salient/float");
BENCHMARK(run_model<dremlib::bench::ChirpUpdate<double>>)->Name("chirp_update/double");
BENCHMARK(run_model<dremlib::bench::ChirpUpdate<float>>)->Name("chirp_update/float");
BENCHMARK(run_model<dremlib::bench::ChirpDefaultsUpdate<double>>)
    ->Name("chirp_update_defaults/double");
BENCHMARK(run_model<dremlib::bench::ChirpDefaultsUpdate<float>>)
    ->Name("chirp_update_defaults/float");
BENCHMARK(run_model<dremlib::bench::TimevaryingUpdate<double>>)->Name("timevarying_update/double");
BENCHMARK(run_model<dremlib::bench::TimevaryingUpdate<float>>)->Name("timevarying_update/float");
BENCHMARK(run_model<dremlib::bench::TimevaryingUpdate<double, false>>)
    ->Name("timevarying_update_defaults/double");
BENCHMARK(run_model<dremlib::bench::MechanicalUpdate<double>>)->Name("mechanical_update/double");
BENCHMARK(run_model<dremlib::bench::MechanicalUpdate<double, false>>)
    ->Name("mechanical_update_defaults/double");
BENCHMARK(run_model<dremlib::bench::AxisUpdate<double, dremlib::mechanical::Friction::viscous>>)
    ->Name("mechanical_update_viscous_axis/double");
BENCHMARK(run_model<dremlib::bench::AxisUpdate<double, dremlib::mechanical::Friction::coulomb>>)
    ->Name("mechanical_update_coulomb/double");
BENCHMARK(run_model<dremlib::bench::AxisUpdate<double, dremlib::mechanical::Friction::asymmetric>>)
    ->Name("mechanical_update_asymmetric/double");

// Cost per sample against the length of the record already run (state.range(0) samples).
template <typename S>
void mechanical_after(benchmark::State& state) {
  dremlib::bench::MechanicalAfter<S> w(state.range(0));
  for (auto _ : state) {
    w.step();
    benchmark::DoNotOptimize(w.value());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(mechanical_after<double>)
    ->Name("scaling/mechanical_update_after_samples/double")
    ->Arg(1000)
    ->Arg(100000)
    ->Arg(10000000);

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

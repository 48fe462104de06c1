// Model benchmarks (bench_core.cpp has the rest): the chirp, timevarying and mechanical models, one
// iteration one update of a warmed-up estimator on recorded samples (model_workloads.hpp).
#include <benchmark/benchmark.h>

#include "model_workloads.hpp"
#include "run_model.hpp"

namespace {

using dremlib::bench::run_model;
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

}  // namespace

// The Kreisselmeier extension and mixing alone, the full and the packed form on the same samples
// (extension_workloads.hpp). A binary of its own, so that these workloads do not change how the
// compiler inlines the model workloads of drem_bench.
#include <benchmark/benchmark.h>

#include "extension_workloads.hpp"
#include "run_model.hpp"

namespace {

using dremlib::bench::ExtensionMix;
using dremlib::bench::run_model;
BENCHMARK(run_model<ExtensionMix<double, 3, false>>)->Name("extension_mix/q3/full/double");
BENCHMARK(run_model<ExtensionMix<double, 3, true>>)->Name("extension_mix/q3/packed/double");
BENCHMARK(run_model<ExtensionMix<float, 3, false>>)->Name("extension_mix/q3/full/float");
BENCHMARK(run_model<ExtensionMix<float, 3, true>>)->Name("extension_mix/q3/packed/float");
BENCHMARK(run_model<ExtensionMix<double, 4, false>>)->Name("extension_mix/q4/full/double");
BENCHMARK(run_model<ExtensionMix<double, 4, true>>)->Name("extension_mix/q4/packed/double");
BENCHMARK(run_model<ExtensionMix<float, 4, false>>)->Name("extension_mix/q4/full/float");
BENCHMARK(run_model<ExtensionMix<float, 4, true>>)->Name("extension_mix/q4/packed/float");
BENCHMARK(run_model<ExtensionMix<double, 5, false>>)->Name("extension_mix/q5/full/double");
BENCHMARK(run_model<ExtensionMix<double, 5, true>>)->Name("extension_mix/q5/packed/double");
BENCHMARK(run_model<ExtensionMix<float, 5, false>>)->Name("extension_mix/q5/full/float");
BENCHMARK(run_model<ExtensionMix<float, 5, true>>)->Name("extension_mix/q5/packed/float");

}  // namespace

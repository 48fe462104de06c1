// bench/run_model.hpp: one Google Benchmark iteration is one step() of a workload W (a model or
// part of one) that exposes value().
#pragma once

#include <benchmark/benchmark.h>

namespace dremlib::bench {

template <typename W>
void run_model(benchmark::State& state) {
  W w;
  for (auto _ : state) {
    w.step();
    benchmark::DoNotOptimize(w.value());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace dremlib::bench

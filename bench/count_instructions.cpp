// bench/count_instructions.cpp: runs N updates of one workload, for instruction counts under
// valgrind --tool=callgrind (bench/callgrind.sh subtracts a run with N = 0, so set-up and
// warm-up cancel). usage: drem_count WORKLOAD N | drem_count --list
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "workloads.hpp"

namespace {
template <typename W>
int run(long n) {
  W w;
  for (long i = 0; i < n; ++i) w.step();
  std::printf("%g\n", static_cast<double>(w.theta()(0)));
  return 0;
}
}  // namespace

constexpr const char* kWorkloads[] = {"generic_drem_p3/double", "generic_drem_p3/float"};

int main(int argc, char** argv) {
  if (argc == 2 && !std::strcmp(argv[1], "--list")) {
    for (const char* w : kWorkloads) std::printf("%s\n", w);
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s WORKLOAD N\n", argv[0]);
    return 2;
  }
  const long n = std::atol(argv[2]);
  const char* w = argv[1];
  if (!std::strcmp(w, "generic_drem_p3/double"))
    return run<dremlib::bench::GenericDremP3<double>>(n);
  if (!std::strcmp(w, "generic_drem_p3/float")) return run<dremlib::bench::GenericDremP3<float>>(n);
  std::fprintf(stderr, "drem_count: unknown workload '%s'\n", w);
  return 2;
}

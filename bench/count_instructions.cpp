// bench/count_instructions.cpp: runs N updates of one workload, for instruction counts under
// valgrind --tool=callgrind (bench/callgrind.sh subtracts a run with N = 0, so set-up and
// warm-up cancel). usage: drem_count WORKLOAD N | drem_count --list
#include <cstdio>
#include <cstdlib>
#include <cstring>

#ifdef DREM_COUNT_EXTENSION
#include "extension_workloads.hpp"
#else
#include "model_workloads.hpp"
#include "workloads.hpp"
#endif

namespace {
template <typename W>
int run(long n) {
  W w;
  for (long i = 0; i < n; ++i) w.step();
  std::printf("%g\n", static_cast<double>(w.theta()(0)));
  return 0;
}
template <typename W>
int run_model(long n) {
  W w;
  for (long i = 0; i < n; ++i) w.step();
  std::printf("%g\n", static_cast<double>(w.value()));
  return 0;
}
using namespace dremlib::bench;
using dremlib::mechanical::Friction;
struct Entry {
  const char* name;
  int (*run)(long);
};
constexpr Entry kWorkloads[] = {
#ifdef DREM_COUNT_EXTENSION
    {"extension_mix/q3/full/double", run_model<ExtensionMix<double, 3, false>>},
    {"extension_mix/q3/packed/double", run_model<ExtensionMix<double, 3, true>>},
    {"extension_mix/q3/full/float", run_model<ExtensionMix<float, 3, false>>},
    {"extension_mix/q3/packed/float", run_model<ExtensionMix<float, 3, true>>},
    {"extension_mix/q4/full/double", run_model<ExtensionMix<double, 4, false>>},
    {"extension_mix/q4/packed/double", run_model<ExtensionMix<double, 4, true>>},
    {"extension_mix/q4/full/float", run_model<ExtensionMix<float, 4, false>>},
    {"extension_mix/q4/packed/float", run_model<ExtensionMix<float, 4, true>>},
    {"extension_mix/q5/full/double", run_model<ExtensionMix<double, 5, false>>},
    {"extension_mix/q5/packed/double", run_model<ExtensionMix<double, 5, true>>},
    {"extension_mix/q5/full/float", run_model<ExtensionMix<float, 5, false>>},
    {"extension_mix/q5/packed/float", run_model<ExtensionMix<float, 5, true>>},
#else
    {"generic_drem_p3/double", run<GenericDremP3<double>>},
    {"generic_drem_p3/float", run<GenericDremP3<float>>},
    {"euler_drem_p3/double", run<EulerDremP3<double>>},
    {"pmsm_update/double", run_model<PmsmUpdate<double>>},
    {"pmsm_update/float", run_model<PmsmUpdate<float>>},
    {"pmsm_update_defaults/double", run_model<PmsmUpdate<double, false>>},
    {"pmsm_update_defaults/float", run_model<PmsmUpdate<float, false>>},
    {"pmsm_update_salient/double", run_model<PmsmUpdate<double, false, true>>},
    {"pmsm_update_salient/float", run_model<PmsmUpdate<float, false, true>>},
    {"pmsm_update_salient_drift/double", run_model<PmsmUpdate<double, false, true, true>>},
    {"pmsm_update_filters_defaults/float",
     run_model<PmsmUpdate<float, false, false, false, PmsmHalves::filters>>},
    {"pmsm_update_halves_defaults/float",
     run_model<PmsmUpdate<float, false, false, false, PmsmHalves::both>>},
    {"pmsm_update_filters_salient/float",
     run_model<PmsmUpdate<float, false, true, false, PmsmHalves::filters>>},
    {"chirp_update/double", run_model<ChirpUpdate<double>>},
    {"chirp_update/float", run_model<ChirpUpdate<float>>},
    {"chirp_update_defaults/double", run_model<ChirpDefaultsUpdate<double>>},
    {"chirp_update_defaults/float", run_model<ChirpDefaultsUpdate<float>>},
    {"chirp_update_state_defaults/double", run_model<ChirpDefaultsUpdate<double, true>>},
    {"chirp_update_state_defaults/float", run_model<ChirpDefaultsUpdate<float, true>>},
    {"timevarying_update/double", run_model<TimevaryingUpdate<double>>},
    {"timevarying_update/float", run_model<TimevaryingUpdate<float>>},
    {"timevarying_update_defaults/double", run_model<TimevaryingUpdate<double, false>>},
    {"mechanical_update/double", run_model<MechanicalUpdate<double>>},
    {"mechanical_update_defaults/double", run_model<MechanicalUpdate<double, false>>},
    {"mechanical_update_viscous_axis/double", run_model<AxisUpdate<double, Friction::viscous>>},
    {"mechanical_update_coulomb/double", run_model<AxisUpdate<double, Friction::coulomb>>},
    {"mechanical_update_asymmetric/double", run_model<AxisUpdate<double, Friction::asymmetric>>},
    {"mechanical_update_viscous_axis_no_error_bars/double",
     run_model<AxisUpdate<double, Friction::viscous, false>>},
    {"mechanical_update_coulomb_no_error_bars/double",
     run_model<AxisUpdate<double, Friction::coulomb, false>>},
    {"mechanical_update_asymmetric_no_error_bars/double",
     run_model<AxisUpdate<double, Friction::asymmetric, false>>},
#endif
};
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && !std::strcmp(argv[1], "--list")) {
    for (const auto& w : kWorkloads) std::printf("%s\n", w.name);
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s WORKLOAD N\n", argv[0]);
    return 2;
  }
  const long n = std::atol(argv[2]);
  const char* w = argv[1];
  for (const auto& e : kWorkloads) {
    if (!std::strcmp(w, e.name)) return e.run(n);
  }
  std::fprintf(stderr, "drem_count: unknown workload '%s'\n", w);
  return 2;
}

// embedded/profile.cpp: the target program of the instruction profile (tests/embedded/
// profile.sh): runs one part of the PMSM estimator (drem's defaults, float, the recorded drive of
// program.hpp) over the first DREM_PROFILE_SAMPLES samples and nothing else, and calls
// drem_profile_mark() before the update of sample DREM_PROFILE_FROM and after the last, so that
// an execution trace between the two marks holds those updates alone (the start-up's left out).
// DREM_PROFILE_PART: 0 update() of the surface model, 1 of the salient one, 2 the surface model's
// update_filters alone (the interrupt half), 3 update_filters then update_estimate, 4
// update_filters alone with float time stamps (Estimator<float, 4, 4, float>: the interrupt half
// without the software double arithmetic of double stamps, this core's FPU being single
// precision).
#include <cstdint>
#include <type_traits>

#include "program.hpp"
#include "semihosting.hpp"
#include "systick.hpp"

#ifndef DREM_PROFILE_PART
#define DREM_PROFILE_PART 0
#endif
#ifndef DREM_PROFILE_SAMPLES
#define DREM_PROFILE_SAMPLES 300
#endif
#ifndef DREM_PROFILE_FROM
#define DREM_PROFILE_FROM 100
#endif

/// An empty call whose address the trace's reader looks for.
extern "C" [[gnu::noinline]] void drem_profile_mark() {
  __asm__ volatile("" ::: "memory");
}

extern "C" int app_main() {
  using S = float;
  namespace samples = dremlib::embedded::samples;
  static_assert(DREM_PROFILE_FROM < DREM_PROFILE_SAMPLES && DREM_PROFILE_SAMPLES <= samples::count);
  dremlib::pmsm::Config<S> cfg;
  cfg.pole_pairs = samples::pole_pairs;
  cfg.salient = DREM_PROFILE_PART == 1;
  using Time = std::conditional_t<DREM_PROFILE_PART == 4, float, double>;
  static dremlib::pmsm::Estimator<S, 4, 4, Time> est(cfg);
  // The time stamps before the loop: k / rate is a software double division on this core, the
  // caller's and not the estimator's.
  static Time t[DREM_PROFILE_SAMPLES];
  for (int k = 0; k < DREM_PROFILE_SAMPLES; ++k) t[k] = Time(k / samples::rate);
  // SysTick over the counted updates, against which the trace's reader checks its own count.
  dremlib::embedded::start_systick();
  std::uint32_t t0 = 0;
  for (int k = 0; k < DREM_PROFILE_SAMPLES; ++k) {
    const float* d = samples::data[k];
    const dremlib::pmsm::Sample<S, Time> s{t[k], d[0], d[1], d[2], d[3], d[4]};
    if (k == DREM_PROFILE_FROM) {
      t0 = dremlib::embedded::systick_ticks();
      drem_profile_mark();
    }
    if constexpr (DREM_PROFILE_PART <= 1) {
      est.update(s);
    } else {
      est.update_filters(s);
      if constexpr (DREM_PROFILE_PART == 3) est.update_estimate();
    }
  }
  drem_profile_mark();
  const std::uint32_t elapsed = (dremlib::embedded::systick_ticks() - t0) & 0xFFFFFFu;
  char line[48] = "ticks_between_marks ";
  char* p = dremlib::embedded::put_uint(line + 20, elapsed);
  *p++ = '\n';
  *p = '\0';
  dremlib::embedded::write(line);
  // The estimate, so that nothing above is optimised away.
  // (update_filters alone publishes none.)
  constexpr bool filters_alone = DREM_PROFILE_PART == 2 || DREM_PROFILE_PART == 4;
  return std::isfinite(est.estimate().R) || filters_alone ? 0 : 1;
}

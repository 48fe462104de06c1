// The output columns (after t) of the pmsm and chirp models, and how an estimate fills them: one
// list for `drem estimate` (models/pmsm.cpp, models/chirp.cpp) and the Python module
// (python/src/pmsm.cpp, chirp.cpp), so the two cannot drift apart. Flags are written as 1.0 or 0.0.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "drem/models/chirp/estimator.hpp"
#include "drem/models/pmsm/estimator.hpp"

namespace dremcli::columns {

inline constexpr std::array<const char*, 10> pmsm = {"R",
                                                     "L",
                                                     "lambda_m",
                                                     "j",
                                                     "f",
                                                     "tau_L",
                                                     "stage1_w",
                                                     "stage2_w",
                                                     "stage1_converged",
                                                     "stage2_converged"};
/// The flag columns of pmsm: from this index on.
inline constexpr std::size_t pmsm_first_flag = 8;

inline void pmsm_row(const dremlib::pmsm::Estimate<double>& e, std::span<double, pmsm.size()> out) {
  out[0] = e.R;
  out[1] = e.L;
  out[2] = e.lambda_m;
  out[3] = e.j;
  out[4] = e.f;
  out[5] = e.tau_L;
  out[6] = e.stage1.w;
  out[7] = e.stage2.w;
  out[8] = e.stage1.converged ? 1.0 : 0.0;
  out[9] = e.stage2.converged ? 1.0 : 0.0;
}

inline constexpr std::array<const char*, 10> chirp = {
    "A", "omega0", "phi", "theta1", "theta2", "theta3", "delta", "settled", "w", "anchor"};
/// The one flag column of chirp.
inline constexpr std::size_t chirp_settled = 7;

inline void chirp_row(const dremlib::chirp::Estimate<double>& e,
                      std::span<double, chirp.size()> out) {
  out[0] = e.A;
  out[1] = e.omega0;
  out[2] = e.phi;
  out[3] = e.theta(0);
  out[4] = e.theta(1);
  out[5] = e.theta(2);
  out[6] = e.delta;
  out[7] = e.settled ? 1.0 : 0.0;
  out[8] = e.w;
  out[9] = static_cast<double>(e.anchor);
}

}  // namespace dremcli::columns

// The output columns (after t) of the pmsm, mechanical and chirp models, and how an estimate fills
// them: one list for `drem estimate` (models/pmsm.cpp, mechanical.cpp, chirp.cpp) and the Python
// module (python/src/pmsm.cpp, mechanical.cpp, chirp.cpp), so the two cannot drift apart. Flags
// are written as 1.0 or 0.0.
#pragma once

#include <array>
#include <cstddef>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "drem/models/chirp/estimator.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/pmsm/estimator.hpp"

namespace dremcli::columns {

/// Stage 2's parameters for its friction model (the mechanical model's, docs/mechanical.md).
inline std::vector<std::string> stage2_parameters(dremlib::mechanical::Friction f) {
  using dremlib::mechanical::Friction;
  switch (f) {
    case Friction::coulomb:
      return {"j", "f", "f_c", "tau_L"};
    case Friction::asymmetric:
      return {"j", "f_pos", "f_neg", "f_c", "tau_L"};
    default:
      return {"j", "f", "tau_L"};
  }
}

/// Stage 1's parameters: R, L, lambda_m; a salient motor's R, L_d, L_q, lambda_m
/// (written Ld, Lq).
inline std::vector<std::string> stage1_parameters(bool salient) {
  if (salient) return {"R", "Ld", "Lq", "lambda_m"};
  return {"R", "L", "lambda_m"};
}

/// The pmsm columns for stage 2's friction model: R, L, lambda_m, j, f, tau_L, stage1_w, stage2_w,
/// stage1_converged, stage2_converged for the viscous model (the default); with
/// Coulomb friction f_c after f (f_pos, f_neg in f's place for the asymmetric model), and
/// NAME_identified for stage 2's parameters at the end (docs/outputs.md). A salient motor has
/// Ld, Lq in L's place and NAME_identified for every parameter, both stages'. With a reference
/// resistance (motor.R_ref) the winding temperature T_winding leads the diagnostics.
inline std::vector<std::string> pmsm_columns(dremlib::mechanical::Friction f, bool salient = false,
                                             bool temperature = false) {
  std::vector<std::string> c = stage1_parameters(salient);
  const std::size_t first = c.size();
  const auto p = stage2_parameters(f);
  c.insert(c.end(), p.begin(), p.end());
  const std::size_t parameters = c.size();
  if (temperature) c.emplace_back("T_winding");
  for (const char* d : {"stage1_w", "stage2_w", "stage1_converged", "stage2_converged"}) {
    c.emplace_back(d);
  }
  if (salient) {
    for (std::size_t i = 0; i < parameters; ++i) c.push_back(c[i] + "_identified");
  } else if (f != dremlib::mechanical::Friction::viscous) {
    for (std::size_t i = first; i < parameters; ++i) c.push_back(c[i] + "_identified");
  }
  return c;
}

/// The mechanical columns for its friction model: stage2_parameters(f), w, converged, refined,
/// NAME_sd for each parameter, noise_sd (of the torque), fit, and for the coulomb and asymmetric
/// models NAME_identified for each parameter (docs/mechanical.md).
inline std::vector<std::string> mechanical_columns(dremlib::mechanical::Friction f) {
  std::vector<std::string> c = stage2_parameters(f);
  const std::size_t parameters = c.size();
  c.emplace_back("w");
  c.emplace_back("converged");
  c.emplace_back("refined");
  for (std::size_t p = 0; p < parameters; ++p) c.push_back(c[p] + "_sd");
  c.emplace_back("noise_sd");
  c.emplace_back("fit");
  if (f != dremlib::mechanical::Friction::viscous) {
    for (std::size_t p = 0; p < parameters; ++p) c.push_back(c[p] + "_identified");
  }
  return c;
}

/// The warning for the parameters of a friction model that the record did not determine (empty
/// when every one is determined; names: stage2_parameters, id: Estimator::identified()).
template <typename Estimate>
std::string not_determined(const std::vector<std::string>& names,
                           const dremlib::mechanical::Identified& id, const Estimate& e) {
  std::string missing;
  for (std::size_t p = 0; p < names.size(); ++p) {
    if (!id[p]) missing += (missing.empty() ? "" : ", ") + names[p];
  }
  if (missing.empty()) return {};
  const char* why = e.direction == 0 ? "the axis never moved"
                    : e.reversals == 0
                        ? "the axis moved one way only (f_c and tau_L are seen only as f_c "
                          "sign(theta') + tau_L)"
                        : "the motion does not separate them";
  return "the data do not determine " + missing + ": " + why +
         " (columns NAME_identified; docs/mechanical.md)";
}

/// The warning for a mechanical model that does not explain the data (empty when it does, or
/// when the residual is below dremlib::mechanical::fit_floor of the torque).
template <typename Bars>
std::string poor_fit(const Bars& b) {
  if (!(b.fit > dremlib::mechanical::poor_fit &&
        b.relative_noise > dremlib::mechanical::fit_floor)) {
    return {};
  }
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "the model does not explain the data: the residual is %.3g times the torque's own "
                "noise (fit %.3g; noise_sd %.3g, %.0f %% of the torque). A friction law it lacks "
                "(friction = \"coulomb\" or \"asymmetric\"), a load that changes or noise on "
                "the angle; the estimates are biased by what it misses (docs/mechanical.md)",
                double(b.fit), double(b.fit), double(b.noise_sd), 100.0 * double(b.relative_noise));
  return buf;
}

/// The warning for a salient motor's stage-1 parameters that the record did not determine (empty
/// when all are; id: pmsm::Estimator::stage1_identified()).
inline std::string stage1_not_determined(const std::array<bool, 4>& id) {
  const auto names = stage1_parameters(true);
  std::string missing;
  for (std::size_t p = 0; p < names.size(); ++p) {
    if (!id[p]) missing += (missing.empty() ? "" : ", ") + names[p];
  }
  if (missing.empty()) return {};
  return "the data do not determine " + missing +
         (id[1] ? std::string(": their regressors are collinear")
                : std::string(": i_d did not vary enough (Ld is seen only as Ld i_d + lambda_m, "
                              "or not at all while i_d = 0; its estimate is Lq where i_d is "
                              "exactly 0 or constant, and meaningless otherwise)")) +
         " (columns NAME_identified; docs/pmsm.md)";
}

/// Whether a pmsm or mechanical column is a flag (written as 1.0 or 0.0).
inline bool is_flag(const std::string& name) {
  return name == "converged" || name == "refined" || name.ends_with("_converged") ||
         name.ends_with("_identified");
}

/// Writes stage2_parameters(f) of an estimate (fields j, f, f_pos, f_neg, f_c, tau_L: the
/// mechanical model's or the pmsm model's, or their standard deviations,
/// dremlib::mechanical::ErrorBars) from out[i] on; returns the index after them.
template <typename Estimate>
std::size_t parameters_row(const Estimate& e, dremlib::mechanical::Friction f,
                           std::span<double> out, std::size_t i) {
  using dremlib::mechanical::Friction;
  out[i++] = e.j;
  if (f == Friction::asymmetric) {
    out[i++] = e.f_pos;
    out[i++] = e.f_neg;
  } else {
    out[i++] = e.f;
  }
  if (f != Friction::viscous) out[i++] = e.f_c;
  out[i++] = e.tau_L;
  return i;
}

/// Writes stage1_parameters(salient) of a pmsm estimate from out[i] on; returns the index after.
template <typename Estimate>
std::size_t stage1_row(const Estimate& e, bool salient, std::span<double> out, std::size_t i) {
  out[i++] = e.R;
  if (salient) {
    out[i++] = e.L_d;
    out[i++] = e.L_q;
  } else {
    out[i++] = e.L;
  }
  out[i++] = e.lambda_m;
  return i;
}

/// Writes the NAME_identified flags of a dremlib::mechanical::Estimator from out[i] on (none for
/// the viscous model unless `always`); returns the index after them.
template <typename Mechanical>
std::size_t identified_row(const Mechanical& m, std::span<double> out, std::size_t i,
                           bool always = false) {
  if (!always && m.friction() == dremlib::mechanical::Friction::viscous) return i;
  const auto id = m.identified();
  for (int p = 0; p < m.parameters(); ++p) out[i++] = id[std::size_t(p)] ? 1.0 : 0.0;
  return i;
}

/// Fills the pmsm_columns(est.stage2().friction(), est.salient(), R_ref > 0) of the newest
/// estimate.
template <typename Est>
void pmsm_row(const Est& est, std::span<double> out) {
  const auto& e = est.estimate();
  const bool salient = est.salient();
  std::size_t i = stage1_row(e, salient, out, 0);
  i = parameters_row(e, est.stage2().friction(), out, i);
  if (est.config().R_ref > 0) out[i++] = e.T_winding;
  out[i++] = e.stage1.w;
  out[i++] = e.stage2.w;
  out[i++] = e.stage1.converged ? 1.0 : 0.0;
  out[i++] = e.stage2.converged ? 1.0 : 0.0;
  if (salient) {
    const auto id1 = est.stage1_identified();
    for (std::size_t p = 0; p < 4; ++p) out[i++] = id1[p] ? 1.0 : 0.0;
  }
  identified_row(est.stage2(), out, i, salient);
}

/// Fills the mechanical_columns(est.friction()) of the newest estimate of a
/// dremlib::mechanical::Estimator.
template <typename Est>
void mechanical_row(const Est& est, std::span<double> out) {
  const auto& e = est.estimate();
  std::size_t i = parameters_row(e, est.friction(), out, 0);
  out[i++] = e.w;
  out[i++] = e.converged ? 1.0 : 0.0;
  out[i++] = e.refined ? 1.0 : 0.0;
  const auto bars = est.error_bars();
  i = parameters_row(bars, est.friction(), out, i);
  out[i++] = bars.noise_sd;
  out[i++] = bars.fit;
  identified_row(est, out, i);
}

/// The chirp's columns: the finite-time estimate's (A, omega0 and phi the refined ones once
/// refined), then the refinement's flag, standard deviations and noise level (NaN unless refined).
inline constexpr std::array<const char*, 15> chirp = {
    "A", "omega0", "phi",     "theta1", "theta2",    "theta3", "delta",   "settled",
    "w", "anchor", "refined", "A_sd",   "omega0_sd", "phi_sd", "noise_sd"};
/// The flag columns of chirp.
inline constexpr std::size_t chirp_settled = 7;
inline constexpr std::size_t chirp_refined = 10;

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
  out[10] = e.refined ? 1.0 : 0.0;
  out[11] = e.A_sd;
  out[12] = e.omega0_sd;
  out[13] = e.phi_sd;
  out[14] = e.noise_sd;
}

}  // namespace dremcli::columns

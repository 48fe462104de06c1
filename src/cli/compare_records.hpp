// The ComparisonRecords of `drem compare` (compare.hpp), one recorder per model: the DREM model run
// over its samples, recording at every sample the truth, its estimates and the regression it
// formed (read through the model's accessors, so the baselines see exactly the same numbers).
// The scenarios call them (their record_comparison()); so does `drem compare MODEL --input`.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "compare.hpp"
#include "config.hpp"
#include "drem/baselines/inverse_model.hpp"
#include "drem/models/chirp/config.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/pmsm/config.hpp"
#include "drem/models/timevarying/config.hpp"
#include "drem/sim/chirp.hpp"
#include "drem/sim/nomoto.hpp"
#include "drem/sim/pmsm_drive.hpp"

namespace dremcli {

// [Dang2021]: a(t), b(t) and their derivatives (timevarying, one stage: the stacked banks).
std::shared_ptr<ComparisonRecord> record_nomoto(const dremlib::sim::NomotoRun& run,
                                                const dremlib::timevarying::Config<double>& cfg,
                                                bool noise_free);

// [Korotina2020]: A, omega0, phi (chirp; the original regression y = mu^T x(t0), one row).
std::shared_ptr<ComparisonRecord> record_chirp(const dremlib::sim::PowerLawChirp& signal, double t0,
                                               double t_end, double rate, double noise_sd,
                                               std::uint64_t seed,
                                               const dremlib::chirp::Config<double>& cfg,
                                               bool noise_free);

// [Pyrkin2023]: R, L, lambda_m (stage 1) and j, f, tau_L (stage 2).
std::shared_ptr<ComparisonRecord> record_pmsm(const dremlib::sim::DriveConfig& drive,
                                              const dremlib::pmsm::Config<double>& cfg,
                                              double duration, double load, bool noise_free);

// The mechanical model on samples (t, theta, torque), with the truth per sample in the order of
// columns::stage2_parameters(cfg.friction) (tau_L's error relative to its largest |truth|), and
// beside it the inverse-model least squares (idim_ls, offline) on the same samples; name labels
// a rejected sample's error. `drem compare mechanical --input` and `drem compare axis`.
std::shared_ptr<ComparisonRecord> record_mechanical(
    const dremlib::mechanical::Config<double>& cfg,
    const std::vector<dremlib::mechanical::Sample<double>>& samples,
    const std::vector<double>& truth, const dremlib::baselines::InverseModelOptions& idim,
    const std::string& name);

// `drem compare MODEL --input FILE` (chirp, pmsm, mechanical, timevarying): the model's config
// keys as `drem estimate MODEL` reads them, then the CSV: t, the model's input columns and the
// truth columns true_NAME for every estimated column (chirp: true_A, true_omega0, true_phi; pmsm:
// true_R, true_L, true_lambda_m, true_j, true_f, true_tau_L; timevarying: true_NAME,
// true_NAME_d1, ... as its output columns). tau_L's error is relative to the largest |true_tau_L|.
std::shared_ptr<ComparisonRecord> record_input(const std::string& model, ConfigReader& config,
                                               const std::string& input);

}  // namespace dremcli

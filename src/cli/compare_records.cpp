#include "compare_records.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "csv.hpp"
#include "drem/baselines/inverse_model.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "drem/models/chirp/regressor.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "drem/sim/noise.hpp"
#include "errors.hpp"
#include "models/chirp.hpp"
#include "models/columns.hpp"
#include "models/mechanical.hpp"
#include "models/pmsm.hpp"
#include "models/timevarying.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

namespace tv = dremlib::timevarying;
using Clock = std::chrono::steady_clock;

// Times f() (a replay of the model over the samples) per sample.
template <typename F>
double ns_per_sample(std::size_t samples, F&& f) {
  const auto start = Clock::now();
  f();
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
  return samples ? ns / static_cast<double>(samples) : 0.0;
}

}  // namespace

namespace {

// The timevarying model on its samples, the truth per sample in the order of the estimated
// columns (NAME, NAME_d1, ... for every parameter): one stage, the stacked banks.
std::shared_ptr<ComparisonRecord> timevarying_record(const tv::Config<double>& cfg,
                                                     const std::vector<tv::Sample<double>>& samples,
                                                     std::vector<double> truth,
                                                     std::vector<std::string> names,
                                                     const std::string& label) {
  auto rec = std::make_shared<ComparisonRecord>();
  rec->title = "timevarying";
  const auto est_ptr = std::make_unique<tv::Estimator<double>>(cfg);
  auto& est = *est_ptr;
  if (!est.valid()) throw std::logic_error("timevarying: invalid estimator configuration");
  const auto& e0 = est.estimate();
  // Parameter (k, j): a_k's j-th derivative, theta index offset[k] + j.
  std::vector<std::pair<int, int>> index;
  for (int k = 0; k < e0.parameters; ++k) {
    for (int j = 0; j < e0.dim[static_cast<std::size_t>(k)]; ++j) index.emplace_back(k, j);
  }
  if (names.size() != index.size() || truth.size() != index.size() * samples.size()) {
    throw std::logic_error("timevarying: one name and one truth per estimated column");
  }
  rec->parameters = std::move(names);
  rec->scales.assign(index.size(), 0);
  rec->truth = std::move(truth);
  StageRecord stage;
  stage.name = "banks";
  stage.n = est.unknowns();
  stage.rows = est.filters().rows();
  stage.generator = cfg.template generator<Eigen::Dynamic, compare_max_unknowns>();
  for (std::size_t p = 0; p < rec->parameters.size(); ++p) stage.params.push_back(p);
  double t_prev = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& e = est.update(samples[i]);
    if (!e.accepted) {
      throw DataError(label + ": the estimator rejected the sample at t = " +
                      format_number(samples[i].t) + " (" + to_string(e.status) + ")");
    }
    stage.add(i == 0 ? 0.0 : samples[i].t - t_prev, est.filters().y(), est.filters().phi());
    t_prev = samples[i].t;
    rec->t.push_back(samples[i].t);
    for (const auto& [k, j] : index) rec->drem.push_back(e.value(k, j));
  }
  rec->stages.push_back(std::move(stage));
  rec->drem_ns_per_update = ns_per_sample(samples.size(), [&] {
    est.reset();
    for (const auto& s : samples) est.update(s);
  });
  std::vector<int> offsets;
  for (const auto& [k, j] : index) offsets.push_back(e0.offset[static_cast<std::size_t>(k)] + j);
  rec->values = [offsets](std::size_t, std::span<const double* const> theta, double* out) {
    for (std::size_t p = 0; p < offsets.size(); ++p) out[p] = theta[0][offsets[p]];
  };
  return rec;
}

}  // namespace

std::shared_ptr<ComparisonRecord> record_nomoto(const dremlib::sim::NomotoRun& run_in,
                                                const tv::Config<double>& cfg, bool noise_free) {
  dremlib::sim::NomotoRun run = run_in;
  if (noise_free) run.noise_std = 0;
  std::vector<std::string> names;
  std::vector<std::pair<int, int>> index;
  const char* symbols[2] = {"a", "b"};
  for (int k = 0; k < cfg.parameters && k < 2; ++k) {
    for (int j = 0; j < cfg.parameter[static_cast<std::size_t>(k)].dim(); ++j) {
      names.push_back(std::string(symbols[k]) + (j ? "_d" + std::to_string(j) : ""));
      index.emplace_back(k, j);
    }
  }
  dremlib::sim::NomotoSimulator sim(run);
  std::vector<tv::Sample<double>> samples;
  std::vector<double> truth;
  while (!sim.done()) {
    const auto s = sim.next();
    const double ym = s.y_measured;
    samples.push_back({s.t, ym, {ym * std::abs(ym), s.u}});
    for (const auto& [k, j] : index) {
      const auto& value = k == 0 ? s.a : s.b;
      truth.push_back(j < 3 ? value[static_cast<std::size_t>(j)]
                            : (k == 0 ? run.plant.a : run.plant.b)(s.t, j));
    }
  }
  auto rec = timevarying_record(cfg, samples, std::move(truth), std::move(names), "nomoto");
  rec->title = "nomoto";
  rec->noisy = run_in.noise_std > 0;
  return rec;
}

namespace {

// The chirp model on samples (t, y), truth (A, omega0, phi) per sample.
std::shared_ptr<ComparisonRecord> chirp_record(
    const dremlib::chirp::Config<double>& cfg,
    const std::vector<dremlib::chirp::Sample<double>>& samples, const std::vector<double>& truth) {
  auto rec = std::make_shared<ComparisonRecord>();
  rec->title = "chirp";
  rec->parameters = {"A", "omega0", "phi"};
  rec->scales = {0, 0, 1};  // phi: absolute error in rad, on the representative nearest the truth
  dremlib::chirp::Estimator<double> est(cfg);
  if (!est.valid()) throw std::logic_error("chirp: invalid estimator configuration");
  // The original regression y = mu^T x'(t0) with the anchor kept at t0 (the model re-anchors and
  // changes coordinates, which leave Delta and its estimates alone but would move a baseline's
  // unknowns): the same regressor class, configuration and samples.
  dremlib::chirp::Regressor<double, double> reg(cfg.n, cfg.t0, cfg.nodes);
  StageRecord stage;
  stage.name = "y = mu^T x(t0)";
  stage.n = 3;
  stage.rows = 1;
  stage.generator = CompareGenerator::constant(3);
  stage.params = {0, 1, 2};
  const double two_pi = 2 * std::numbers::pi;
  double t_prev = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto [t, y] = samples[k];
    const auto& e = est.update({t, y});
    if (!dremlib::taken(e.status)) {
      throw DataError("sample " + std::to_string(k + 1) + " (t = " + format_number(t) +
                      "): " + dremlib::to_string(e.status));
    }
    reg.push(t, y);
    const double h = k == 0                                  ? 0.0
                     : cfg.clock == dremlib::chirp::Clock::t ? t - t_prev
                                                             : reg.last_gap();
    t_prev = t;
    stage.add(h, Eigen::Matrix<double, 1, 1>(y), reg.mu().transpose());
    rec->t.push_back(t);
    const double phi_true = truth[3 * k + 2];
    rec->truth.insert(rec->truth.end(), {truth[3 * k], truth[3 * k + 1], phi_true});
    rec->drem.insert(rec->drem.end(),
                     {e.A, e.omega0, phi_true + std::remainder(e.phi - phi_true, two_pi)});
  }
  rec->stages.push_back(std::move(stage));
  rec->drem_ns_per_update = ns_per_sample(samples.size(), [&] {
    est.reset();
    for (const auto& s : samples) est.update(s);
  });
  // x'(t0) = (y, y', omega0^2) at t0 (kappa = n t0^(n-1)): [Korotina2020] eqs. 11-12 and drem's
  // phase (docs/chirp.md), with |th3| as the
  // model's default (no projection); phi on the representative nearest the truth.
  const double kappa = cfg.n * std::pow(cfg.t0, cfg.n - 1);
  const double tau0 = std::pow(cfg.t0, cfg.n);
  const ComparisonRecord* r = rec.get();
  rec->values = [=](std::size_t k, std::span<const double* const> theta, double* out) {
    const double* x = theta[0];
    const double th3 = std::abs(x[2]);
    const double w0 = std::sqrt(th3);
    out[0] = std::sqrt(x[0] * x[0] + x[1] * x[1] / (kappa * kappa * th3));
    out[1] = w0;
    const double phi = std::atan2(x[0], x[1] / (kappa * w0)) - w0 * tau0;
    const double phi_true = r->truth[3 * k + 2];
    out[2] = phi_true + std::remainder(phi - phi_true, two_pi);
  };
  return rec;
}

}  // namespace

std::shared_ptr<ComparisonRecord> record_chirp(const dremlib::sim::PowerLawChirp& sig, double t0,
                                               double t_end, double rate, double noise_sd,
                                               std::uint64_t seed,
                                               const dremlib::chirp::Config<double>& cfg,
                                               bool noise_free) {
  const bool noisy = noise_sd > 0;
  if (noise_free) noise_sd = 0;
  dremlib::sim::GaussianNoise noise(seed);
  const long count = std::lround((t_end - t0) * rate) + 1;
  std::vector<dremlib::chirp::Sample<double>> samples;
  std::vector<double> truth;
  for (long k = 0; k < count; ++k) {
    const long double tl = t0 + static_cast<long double>(k) / rate;
    double y = sig.value(tl);
    if (noise_sd > 0) y += noise(noise_sd);
    samples.push_back({static_cast<double>(tl), y});
    truth.insert(truth.end(), {sig.A, sig.omega0, sig.phi});
  }
  auto rec = chirp_record(cfg, samples, truth);
  rec->noisy = noisy;
  return rec;
}

namespace {

// The pmsm model on its samples, truth (R, L, lambda_m, j, f, tau_L; salient R, Ld, Lq,
// lambda_m, j, f, tau_L) per sample.
std::shared_ptr<ComparisonRecord> pmsm_record(
    const dremlib::pmsm::Config<double>& cfg,
    const std::vector<dremlib::pmsm::Sample<double>>& samples, const std::vector<double>& truth,
    double load) {
  auto rec = std::make_shared<ComparisonRecord>();
  rec->title = "pmsm";
  rec->parameters = columns::stage1_parameters(cfg.salient);
  const std::size_t n1 = rec->parameters.size(), np = n1 + 3;
  for (const char* p : {"j", "f", "tau_L"}) rec->parameters.emplace_back(p);
  rec->scales.assign(np, 0.0);
  rec->scales[np - 1] = std::abs(load);  // the true load may start at 0
  const auto est_ptr = std::make_unique<dremlib::pmsm::Estimator<double>>(cfg);
  auto& est = *est_ptr;
  if (!est.valid()) throw std::logic_error("pmsm: invalid estimator configuration");
  // The baselines run on the viscous stage 2's regression.
  const auto* viscous = est.stage2().as<dremlib::mechanical::Friction::viscous>();
  if (!viscous) {
    throw ConfigError("stage2.friction", "drem compare pmsm compares the viscous model only");
  }
  // Stage 1's stacked regression of the newest sample (the salient model's ridge row included).
  const auto add1 = [&est](StageRecord& s, double h) {
    if (est.salient()) {
      s.add(h, est.salient_stage1().psi(), est.salient_stage1().phi());
    } else {
      s.add(h, est.stage1().psi(), est.stage1().phi());
    }
  };
  StageRecord s1, s2;
  s1.name = "stage 1";
  s1.n = static_cast<int>(n1);
  s1.rows = static_cast<int>(est.salient() ? est.salient_stage1().phi().rows()
                                           : est.stage1().phi().rows());
  s1.generator = CompareGenerator::constant(s1.n);
  for (std::size_t i = 0; i < n1; ++i) s1.params.push_back(i);
  s2.name = "stage 2";
  s2.n = 3;
  s2.rows = static_cast<int>(viscous->phi().rows());
  s2.generator = CompareGenerator::constant(3);
  s2.params = {n1, n1 + 1, n1 + 2};
  std::vector<double> value(np);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto& in = samples[k];
    const auto& e = est.update(in);
    if (!dremlib::taken(e.status)) {
      throw DataError("sample " + std::to_string(k + 1) + " (t = " + format_number(in.t) +
                      "): " + dremlib::to_string(e.status));
    }
    const double h = k == 0 ? 0.0 : in.t - samples[k - 1].t;
    add1(s1, h);
    s2.add(h, viscous->psi(), viscous->phi());
    rec->t.push_back(in.t);
    rec->truth.insert(rec->truth.end(), truth.begin() + static_cast<long>(np * k),
                      truth.begin() + static_cast<long>(np * (k + 1)));
    const std::size_t i = columns::stage1_row(e, cfg.salient, value, 0);
    value[i] = e.j;
    value[i + 1] = e.f;
    value[i + 2] = e.tau_L;
    rec->drem.insert(rec->drem.end(), value.begin(), value.end());
  }
  rec->stages.push_back(std::move(s1));
  rec->stages.push_back(std::move(s2));
  rec->drem_ns_per_update = ns_per_sample(samples.size(), [&] {
    est.reset();
    for (const auto& s : samples) est.update(s);
  });
  // Stage 2 estimates (j, f, tau_L) / lambda_m with the per-unit torque: scaled by the same
  // method's own lambda_m from stage 1, as the model does with its own.
  const bool per_unit =
      cfg.stage2_torque == dremlib::pmsm::Stage2Torque::per_unit_flux && !cfg.stage1.track_drift;
  rec->values = [per_unit, n1](std::size_t, std::span<const double* const> theta, double* out) {
    const double scale = per_unit ? theta[0][n1 - 1] : 1.0;
    for (std::size_t i = 0; i < n1; ++i) out[i] = theta[0][i];
    for (std::size_t i = 0; i < 3; ++i) out[n1 + i] = scale * theta[1][i];
  };
  return rec;
}

}  // namespace

std::shared_ptr<ComparisonRecord> record_pmsm(const dremlib::sim::DriveConfig& drive_in,
                                              const dremlib::pmsm::Config<double>& cfg,
                                              double duration, double load, bool noise_free) {
  dremlib::sim::DriveConfig drive = drive_in;
  const auto& nz = drive_in.noise;
  if (noise_free) {
    drive.noise.current = 0;
    drive.noise.voltage = 0;
    drive.noise.voltage_scale = 1;
  }
  dremlib::sim::PmsmDrive sim(drive);
  const auto& m = drive.motor;
  const long n = std::lround(duration * drive.control_rate);
  std::vector<dremlib::pmsm::Sample<double>> samples;
  std::vector<double> truth;
  samples.reserve(static_cast<std::size_t>(n + 1));
  truth.reserve(static_cast<std::size_t>(7 * (n + 1)));
  for (long k = 0; k <= n; ++k) {
    const auto s = sim.step();
    samples.push_back({s.t, s.theta, s.i_alpha, s.i_beta, s.u_alpha, s.u_beta});
    truth.push_back(s.truth.R);
    if (cfg.salient) {
      truth.insert(truth.end(), {m.ld(), m.lq()});
    } else {
      truth.push_back(m.L);
    }
    truth.insert(truth.end(), {s.truth.lambda_m, m.j, m.f, s.truth.tau_L});
  }
  auto rec = pmsm_record(cfg, samples, truth, load);
  rec->noisy = nz.current > 0 || nz.voltage > 0 || nz.voltage_scale != 1.0;
  return rec;
}

namespace mech = dremlib::mechanical;

std::shared_ptr<ComparisonRecord> record_mechanical(
    const mech::Config<double>& cfg, const std::vector<mech::Sample<double>>& samples,
    const std::vector<double>& truth, const dremlib::baselines::InverseModelOptions& idim,
    const std::string& name) {
  auto rec = std::make_shared<ComparisonRecord>();
  rec->title = "mechanical";
  rec->parameters = columns::stage2_parameters(cfg.friction);
  const std::size_t np = rec->parameters.size();
  for (std::size_t p = 0; p < np; ++p) {
    double scale = 0;  // relative; tau_L relative to its largest |truth| (it may be 0)
    if (rec->parameters[p] == "tau_L") {
      for (std::size_t k = 0; k < samples.size(); ++k) {
        scale = std::max(scale, std::abs(truth[k * np + p]));
      }
      if (!(scale > 0)) scale = 1;
    }
    rec->scales.push_back(scale);
  }
  const auto est_ptr = std::make_unique<mech::Estimator<double>>(cfg);
  auto& est = *est_ptr;
  if (!est.valid()) throw std::logic_error("mechanical: invalid estimator configuration");
  StageRecord stage;
  stage.name = "mechanical";
  stage.n = static_cast<int>(np);
  stage.generator = CompareGenerator::constant(stage.n);
  for (std::size_t p = 0; p < np; ++p) stage.params.push_back(p);
  // The regression the friction model in use forms (its ridge rows included).
  auto add_rows = [&](double h) {
    auto add = [&](const auto* m) {
      if (!m) return;
      stage.rows = static_cast<int>(m->phi().rows());
      stage.add(h, m->psi(), m->phi());
    };
    add(est.as<mech::Friction::viscous>());
    add(est.as<mech::Friction::coulomb>());
    add(est.as<mech::Friction::asymmetric>());
  };
  int sigma0 = 0;  // the first detected direction: the constant column carries tau_L + f_c sigma0
  std::vector<double> row(np);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto& in = samples[k];
    const auto& e = est.update(in);
    if (!dremlib::taken(e.status)) {
      throw DataError(name + ": sample " + std::to_string(k + 1) + " (t = " + format_number(in.t) +
                      "): " + dremlib::to_string(e.status));
    }
    if (sigma0 == 0) sigma0 = e.direction;
    add_rows(k == 0 ? 0.0 : in.t - samples[k - 1].t);
    rec->t.push_back(in.t);
    rec->truth.insert(rec->truth.end(), truth.begin() + static_cast<long>(np * k),
                      truth.begin() + static_cast<long>(np * (k + 1)));
    columns::parameters_row(e, cfg.friction, row, 0);
    rec->drem.insert(rec->drem.end(), row.begin(), row.end());
  }
  rec->stages.push_back(std::move(stage));
  rec->drem_ns_per_update = ns_per_sample(samples.size(), [&] {
    est.reset();
    for (const auto& s : samples) est.update(s);
  });
  const bool coulomb_column = cfg.friction != mech::Friction::viscous;
  rec->values = [np, sigma0, coulomb_column](std::size_t, std::span<const double* const> theta,
                                             double* out) {
    for (std::size_t p = 0; p < np; ++p) out[p] = theta[0][p];
    if (coulomb_column) out[np - 1] -= out[np - 2] * sigma0;
  };

  // The inverse-model least squares on the same samples.
  std::vector<double> t, th, tq;
  for (const auto& s : samples) {
    t.push_back(s.t);
    th.push_back(s.theta);
    tq.push_back(s.torque);
  }
  dremlib::baselines::InverseModelFit fit;
  const double ns = ns_per_sample(
      samples.size(), [&] { fit = dremlib::baselines::inverse_model_ls(t, th, tq, idim); });
  if (!fit.ok) {
    std::fprintf(stderr, "drem: the inverse-model least squares did not run: %s\n",
                 fit.message.c_str());
  } else {
    OfflineResult o;
    o.method = "idim_ls";
    char cut[32];
    std::snprintf(cut, sizeof cut, "%.3g", fit.cutoff);
    o.setting = "whole record, offline: cut-off " + std::string(cut) + " Hz, decimation " +
                std::to_string(fit.decimation) + ", " + std::to_string(fit.rows) + " rows (" +
                std::to_string(fit.excluded_rows) + " samples near standstill left out)";
    o.values.assign(fit.theta.begin(), fit.theta.begin() + static_cast<long>(np));
    o.ns_per_sample = ns;
    rec->offline.push_back(std::move(o));
  }
  return rec;
}

std::shared_ptr<ComparisonRecord> record_input(const std::string& model, ConfigReader& config,
                                               const std::string& input) {
  // 1. The model's config, exactly as `drem estimate MODEL` reads it (errors before any data).
  std::optional<dremlib::chirp::Config<double>> chirp_cfg;
  std::optional<dremlib::pmsm::Config<double>> pmsm_cfg;
  std::optional<mech::Config<double>> mech_cfg;
  std::unique_ptr<timevarying_cli::Regressors> tv_regressors;
  dremlib::baselines::InverseModelOptions idim;
  std::vector<std::string> inputs;
  std::vector<std::string> params;
  bool t0_given = false;
  if (model == "chirp") {
    dremlib::chirp::Config<double> cfg;
    t0_given = chirp_cli::read(config, cfg);
    chirp_cfg = cfg;
    inputs = {"y"};
    params = {"A", "omega0", "phi"};
  } else if (model == "pmsm") {
    pmsm_cfg = pmsm_keys::read(config, "");
    inputs = {"theta", "i_alpha", "i_beta", "u_alpha", "u_beta"};
    params = {"R", "L", "lambda_m", "j", "f", "tau_L"};
  } else if (model == "mechanical") {
    const auto in = mechanical_cli::read_inputs(config);
    mech_cfg = mechanical_cli::read(config);
    inputs = {in.theta, in.torque};
    params = columns::stage2_parameters(mech_cfg->friction);
    idim.friction = mech_cfg->friction;
    idim.theta_wrapped = mech_cfg->theta_wrapped;
    idim.cutoff = config.get("idim.cutoff", idim.cutoff);
    idim.order = config.get("idim.order", idim.order);
    idim.decimation = config.get("idim.decimation", idim.decimation);
    idim.dead_band = config.get("idim.dead_band", idim.dead_band);
    if (!(idim.cutoff >= 0)) config.fail("idim.cutoff", "must be >= 0 (0: the automatic rule)");
    if (idim.order < 1 || idim.order > 8) config.fail("idim.order", "must be 1 to 8");
    if (idim.decimation < 0) config.fail("idim.decimation", "must be >= 0 (0: automatic)");
    if (!(idim.dead_band >= 0 && idim.dead_band < 1)) {
      config.fail("idim.dead_band", "must be >= 0 and < 1");
    }
  } else if (model == "timevarying") {
    tv_regressors = timevarying_cli::read_regressors(config);
    inputs = tv_regressors->inputs();
    params = tv_regressors->estimated();
  } else {
    throw UsageError(
        "drem compare --input supports the models chirp, pmsm, mechanical and timevarying, not '" +
        model + "'");
  }
  config.finish();
  config.print_warnings();
  // 2. The samples and the truth columns true_NAME.
  CsvReader reader(input);
  reader.read_header();
  std::vector<std::string> columns = {"t"};
  columns.insert(columns.end(), inputs.begin(), inputs.end());
  for (const auto& p : params) columns.push_back("true_" + p);
  reader.select(columns);
  std::vector<double> row(columns.size()), truth;
  std::vector<dremlib::chirp::Sample<double>> chirp_samples;
  std::vector<dremlib::pmsm::Sample<double>> pmsm_samples;
  std::vector<mech::Sample<double>> mech_samples;
  std::vector<tv::Sample<double>> tv_samples;
  double t_prev = 0, load = 0;
  std::size_t rows = 0;
  for (;;) {
    const auto r = reader.next(row);
    if (r == CsvReader::Row::end) break;
    if (r == CsvReader::Row::bad) {
      throw DataError(reader.name() + ":" + std::to_string(reader.line()) + ": " + reader.error());
    }
    if (rows > 0 && !(row[0] > t_prev)) {
      throw DataError(reader.name() + ":" + std::to_string(reader.line()) +
                      ": t = " + format_number(row[0]) + " is not after the previous row's " +
                      format_number(t_prev));
    }
    t_prev = row[0];
    ++rows;
    const std::size_t first_truth = 1 + inputs.size();
    truth.insert(truth.end(), row.begin() + static_cast<long>(first_truth), row.end());
    if (chirp_cfg) {
      chirp_samples.push_back({row[0], row[1]});
    } else if (tv_regressors) {
      tv::Sample<double> s;
      const std::span<const double> in(row.data() + 1, inputs.size());
      if (const auto bad = tv_regressors->sample(row[0], in, s)) {
        throw DataError(reader.name() + ":" + std::to_string(reader.line()) + ": " + *bad);
      }
      tv_samples.push_back(s);
    } else if (mech_cfg) {
      mech_samples.push_back({row[0], row[1], row[2]});
    } else {
      pmsm_samples.push_back({row[0], row[1], row[2], row[3], row[4], row[5]});
      load = std::max(load, std::abs(row[first_truth + 5]));
    }
  }
  if (rows < 2) throw DataError(reader.name() + ": fewer than two data rows");
  if (chirp_cfg) {
    if (!t0_given) chirp_cfg->t0 = chirp_samples.front().t;
    if (!(chirp_cfg->t0 > 0)) {
      throw UsageError("config key 'signal.t0': must be > 0 (the first row's t is " +
                       format_number(chirp_samples.front().t) + ")");
    }
    return chirp_record(*chirp_cfg, chirp_samples, truth);
  }
  if (mech_cfg) return record_mechanical(*mech_cfg, mech_samples, truth, idim, reader.name());
  if (tv_regressors) {
    return timevarying_record(tv_regressors->config(), tv_samples, std::move(truth), params,
                              reader.name());
  }
  return pmsm_record(*pmsm_cfg, pmsm_samples, truth, load > 0 ? load : 1.0);
}

}  // namespace dremcli

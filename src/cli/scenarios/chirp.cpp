// `drem simulate chirp`: [Korotina2020]'s example. y = A sin(w0 t^n + phi) at signal.rate from
// signal.t0 to signal.t_end, white Gaussian noise of standard deviation noise.sd added, estimated
// by dremlib::chirp (the estimator keys are those of `drem estimate chirp`). Built-in settings:
// scenarios/chirp.toml (the paper: n = 3, A = 1.5, w0 = 2.1, phi = 0, a = 0.5, gamma = 3.5,
// t0 = 1, prior = (0, 0, 1), at 10 kHz). Figures: the analogues of the paper's figures 1-4
// (signal, theta errors, A and w0 against truth) and the relative errors on a log scale.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "compare_records.hpp"
#include "drem/models/chirp/cramer_rao.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "drem/sim/chirp.hpp"
#include "key_table.hpp"
#include "models/chirp.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

// What the scenario runs besides the estimator: the signal (dremlib::sim::PowerLawChirp, whose
// defaults are the paper's), its sampling and noise, and how much of it is written.
struct ChirpRun {
  dremlib::sim::PowerLawChirp signal{};
  double t0 = dremlib::chirp::Config<double>{}.t0;  // the estimator's t0
  double t_end = 8.0;
  double rate = 10000.0;
  double noise_sd = 0.0;
  std::uint64_t seed = 1;
  std::int64_t every = 10;
};

// The scenario's own keys, one table (key_table.hpp): the defaults are ChirpRun{}'s.
const KeyTable<ChirpRun>& run_table() {
  namespace io = key_io;
  using R = ChirpRun;
  static const KeyTable<R> t(
      {
          {"signal.n", "number", "exponent of the phase w0 t^n, > 1", "", "",
           io::value<R, double>([](R& r) -> double& { return r.signal.n; })},
          {"signal.A", "number", "amplitude", "", "",
           io::value<R, double>([](R& r) -> double& { return r.signal.A; })},
          {"signal.omega0", "number", "frequency coefficient w0", "", "",
           io::value<R, double>([](R& r) -> double& { return r.signal.omega0; })},
          {"signal.phi", "number", "phase [rad]", "", "",
           io::value<R, double>([](R& r) -> double& { return r.signal.phi; })},
          {"signal.t0", "number", "first sample and the estimator's t0 [s]", "", "",
           io::value<R, double>([](R& r) -> double& { return r.t0; })},
          {"signal.t_end", "number", "last sample [s]", "", "",
           io::value<R, double>([](R& r) -> double& { return r.t_end; })},
          {"signal.rate", "number", "samples per second", "", "",
           io::value<R, double>([](R& r) -> double& { return r.rate; })},
          {"noise.sd", "number", "standard deviation of white Gaussian noise on y", "", "",
           io::value<R, double>([](R& r) -> double& { return r.noise_sd; })},
          {"noise.seed", "integer", "seed of the noise", "", "",
           io::seed<R>([](R& r) -> std::uint64_t& { return r.seed; })},
          {"output.every", "integer", "write every N-th sample to estimates.csv", "", "",
           io::value<R, std::int64_t>([](R& r) -> std::int64_t& { return r.every; })},
      },
      R{});
  return t;
}

// The scenario's keys, then the estimator's ([estimator], as `drem estimate chirp`).
const std::vector<ConfigKey>& chirp_scenario_keys() {
  static const std::vector<ConfigKey> keys =
      joined(run_table().docs(), chirp_cli::estimator_docs());
  return keys;
}

const std::vector<std::string> columns_list = {
    "y",           "A_true",   "A",           "omega0_true", "omega0",      "phi_true",
    "phi",         "phi_near", "theta1_true", "theta1",      "theta2_true", "theta2",
    "theta3_true", "theta3",   "delta",       "w",           "settled",     "anchor",
    "refined",     "A_sd",     "omega0_sd",   "phi_sd",      "noise_sd"};

class ChirpScenario final : public Simulation {
 public:
  ChirpScenario(const dremlib::sim::PowerLawChirp& sig, double t0, double t_end, double rate,
                double noise_sd, std::uint64_t seed, long every,
                const dremlib::chirp::Config<double>& cfg)
      : sig_(sig),
        t0_(t0),
        t_end_(t_end),
        rate_(rate),
        noise_sd_(noise_sd),
        seed_(seed),
        every_(every),
        cfg_(cfg) {}

  std::vector<std::string> columns() const override { return columns_list; }

  std::vector<ParameterSpec> parameters() const override {
    std::vector<ParameterSpec> p = {
        {.name = "A", .true_column = "A_true", .estimate_column = "A"},
        {.name = "omega0", .true_column = "omega0_true", .estimate_column = "omega0"},
        // phi in [0, 2 pi): its error is taken on the representative nearest the truth,
        // absolute in rad (scale 1).
        {.name = "phi", .true_column = "phi_true", .estimate_column = "phi_near", .scale = 1}};
    if (noise_sd_ > 0) {  // the bound of the samples run() makes
      const auto crb = dremlib::chirp::cramer_rao_bound(sig_.A, sig_.omega0, sig_.n, sig_.phi,
                                                        noise_sd_, t0_, t_end_, rate_);
      for (int i = 0; i < 3; ++i) p[static_cast<std::size_t>(i)].crb = crb(i);
    }
    return p;
  }

  std::vector<Figure> figures() const override {
    auto theta_error = [](const char* i) {
      const std::string c = std::string("theta") + i;
      return Series{.column = c,
                    .label = "|theta" + std::string(i) + " error|",
                    .style = "error",
                    .minus = c + "_true"};
    };
    return {
        {.file = "fig1_signal.png",
         .title = "Signal y = A sin(w0 t^n + phi) (paper fig. 1)",
         .panels = {{.ylabel = "y [-]",
                     .series = {{.column = "y", .label = "y", .style = "signal"}}}}},
        {.file = "fig2_theta_errors.png",
         .title = "Errors of theta = x(anchor) (paper fig. 2)",
         .panels = {{.ylabel = "|theta_i error| [-]",
                     .log_y = true,
                     .series = {theta_error("1"), theta_error("2"), theta_error("3")}}}},
        {.file = "fig3_amplitude.png",
         .title = "Amplitude A (paper fig. 3)",
         .panels = {{.ylabel = "A [-]",
                     .series = {{.column = "A_true", .label = "A", .style = "truth"},
                                {.column = "A", .label = "A estimate"}}}}},
        {.file = "fig4_frequency.png",
         .title = "Frequency coefficient omega0 (paper fig. 4)",
         .panels = {{.ylabel = "omega0 [rad/s^n]",
                     .series = {{.column = "omega0_true", .label = "omega0", .style = "truth"},
                                {.column = "omega0", .label = "omega0 estimate"}}}}},
        {.file = "fig5_errors.png",
         .title = "Errors of A, omega0 (relative) and phi (rad)",
         .panels = {{.ylabel = "error [-]",
                     .log_y = true,
                     .series = {{.column = "A",
                                 .label = "|A error| / A",
                                 .style = "error",
                                 .minus = "A_true",
                                 .relative = true},
                                {.column = "omega0",
                                 .label = "|omega0 error| / omega0",
                                 .style = "error",
                                 .minus = "omega0_true",
                                 .relative = true},
                                {.column = "phi_near",
                                 .label = "|phi error| [rad]",
                                 .style = "error",
                                 .minus = "phi_true"}}}}},
    };
  }

  std::shared_ptr<ComparisonRecord> record_comparison(bool noise_free) const override {
    return record_chirp(sig_, t0_, t_end_, rate_, noise_sd_, seed_, cfg_, noise_free);
  }

  void run(RowSink& sink) override {
    dremlib::chirp::Estimator<double> est(cfg_);
    dremlib::sim::GaussianNoise noise(seed_);
    const long count = std::lround((t_end_ - t0_) * rate_) + 1;
    double row[23];
    for (long k = 0; k < count; ++k) {
      const long double t = t0_ + static_cast<long double>(k) / rate_;
      double y = sig_.value(t);
      if (noise_sd_ > 0) y += noise(noise_sd_);
      const auto& e = est.update({static_cast<double>(t), y});
      if (!dremlib::taken(e.status)) {
        throw std::runtime_error(std::string("sample at t = ") + format_number(double(t)) + ": " +
                                 dremlib::to_string(e.status));
      }
      if (k % every_ != 0 && k != count - 1) continue;
      const Eigen::Vector3d truth = sig_.state(static_cast<long double>(e.anchor));
      row[0] = y;
      row[1] = sig_.A;
      row[2] = e.A;
      row[3] = sig_.omega0;
      row[4] = e.omega0;
      row[5] = sig_.phi;
      row[6] = e.phi;
      row[7] = sig_.phi + std::remainder(e.phi - sig_.phi, 2 * std::numbers::pi);
      row[8] = truth(0);
      row[9] = e.theta(0);
      row[10] = truth(1);
      row[11] = e.theta(1);
      row[12] = truth(2);
      row[13] = e.theta(2);
      row[14] = e.delta;
      row[15] = e.w;
      row[16] = e.settled ? 1.0 : 0.0;
      row[17] = e.anchor;
      row[18] = e.refined ? 1.0 : 0.0;
      row[19] = e.A_sd;
      row[20] = e.omega0_sd;
      row[21] = e.phi_sd;
      row[22] = e.noise_sd;
      sink.row(static_cast<double>(t), row);
    }
  }

 private:
  dremlib::sim::PowerLawChirp sig_;
  double t0_, t_end_, rate_, noise_sd_;
  std::uint64_t seed_;
  long every_;
  dremlib::chirp::Config<double> cfg_;
};

std::unique_ptr<Simulation> make_chirp_scenario(ConfigReader& config) {
  ChirpRun run;
  run_table().read(config, "", run);
  const dremlib::sim::PowerLawChirp& sig = run.signal;
  const double t0 = run.t0, t_end = run.t_end, rate = run.rate, noise_sd = run.noise_sd;
  const std::int64_t every = run.every;
  if (!(sig.A > 0) || !std::isfinite(sig.A))
    config.fail("signal.A", "must be positive, got " + format_number(sig.A));
  if (!(sig.omega0 > 0) || !std::isfinite(sig.omega0))
    config.fail("signal.omega0", "must be positive, got " + format_number(sig.omega0));
  if (!std::isfinite(sig.phi)) config.fail("signal.phi", "must be finite");
  if (!(t_end > t0) || !std::isfinite(t_end))
    config.fail("signal.t_end", "must be finite and after signal.t0, got " + format_number(t_end));
  if (!(rate > 0) || !std::isfinite(rate))
    config.fail("signal.rate", "must be positive, got " + format_number(rate));
  if (!(noise_sd >= 0) || !std::isfinite(noise_sd))
    config.fail("noise.sd", "must be >= 0, got " + format_number(noise_sd));
  if (every < 1) config.fail("output.every", "must be >= 1");
  dremlib::chirp::Config<double> cfg;
  cfg.n = sig.n;
  cfg.t0 = t0;
  chirp_cli::read_estimator(config, cfg);
  chirp_cli::check(config, cfg);  // signal.n and signal.t0 as the estimator sees them
  return std::make_unique<ChirpScenario>(sig, t0, t_end, rate, noise_sd, run.seed,
                                         static_cast<long>(every), cfg);
}

}  // namespace

const ScenarioAdapter& chirp_scenario() {
  static const ScenarioAdapter adapter{
      .name = "chirp",
      .summary = "[Korotina2020]: A, omega0, phi of y = A sin(omega0 t^n + phi), paper's example",
      .keys = chirp_scenario_keys(),
      .make = make_chirp_scenario,
  };
  return adapter;
}

}  // namespace dremcli

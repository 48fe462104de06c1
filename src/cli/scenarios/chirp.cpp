// `drem simulate chirp`: [Korotina2020]'s example. y = A sin(w0 t^n + phi) at signal.rate from
// signal.t0 to signal.t_end, white Gaussian noise of standard deviation noise.sd added, estimated
// by dremlib::chirp (the estimator keys are those of `drem estimate chirp`). Built-in settings:
// scenarios/chirp.toml (the paper: n = 3, A = 1.5, w0 = 2.1, phi = 0, a = 0.5, gamma = 3.5,
// t0 = 1, prior = (0, 0, 1), at 10 kHz). Figures: the analogues of the paper's figures 1-4
// (signal, theta errors, A and w0 against truth) and the relative errors on a log scale.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "compare_records.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "drem/sim/chirp.hpp"
#include "models/chirp.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

const std::vector<ConfigKey>& chirp_scenario_keys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> k = {
        {"signal.n", "number", "3", "exponent of the phase w0 t^n, > 1"},
        {"signal.A", "number", "1.5", "amplitude"},
        {"signal.omega0", "number", "2.1", "frequency coefficient w0"},
        {"signal.phi", "number", "0", "phase [rad]"},
        {"signal.t0", "number", "1", "first sample and the estimator's t0 [s]"},
        {"signal.t_end", "number", "8", "last sample [s]"},
        {"signal.rate", "number", "10000", "samples per second"},
        {"noise.sd", "number", "0", "standard deviation of white Gaussian noise on y"},
        {"noise.seed", "integer", "1", "seed of the noise"},
        {"output.every", "integer", "10", "write every N-th sample to estimates.csv"},
    };
    for (const auto& e : chirp_cli::estimator_docs()) k.push_back(e);
    return k;
  }();
  return keys;
}

const std::vector<std::string> columns_list = {
    "y",           "A_true",   "A",           "omega0_true", "omega0",      "phi_true",
    "phi",         "phi_near", "theta1_true", "theta1",      "theta2_true", "theta2",
    "theta3_true", "theta3",   "delta",       "w",           "settled",     "anchor"};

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
    return {{.name = "A", .true_column = "A_true", .estimate_column = "A"},
            {.name = "omega0", .true_column = "omega0_true", .estimate_column = "omega0"},
            // phi in [0, 2 pi): its error is taken on the representative nearest the truth,
            // absolute in rad (scale 1).
            {.name = "phi", .true_column = "phi_true", .estimate_column = "phi_near", .scale = 1}};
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
    double row[18];
    for (long k = 0; k < count; ++k) {
      const long double t = t0_ + static_cast<long double>(k) / rate_;
      double y = sig_.value(t);
      if (noise_sd_ > 0) y += noise(noise_sd_);
      const auto& e = est.update({static_cast<double>(t), y});
      if (e.status != dremlib::chirp::Status::ok &&
          e.status != dremlib::chirp::Status::out_of_range) {
        throw std::runtime_error(std::string("sample at t = ") + format_number(double(t)) +
                                 " rejected: " + dremlib::chirp::to_string(e.status));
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
  dremlib::sim::PowerLawChirp sig;
  sig.n = config.get("signal.n", 3.0);
  sig.A = config.get("signal.A", 1.5);
  sig.omega0 = config.get("signal.omega0", 2.1);
  sig.phi = config.get("signal.phi", 0.0);
  const double t0 = config.get("signal.t0", 1.0);
  const double t_end = config.get("signal.t_end", 8.0);
  const double rate = config.get("signal.rate", 10000.0);
  const double noise_sd = config.get("noise.sd", 0.0);
  const auto seed = config.get("noise.seed", std::int64_t{1});
  const auto every = config.get("output.every", std::int64_t{10});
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
  if (seed < 0) config.fail("noise.seed", "must be >= 0");
  if (every < 1) config.fail("output.every", "must be >= 1");
  dremlib::chirp::Config<double> cfg;
  cfg.n = sig.n;
  cfg.t0 = t0;
  chirp_cli::read_estimator(config, cfg);
  chirp_cli::check(config, cfg);  // signal.n and signal.t0 as the estimator sees them
  return std::make_unique<ChirpScenario>(sig, t0, t_end, rate, noise_sd,
                                         static_cast<std::uint64_t>(seed), static_cast<long>(every),
                                         cfg);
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

// `drem simulate nomoto`: [Dang2021]'s example, Nomoto ship steering, time-varying coefficients,
// y' = a(t) y|y| + b(t) u, a and b polynomials in t (the paper: a = -0.5 t, b = -0.2 t, u = 15,
// y(0) = 0). The plant is integrated by Boost.Odeint's adaptive Dormand-Prince
// (include/drem/sim/nomoto.hpp) and sampled at `rate`; white Gaussian noise of standard
// deviation noise.sd may be added to the measured y, from which the regressor y|y| is formed.
// The estimator is dremlib::timevarying with a and b polynomials of the plant's degrees; its keys
// are those of `drem estimate timevarying`. Built-in settings: scenarios/nomoto.toml (the paper's
// settings). Figures: the paper's figures 1-3 (the derivatives a', b'; a; b, each against the
// truth, with the errors on a log scale) and the signals y, w, |Delta|.
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "compare_records.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "drem/sim/nomoto.hpp"
#include "key_table.hpp"
#include "models/timevarying.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

namespace tv = dremlib::timevarying;

// What the scenario runs besides the estimator: the plant's polynomials and constant rudder
// (the paper's, dremlib::sim::NomotoPaper), the run (dremlib::sim::NomotoRun: y0, duration, rate,
// noise) and how much of it is written.
struct NomotoSettings {
  std::vector<double> a{dremlib::sim::NomotoPaper::a.begin(), dremlib::sim::NomotoPaper::a.end()};
  std::vector<double> b{dremlib::sim::NomotoPaper::b.begin(), dremlib::sim::NomotoPaper::b.end()};
  double u = dremlib::sim::NomotoPaper::u;
  dremlib::sim::NomotoRun run{};
  std::int64_t every = 1;
};

// The scenario's own keys, one table (key_table.hpp): the defaults are NomotoSettings{}'s.
const KeyTable<NomotoSettings>& settings_table() {
  namespace io = key_io;
  using N = NomotoSettings;
  static const KeyTable<N> t(
      {
          {"plant.a", "array of numbers",
           "a(t) = a0 + a1 t + ...: coefficients in rising powers (sets the degree estimated)", "",
           "", io::numbers<N>([](N& n) -> std::vector<double>& { return n.a; })},
          {"plant.b", "array of numbers", "b(t) likewise", "", "",
           io::numbers<N>([](N& n) -> std::vector<double>& { return n.b; })},
          {"plant.u", "number", "rudder u (constant)", "", "",
           io::value<N, double>([](N& n) -> double& { return n.u; })},
          {"plant.y0", "number", "y(0), the initial yaw rate", "", "",
           io::value<N, double>([](N& n) -> double& { return n.run.y0; })},
          {"duration", "number", "simulated time [s]", "", "",
           io::value<N, double>([](N& n) -> double& { return n.run.duration; })},
          {"rate", "number", "samples per second", "", "",
           io::value<N, double>([](N& n) -> double& { return n.run.rate; })},
          {"noise.sd", "number", "standard deviation of white Gaussian noise on the measured y", "",
           "", io::value<N, double>([](N& n) -> double& { return n.run.noise_std; })},
          {"noise.seed", "integer", "seed of the noise", "", "",
           io::seed<N>([](N& n) -> std::uint64_t& { return n.run.seed; })},
          {"output.every", "integer", "write every N-th sample to estimates.csv", "", "",
           io::value<N, std::int64_t>([](N& n) -> std::int64_t& { return n.every; })},
      },
      N{});
  return t;
}

// The scenario's keys, then the estimator's ([estimator], as `drem estimate timevarying`).
const std::vector<ConfigKey>& nomoto_keys() {
  static const std::vector<ConfigKey> keys =
      joined(settings_table().docs(), timevarying_cli::estimator_table().docs());
  return keys;
}

class NomotoScenario final : public Simulation {
 public:
  NomotoScenario(const dremlib::sim::NomotoRun& run, int degree_a, int degree_b, long every,
                 const tv::Config<double>& cfg)
      : run_(run), degree_{degree_a, degree_b}, every_(every), cfg_(cfg) {
    columns_ = {"y", "y_measured", "u"};
    const char* names[2] = {"a", "b"};
    for (int p = 0; p < 2; ++p) {
      for (int j = 0; j <= degree_[p]; ++j) {
        const std::string c = std::string(names[p]) + (j ? "_d" + std::to_string(j) : "");
        columns_.push_back(c + "_true");
        columns_.push_back(c);
      }
    }
    for (const char* c : {"w", "delta", "abs_delta", "converged", "initial_error"}) {
      columns_.emplace_back(c);
    }
  }

  std::vector<std::string> columns() const override { return columns_; }

  std::vector<ParameterSpec> parameters() const override {
    std::vector<ParameterSpec> out;
    const char* names[2] = {"a", "b"};
    for (int p = 0; p < 2; ++p) {
      for (int j = 0; j <= degree_[p]; ++j) {
        const std::string c = std::string(names[p]) + (j ? "_d" + std::to_string(j) : "");
        out.push_back({.name = c, .true_column = c + "_true", .estimate_column = c});
      }
    }
    return out;
  }

  std::vector<Figure> figures() const override {
    auto against_truth = [](const std::string& c, const std::string& label,
                            const std::string& unit) {
      return Panel{.ylabel = label + " " + unit,
                   .series = {{.column = c + "_true", .label = label, .style = "truth"},
                              {.column = c, .label = label + " estimate"}}};
    };
    auto error = [](const std::string& c, const std::string& label, const std::string& unit) {
      return Panel{.ylabel = "|error| " + unit,
                   .log_y = true,
                   .series = {{.column = c,
                               .label = "|" + label + " estimate - " + label + "|",
                               .style = "error",
                               .minus = c + "_true"}}};
    };
    std::vector<Figure> figs;
    if (degree_[0] >= 1 && degree_[1] >= 1) {
      figs.push_back({.file = "nomoto_fig1_derivatives.png",
                      .title = "Fig. 1: the estimated derivatives a'(t), b'(t)",
                      .panels = {against_truth("a_d1", "a'", "[1/(rad s)]"),
                                 against_truth("b_d1", "b'", "[1/s^2]")}});
    }
    figs.push_back({.file = "nomoto_fig2_a.png",
                    .title = "Fig. 2: a(t) and its estimate",
                    .panels = {against_truth("a", "a", "[1/rad]"), error("a", "a", "[1/rad]")}});
    figs.push_back({.file = "nomoto_fig3_b.png",
                    .title = "Fig. 3: b(t) and its estimate",
                    .panels = {against_truth("b", "b", "[1/s]"), error("b", "b", "[1/s]")}});
    figs.push_back(
        {.file = "nomoto_signals.png",
         .title = "Output, excitation and the share of the prior left",
         .panels = {{.ylabel = "y [rad/s]",
                     .series = {{.column = "y_measured", .label = "y measured", .style = "signal"},
                                {.column = "y", .label = "y", .style = "truth"}}},
                    {.ylabel = "|Delta| [-]",
                     .log_y = true,
                     .series = {{.column = "abs_delta", .label = "|Delta|", .style = "signal"}}},
                    {.ylabel = "w [-]",
                     .log_y = true,
                     .series = {{.column = "w", .label = "w", .style = "signal"}}}}});
    return figs;
  }

  std::shared_ptr<ComparisonRecord> record_comparison(bool noise_free) const override {
    return record_nomoto(run_, cfg_, noise_free);
  }

  void run(RowSink& sink) override {
    dremlib::sim::NomotoSimulator sim(run_);
    const auto est_ptr = std::make_unique<tv::Estimator<double>>(cfg_);  // ~120 kB, once
    auto& est = *est_ptr;
    std::vector<double> row(columns_.size());
    long k = 0;
    while (!sim.done()) {
      const auto s = sim.next();
      const double ym = s.y_measured;
      const auto& e = est.update({s.t, ym, {ym * std::abs(ym), s.u}});
      if (!e.accepted) {
        throw std::runtime_error("the estimator rejected the sample at t = " + format_number(s.t));
      }
      if (k++ % every_ != 0 && !sim.done()) continue;
      std::size_t c = 0;
      row[c++] = s.y;
      row[c++] = ym;
      row[c++] = s.u;
      for (int p = 0; p < 2; ++p) {
        const auto& truth = p == 0 ? s.a : s.b;
        for (int j = 0; j <= degree_[p]; ++j) {
          row[c++] = j < 3 ? truth[static_cast<std::size_t>(j)] : derivative(p, j, s.t);
          row[c++] = e.value(p, j);
        }
      }
      row[c++] = e.w;
      row[c++] = e.delta;
      row[c++] = std::abs(e.delta);
      row[c++] = e.converged ? 1.0 : 0.0;
      row[c++] = e.initial_error;
      sink.row(s.t, row);
    }
  }

 private:
  double derivative(int p, int j, double t) const {
    return (p == 0 ? run_.plant.a : run_.plant.b)(t, j);
  }

  dremlib::sim::NomotoRun run_;
  int degree_[2];
  long every_;
  tv::Config<double> cfg_;
  std::vector<std::string> columns_;
};

std::unique_ptr<Simulation> make_nomoto(ConfigReader& config) {
  NomotoSettings settings;
  settings_table().read(config, "", settings);
  const std::vector<double>& a = settings.a;
  const std::vector<double>& b = settings.b;
  for (const auto& [key, c] : {std::pair{"plant.a", &a}, std::pair{"plant.b", &b}}) {
    if (c->empty() || c->size() > 4) {
      config.fail(key, "needs 1 to 4 coefficients (a polynomial of degree 0 to 3)");
    }
    for (double v : *c) {
      if (!std::isfinite(v)) config.fail(key, "every coefficient must be finite");
    }
  }
  dremlib::sim::NomotoRun run = settings.run;
  run.plant.a = dremlib::sim::Trajectory::polynomial(a);
  run.plant.b = dremlib::sim::Trajectory::polynomial(b);
  run.plant.u = dremlib::sim::Trajectory::constant(settings.u);
  const std::int64_t every = settings.every;
  if (every < 1) config.fail("output.every", "must be at least 1");
  if (!(std::isfinite(run.y0))) config.fail("plant.y0", "must be finite");
  if (!(std::isfinite(run.duration) && run.duration > 0)) {
    config.fail("duration", "must be finite and > 0");
  }
  if (!(std::isfinite(run.rate) && run.rate > 0)) config.fail("rate", "must be finite and > 0");
  if (!(std::isfinite(run.noise_std) && run.noise_std >= 0)) {
    config.fail("noise.sd", "must be finite and >= 0");
  }
  if (!std::isfinite(settings.u)) config.fail("plant.u", "must be finite");
  tv::Config<double> cfg;
  cfg.add(tv::Parameter<double>::polynomial(static_cast<int>(a.size()) - 1));
  cfg.add(tv::Parameter<double>::polynomial(static_cast<int>(b.size()) - 1));
  timevarying_cli::read_settings(config, cfg.estimator);
  config.check(cfg.validate());
  return std::make_unique<NomotoScenario>(run, static_cast<int>(a.size()) - 1,
                                          static_cast<int>(b.size()) - 1, static_cast<long>(every),
                                          cfg);
}

}  // namespace

const ScenarioAdapter& nomoto_scenario() {
  static const ScenarioAdapter adapter{
      .name = "nomoto",
      .summary = "[Dang2021]: a(t), b(t) of Nomoto ship steering y' = a y|y| + b u (figs. 1-3)",
      .keys = nomoto_keys(),
      .make = make_nomoto,
  };
  return adapter;
}

}  // namespace dremcli

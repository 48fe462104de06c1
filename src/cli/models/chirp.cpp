// `drem estimate chirp`: amplitude, frequency and phase of y = A sin(w0 t^n + phi)
// ([Korotina2020])
// from a CSV with columns t, y; the library model dremlib::chirp (include/drem/models/chirp/).
//
// Output columns: A, omega0, phi, theta1, theta2, theta3, delta, settled, then w and anchor, then
// refined, A_sd, omega0_sd, phi_sd, noise_sd (estimator.refine = "rls": A, omega0 and phi are the
// refinement's once refined is 1; the sd columns NaN before).
// theta = (y, y', omega0^2) at t = anchor (the paper's theta while anchor = t0; the anchor moves
// every estimator.reanchor seconds once settled); settled is 1 or 0; w is the share of the
// initial error still left. Without signal.t0 the first row's t is t0; a row before t0 is a data
// error (skipped with --skip-bad-rows).
#include "models/chirp.hpp"

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "drem/models/chirp/estimator.hpp"
#include "model.hpp"
#include "models/columns.hpp"
#include "text.hpp"

namespace dremcli {

namespace chirp_cli {

namespace {

constexpr std::size_t signal_keys = 2;  // signal.n, signal.t0: the first rows of the table

std::vector<Key<Cfg>> rows() {
  namespace io = key_io;
  using dremlib::chirp::Clock;
  using Vec3 = Eigen::Vector3d;
  KeyIo<Cfg> gamma{[](ConfigReader& config, const std::string& key, Cfg& cfg) {
                     const std::string_view type = config.type_of(key);
                     if (type == "array") {
                       const auto g = config.require<std::vector<double>>(key);
                       if (g.size() != 3) {
                         config.fail(key, "needs one number or three, got " +
                                              std::to_string(g.size()) + " numbers");
                       }
                       cfg.gamma = Vec3(g[0], g[1], g[2]);
                     } else if (!type.empty()) {
                       cfg.gamma.setConstant(config.require<double>(key));
                     }
                   },
                   [](const Cfg& cfg) {
                     const Vec3& g = cfg.gamma;
                     return g(0) == g(1) && g(1) == g(2) ? io::show_number(g(0))
                                                         : io::show_numbers(g.data(), 3);
                   },
                   ""};
  return {
      {"signal.n", "number", "exponent of the phase w0 t^n, > 1", "n", "n",
       io::read_by_model<Cfg>("")},
      {"signal.t0", "number", "start of the data (> 0); earlier rows are rejected", "t0", "t0",
       io::read_by_model<Cfg>("first t")},
      {"estimator.preset", "string",
       "default (scale-free: the gain normalised by the peak of Delta, gamma 8, refine rls) or "
       "paper ([Korotina2020]'s example: gamma 3.5 on the raw Delta, refine none); keys set "
       "below override it",
       "preset", "preset", io::read_by_model<Cfg>("\"default\"")},
      {"estimator.normalized", "boolean",
       "gain gamma (Delta / peak|Delta|)^2 (scale-free) instead of gamma Delta^2 (the paper's)",
       "normalized", "normalized",
       io::value<Cfg, bool>([](Cfg& c) -> bool& { return c.normalized; })},
      {"estimator.a", "number", "forgetting rate of the Kreisselmeier extension (eq. 13)", "a", "a",
       io::value<Cfg, double>([](Cfg& c) -> double& { return c.a; })},
      {"estimator.gamma", "number or array of 3 numbers", "gradient gains (eq. 15)", "gamma",
       "gamma", gamma},
      {"estimator.prior", "array of 3 numbers",
       "initial estimate of (y, y', omega0^2) at the first sample", "prior", "prior",
       io::vector3<Cfg>([](Cfg& c) -> Vec3& { return c.prior; },
                        "needs three numbers (y, y', omega0^2), got ")},
      {"estimator.omega_min", "number", "projection max(omega_min^2, th3) in A; 0: none",
       "omega_min", "omega_min",
       io::value<Cfg, double>([](Cfg& c) -> double& { return c.omega_min; })},
      {"estimator.nodes", "integer", "samples in the quadrature's interpolant, 2..8", "nodes",
       "nodes", io::value<Cfg, int>([](Cfg& c) -> int& { return c.nodes; })},
      {"estimator.reanchor", "number", "re-anchoring period once settled [s]; 0: never", "reanchor",
       "reanchor", io::value<Cfg, double>([](Cfg& c) -> double& { return c.reanchor; })},
      {"estimator.decorrelate", "boolean",
       "keep Psi's columns decorrelated (exact; needs equal gains)", "decorrelate", "decorrelate",
       io::value<Cfg, bool>([](Cfg& c) -> bool& { return c.decorrelate; })},
      {"estimator.clock", "string", "clock of the extension and gradient: t or tau = t^n", "clock",
       "clock",
       io::choice<Cfg, Clock>([](Cfg& c) -> Clock& { return c.clock; },
                              {{"t", Clock::t}, {"tau", Clock::tau}}, "must be")},
      {"estimator.refine", "string",
       "rls (from w <= 1e-2 on, the least-squares fit of the signal model by recursive "
       "Gauss-Newton, with error bars) or none (the finite-time estimate throughout)",
       "refine", "refine",
       io::choice<Cfg, dremlib::Refine>(
           [](Cfg& c) -> dremlib::Refine& { return c.refine; },
           {{"none", dremlib::Refine::none}, {"rls", dremlib::Refine::rls}}, "must be")},
      {"estimator.settle_w", "number",
       "settled once the share of the initial error left is below this", "settle_w", "settle_w",
       io::value<Cfg, double>([](Cfg& c) -> double& { return c.settle_w; })},
  };
}

}  // namespace

const KeyTable<Cfg>& table() {
  static const KeyTable<Cfg> t(rows(), Cfg{}, {{"paper", Cfg::paper()}},
                               {{"estimator.theta0", "estimator.prior"}});
  return t;
}

std::span<const ConfigKey> estimator_docs() {
  return table().docs().subspan(signal_keys);
}

void read_estimator(ConfigReader& config, Cfg& cfg) {
  const std::string preset = config.get("estimator.preset", std::string("default"));
  if (preset == "paper") {
    const double n = cfg.n, t0 = cfg.t0;
    cfg = Cfg::paper();
    cfg.n = n;
    cfg.t0 = t0;
  } else if (preset != "default") {
    config.fail("estimator.preset", "expected \"default\" or \"paper\", got \"" + preset + "\"");
  }
  table().read(config, "", cfg);
}

void check(const ConfigReader& config, const Cfg& cfg) {
  table().report(config, "", cfg.validate());
}

bool read(ConfigReader& config, Cfg& cfg) {
  cfg.n = config.require<double>("signal.n");
  const auto t0 = config.find<double>("signal.t0");
  if (t0) cfg.t0 = *t0;
  read_estimator(config, cfg);
  check(config, cfg);  // with the default t0 = 1 when t0 comes from the data
  return t0.has_value();
}

}  // namespace chirp_cli

namespace {

using Estimator = dremlib::chirp::Estimator<double>;

class Chirp final : public Model {
 public:
  Chirp(const dremlib::chirp::Config<double>& cfg, bool t0_given) : cfg_(cfg), t0_given_(t0_given) {
    if (t0_given_) est_.emplace(cfg_);
  }

  std::vector<std::string> inputs() const override { return {"y"}; }
  std::vector<std::string> outputs() const override {
    return {columns::chirp.begin(), columns::chirp.end()};
  }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    if (!est_) {  // t0 = the first row's t
      if (!(t > 0)) {
        return "t = " + format_number(t) +
               " must be > 0 for the phase w0 t^n (or set signal.t0 and start the data there)";
      }
      cfg_.t0 = t;
      est_.emplace(cfg_);
    }
    const auto& e = est_->update({t, in[0]});
    switch (e.status) {
      case dremlib::SampleStatus::first:
      case dremlib::SampleStatus::accepted:
      case dremlib::SampleStatus::out_of_range:
        break;
      case dremlib::SampleStatus::rejected_before_t0:
        return "t = " + format_number(t) + " is before signal.t0 = " + format_number(cfg_.t0);
      default:
        return std::string(dremlib::to_string(e.status));
    }
    columns::chirp_row(e, out.first<columns::chirp.size()>());
    return std::nullopt;
  }

 private:
  dremlib::chirp::Config<double> cfg_;
  bool t0_given_;
  std::optional<Estimator> est_;  // in place: no heap
};

std::unique_ptr<Model> make_chirp(ConfigReader& config) {
  dremlib::chirp::Config<double> cfg;
  const bool t0_given = chirp_cli::read(config, cfg);
  return std::make_unique<Chirp>(cfg, t0_given);
}

}  // namespace

const ModelAdapter& chirp_model() {
  static const ModelAdapter adapter{
      .name = "chirp",
      .summary = "A, omega0, phi of y = A sin(omega0 t^n + phi), n known ([Korotina2020])",
      .keys = chirp_cli::table().docs(),
      .make = make_chirp,
  };
  return adapter;
}

}  // namespace dremcli

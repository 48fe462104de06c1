// `drem estimate chirp`: amplitude, frequency and phase of y = A sin(w0 t^n + phi)
// ([Korotina2020])
// from a CSV with columns t, y; the library model dremlib::chirp (include/drem/models/chirp/).
//
// Output columns: A, omega0, phi, theta1, theta2, theta3, delta, settled, then w and anchor.
// theta = (y, y', omega0^2) at t = anchor (the paper's theta while anchor = t0; the anchor moves
// every estimator.reanchor seconds once settled); settled is 1 or 0; w is the share of the
// initial error still left. Without signal.t0 the first row's t is t0; a row before t0 is a data
// error (skipped with --skip-bad-rows).
#include "models/chirp.hpp"

#include <cmath>
#include <optional>

#include "drem/models/chirp/estimator.hpp"
#include "model.hpp"
#include "models/columns.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

using Estimator = dremlib::chirp::Estimator<double>;

constexpr ConfigKey chirp_keys[] = {
    {"signal.n", "number", "", "exponent of the phase w0 t^n, > 1"},
    {"signal.t0", "number", "first t", "start of the data (> 0); earlier rows are rejected"},
    DREM_CHIRP_ESTIMATOR_KEYS};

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
      case dremlib::chirp::Status::ok:
      case dremlib::chirp::Status::out_of_range:
        break;
      case dremlib::chirp::Status::before_t0:
        return "t = " + format_number(t) + " is before signal.t0 = " + format_number(cfg_.t0);
      default:
        return std::string("sample rejected: ") + dremlib::chirp::to_string(e.status);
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
  cfg.n = config.require<double>("signal.n");
  const auto t0 = config.find<double>("signal.t0");
  if (t0) cfg.t0 = *t0;
  chirp_cli::read_estimator(config, cfg);
  chirp_cli::check(config, cfg);  // with the default t0 = 1 when t0 comes from the data
  return std::make_unique<Chirp>(cfg, t0.has_value());
}

}  // namespace

const ModelAdapter& chirp_model() {
  static const ModelAdapter adapter{
      .name = "chirp",
      .summary = "A, omega0, phi of y = A sin(omega0 t^n + phi), n known ([Korotina2020])",
      .keys = chirp_keys,
      .make = make_chirp,
  };
  return adapter;
}

}  // namespace dremcli

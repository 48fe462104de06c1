// Model `mechanical`: online identification of inertia j, viscous friction f and a constant load
// torque tau_L from an angle and a torque ([Pyrkin2023]'s stage 2 as a model of its own,
// docs/pmsm.md and docs/real-data.md):
//   drem estimate mechanical --input log.csv --set columns.torque=torque_meas
// Input columns t, theta (angle [rad], wrapped or not), torque [N m] (their names set by
// columns.theta and columns.torque); output columns t, j, f, tau_L, w, converged (1 or 0) for
// the viscous model, and for friction = coulomb / asymmetric t, j, f, f_c, tau_L / t, j, f_pos,
// f_neg, f_c, tau_L, then w, converged and NAME_identified for each parameter.
// The keys are those of the PMSM model's stage 2 (mechanical_keys.hpp) at the top level, in one
// table with preset and the columns; the library's dremlib::mechanical::Estimator does the work.
#include <memory>
#include <string>
#include <vector>

#include "columns.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "mechanical_keys.hpp"
#include "model.hpp"

namespace dremcli {

namespace {

using Cfg = dremlib::mechanical::Config<double>;

// The model's keys: preset and the input columns (read by make_mechanical), then the Config's;
// defaults shown from the measured preset, the model's default.
std::vector<Key<Cfg>> mechanical_key_rows() {
  std::vector<Key<Cfg>> k = {
      {"preset", "string",
       "measured (measured data at ~1 kHz, quantised encoder: betas 20, 40, 80), default (the "
       "PMSM model's stage 2: betas 50, 75, 100) or paper ([Pyrkin2023]'s stage 2); keys set "
       "below override it",
       "", "", key_io::read_by_model<Cfg>("\"measured\"")},
      {"columns.theta", "string", "input column holding the angle [rad]", "", "",
       key_io::read_by_model<Cfg>("\"theta\"")},
      {"columns.torque", "string",
       "input column holding the torque [N m] (j, f, tau_L take its unit)", "", "",
       key_io::read_by_model<Cfg>("\"torque\"")},
  };
  for (auto& m : mechanical_keys::keys()) k.push_back(std::move(m));
  return k;
}

const KeyTable<Cfg>& mechanical_table() {
  static const KeyTable<Cfg> table(mechanical_key_rows(), Cfg::measured(),
                                   {{"default", Cfg{}}, {"paper", Cfg::paper()}});
  return table;
}

class Mechanical final : public Model {
 public:
  Mechanical(const Cfg& cfg, std::string theta, std::string torque)
      : est_(cfg),
        names_(columns::stage2_parameters(cfg.friction)),
        theta_(std::move(theta)),
        torque_(std::move(torque)) {}

  std::vector<std::string> inputs() const override { return {theta_, torque_}; }
  std::vector<std::string> outputs() const override {
    std::vector<std::string> out = names_;
    out.push_back("w");
    out.push_back("converged");
    if (flags()) {
      for (const auto& n : names_) out.push_back(n + "_identified");
    }
    return out;
  }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    const auto& e = est_.update({t, in[0], in[1]});
    if (!dremlib::taken(e.status)) return std::string(dremlib::to_string(e.status));
    using dremlib::mechanical::Friction;
    std::size_t i = 0;
    out[i++] = e.j;
    if (est_.friction() == Friction::asymmetric) {
      out[i++] = e.f_pos;
      out[i++] = e.f_neg;
    } else {
      out[i++] = e.f;
    }
    if (est_.friction() != Friction::viscous) out[i++] = e.f_c;
    out[i++] = e.tau_L;
    out[i++] = e.w;
    out[i++] = e.converged ? 1.0 : 0.0;
    if (flags()) {
      const auto id = est_.identified();
      for (std::size_t p = 0; p < names_.size(); ++p) out[i++] = id[p] ? 1.0 : 0.0;
    }
    return std::nullopt;
  }

  std::vector<std::string> finish() const override {
    if (!flags()) return {};
    std::string w = columns::not_determined(names_, est_.identified(), est_.estimate());
    if (w.empty()) return {};
    return {w};
  }

 private:
  bool flags() const { return est_.friction() != dremlib::mechanical::Friction::viscous; }

  dremlib::mechanical::Estimator<double> est_;
  std::vector<std::string> names_;
  std::string theta_, torque_;
};

std::string read_column(ConfigReader& config, const std::string& key, const char* fallback) {
  std::string name = config.get(key, fallback);
  if (name.empty() || name == "t" || name.find_first_of(",\"") != std::string::npos) {
    config.fail(
        key, "must name an input column other than t (no commas or quotes), got \"" + name + "\"");
  }
  return name;
}

std::unique_ptr<Model> make_mechanical(ConfigReader& config) {
  std::string theta = read_column(config, "columns.theta", "theta");
  std::string torque = read_column(config, "columns.torque", "torque");
  if (theta == torque) config.fail("columns.torque", "must differ from columns.theta");
  const std::string preset = config.get("preset", "measured");
  Cfg c;
  if (preset == "measured") {
    c = Cfg::measured();
  } else if (preset == "paper") {
    c = Cfg::paper();
  } else if (preset != "default") {
    config.fail("preset",
                "expected \"measured\", \"default\" or \"paper\", got \"" + preset + "\"");
  }
  mechanical_table().read(config, "", c);
  mechanical_table().report(config, "", c.validate());
  return std::make_unique<Mechanical>(c, std::move(theta), std::move(torque));
}

}  // namespace

const ModelAdapter& mechanical_model() {
  static const ModelAdapter adapter{
      .name = "mechanical",
      .summary = "rotor mechanics: inertia j, friction f, load tau_L from an angle and a torque",
      .keys = mechanical_table().docs(),
      .make = make_mechanical,
  };
  return adapter;
}

}  // namespace dremcli

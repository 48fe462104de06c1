// Model `mechanical`: online identification of inertia j, viscous friction f and a constant load
// torque tau_L from an angle and a torque ([Pyrkin2023]'s stage 2 as a model of its own,
// docs/pmsm.md and docs/real-data.md):
//   drem estimate mechanical --input log.csv --set columns.torque=torque_meas
// Input columns t, theta (angle [rad], wrapped or not), torque [N m] (their names set by
// columns.theta and columns.torque); output columns t, j, f, tau_L, w, converged (1 or 0) for
// the viscous model, and for friction = coulomb / asymmetric t, j, f, f_c, tau_L / t, j, f_pos,
// f_neg, f_c, tau_L, then w, converged and NAME_identified for each parameter.
// The keys are the table of mechanical.hpp (the PMSM model's stage 2 keys at the top level, with
// preset and the columns), defined here; the library's dremlib::mechanical::Estimator does the
// work.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "columns.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "mechanical.hpp"
#include "mechanical_keys.hpp"
#include "model.hpp"

namespace dremcli {

namespace mechanical_cli {

namespace {

// The model's keys: preset and the input columns (read by read() and read_inputs()), then the
// Config's.
std::vector<Key<Cfg>> rows() {
  std::vector<Key<Cfg>> k = estimator_keys();
  k.insert(k.begin() + 1, {{"columns.theta", "string", "input column holding the angle [rad]", "",
                            "", key_io::read_by_model<Cfg>("\"theta\"")},
                           {"columns.torque", "string",
                            "input column holding the torque [N m] (j, f, tau_L take its unit)", "",
                            "", key_io::read_by_model<Cfg>("\"torque\"")}});
  return k;
}

std::string read_column(ConfigReader& config, const std::string& key, const char* fallback) {
  std::string name = config.get(key, fallback);
  if (name.empty() || name == "t" || name.find_first_of(",\"") != std::string::npos) {
    config.fail(
        key, "must name an input column other than t (no commas or quotes), got \"" + name + "\"");
  }
  return name;
}

}  // namespace

std::vector<Key<Cfg>> estimator_keys() {
  std::vector<Key<Cfg>> k = {
      {"preset", "string",
       "measured (measured data at ~1 kHz, quantised encoder: betas 20, 40, 80), default (the "
       "PMSM model's stage 2: betas 50, 75, 100) or paper ([Pyrkin2023]'s stage 2); keys set "
       "below override it",
       "", "", key_io::read_by_model<Cfg>("\"measured\"")},
  };
  for (auto& m : mechanical_keys::keys()) k.push_back(std::move(m));
  return k;
}

std::vector<std::pair<std::string, Cfg>> presets(Friction friction) {
  std::vector<std::pair<std::string, Cfg>> p = {
      {"measured", Cfg::measured()}, {"default", Cfg{}}, {"paper", Cfg::paper()}};
  for (auto& [name, c] : p) c.friction = friction;
  return p;
}

const KeyTable<Cfg>& table() {
  static const auto p = presets();
  static const KeyTable<Cfg> t(rows(), p[0].second, {p[1], p[2]});
  return t;
}

Inputs read_inputs(ConfigReader& config) {
  Inputs in{read_column(config, "columns.theta", "theta"),
            read_column(config, "columns.torque", "torque")};
  if (in.theta == in.torque) config.fail("columns.torque", "must differ from columns.theta");
  return in;
}

Cfg read(ConfigReader& config) {
  return read_estimator(config, table(), "", Friction::viscous);
}

Cfg read_estimator(ConfigReader& config, const KeyTable<Cfg>& keys, const std::string& prefix,
                   Friction friction) {
  const auto all = presets(friction);
  const std::string preset = config.get(prefix + "preset", all.front().first);
  const auto it =
      std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.first == preset; });
  if (it == all.end()) {
    config.fail(prefix + "preset",
                "expected \"measured\", \"default\" or \"paper\", got \"" + preset + "\"");
  }
  Cfg c = it->second;
  keys.read(config, prefix, c);
  keys.report(config, prefix, c.validate());
  return c;
}

}  // namespace mechanical_cli

namespace {

class Mechanical final : public Model {
 public:
  Mechanical(const mechanical_cli::Cfg& cfg, mechanical_cli::Inputs in)
      : est_(cfg),
        names_(columns::stage2_parameters(cfg.friction)),
        columns_(columns::mechanical_columns(cfg.friction)),
        in_(std::move(in)) {}

  std::vector<std::string> inputs() const override { return {in_.theta, in_.torque}; }
  std::vector<std::string> outputs() const override { return columns_; }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    const auto& e = est_.update({t, in[0], in[1]});
    if (!dremlib::taken(e.status)) return std::string(dremlib::to_string(e.status));
    columns::mechanical_row(est_, out);
    return std::nullopt;
  }

  std::vector<std::string> finish() const override {
    std::vector<std::string> out;
    if (est_.friction() != dremlib::mechanical::Friction::viscous) {
      std::string w = columns::not_determined(names_, est_.identified(), est_.estimate());
      if (!w.empty()) out.push_back(std::move(w));
    }
    std::string fit = columns::poor_fit(est_.error_bars());
    if (!fit.empty()) out.push_back(std::move(fit));
    return out;
  }

 private:
  dremlib::mechanical::Estimator<double> est_;
  std::vector<std::string> names_, columns_;
  mechanical_cli::Inputs in_;
};

std::unique_ptr<Model> make_mechanical(ConfigReader& config) {
  mechanical_cli::Inputs in = mechanical_cli::read_inputs(config);
  return std::make_unique<Mechanical>(mechanical_cli::read(config), std::move(in));
}

}  // namespace

const ModelAdapter& mechanical_model() {
  static const ModelAdapter adapter{
      .name = "mechanical",
      .summary = "rotor mechanics: inertia j, friction f, load tau_L from an angle and a torque",
      .keys = mechanical_cli::table().docs(),
      .make = make_mechanical,
  };
  return adapter;
}

}  // namespace dremcli

// Model `pmsm`: online identification of a PMSM ([Pyrkin2023], docs/pmsm.md):
//   drem estimate pmsm --input log.csv --set motor.pole_pairs=4 [--set motor.salient=true]
// Input columns t, theta (mechanical angle [rad], wrapped or not), i_alpha, i_beta [A], u_alpha,
// u_beta [V] (the voltage applied from this row's t to the next); output columns t, R, L,
// lambda_m, j, f, tau_L, stage1_w, stage2_w, stage1_converged, stage2_converged (1 or 0); a
// salient motor's Ld, Lq in L's place and NAME_identified for every parameter (columns.hpp).
// The keys are the table of pmsm.hpp, defined here; the library's dremlib::pmsm::Estimator does
// the work.
#include <memory>

#include "columns.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "mechanical_keys.hpp"
#include "model.hpp"
#include "pmsm.hpp"

namespace dremcli {

namespace pmsm_keys {

namespace {

std::vector<Key<Cfg>> rows() {
  namespace io = key_io;
  using Drem = mechanical_keys::Drem;
  using Mech = mechanical_keys::Mech;
  using dremlib::pmsm::Stage2Torque;
  std::vector<Key<Cfg>> k = {
      {"preset", "string",
       "default (works untuned: settles, normalises, accumulates) or paper ([Pyrkin2023]'s own "
       "settings); keys set below override the preset",
       "", "", io::read_by_model<Cfg>("\"default\"")},
      {"motor.pole_pairs", "integer", "number of pole pairs n_p (required)", "pole_pairs",
       "pole_pairs", io::read_by_model<Cfg>("")},
      {"motor.salient", "boolean",
       "a salient motor (L_d != L_q): stage 1 estimates R, Ld, Lq, lambda_m, and stage 2's "
       "torque has the reluctance term",
       "", "salient", io::value<Cfg, bool>([](Cfg& c) -> bool& { return c.salient; })},
      {"stage1.alphas", "array of numbers", "filter constants alpha [rad/s], >= 2", "stage1.alphas",
       "", io::constants<Cfg, 4>([](Cfg & c) -> auto& { return c.stage1.alphas; })},
      {"stage1.post_filter", "number", "rate a of the post-filter a/(p+a) [rad/s]; 0: none",
       "stage1.post_filter", "",
       io::value<Cfg, double>([](Cfg& c) -> double& { return c.stage1.post_filter; })},
      {"stage1.voltage_hold", "string", "hold of u: zero_order or first_order",
       "stage1.voltage_hold", "",
       io::hold<Cfg>([](Cfg& c) -> dremlib::Hold& { return c.stage1.voltage_hold; })},
      {"stage1.current_hold", "string", "hold of i", "stage1.current_hold", "",
       io::hold<Cfg>([](Cfg& c) -> dremlib::Hold& { return c.stage1.current_hold; })},
      {"stage1.angle_hold", "string", "hold of C(theta)", "stage1.angle_hold", "",
       io::hold<Cfg>([](Cfg& c) -> dremlib::Hold& { return c.stage1.angle_hold; })},
      {"stage1.track_drift", "boolean",
       "follow R and lambda_m that drift (forgetting at stage1.forgetting, or a fifth of the "
       "slowest pole); stage 2 then takes the torque with the current lambda_m",
       "stage1.track_drift", "",
       io::value<Cfg, bool>([](Cfg& c) -> bool& { return c.stage1.track_drift; })},
      {"motor.R_ref", "number",
       "winding resistance [Ohm] at motor.T_ref: adds the column T_winding (copper's alpha)",
       "R_ref", "", io::value<Cfg, double>([](Cfg& c) -> double& { return c.R_ref; })},
      {"motor.T_ref", "number", "temperature [deg C] of motor.R_ref", "T_ref", "",
       io::value<Cfg, double>([](Cfg& c) -> double& { return c.T_ref; })},
  };
  for (auto& d : nest<Cfg, Drem>(mechanical_keys::drem_keys("prior (R, L, lambda_m)"), "stage1.",
                                 "stage1", [](Cfg& c) -> Drem& { return c.stage1.drem; })) {
    k.push_back(std::move(d));
  }
  for (auto& m : nest<Cfg, Mech>(mechanical_keys::keys(), "stage2.", "stage2",
                                 [](Cfg& c) -> Mech& { return c.stage2; })) {
    k.push_back(std::move(m));
  }
  k.push_back(
      {"stage2.torque", "string",
       "per_unit_flux (n_p i^T J C, scaled by lambda_m-hat) or estimated_flux (the "
       "paper's n_p i^T J lambda-hat)",
       "stage2_torque", "",
       io::choice<Cfg, Stage2Torque>([](Cfg& c) -> Stage2Torque& { return c.stage2_torque; },
                                     {{"per_unit_flux", Stage2Torque::per_unit_flux},
                                      {"estimated_flux", Stage2Torque::estimated_flux}})});
  k.push_back(
      {"motor.clarke", "string",
       "the log's alpha-beta convention: power (torque n_p i^T J lambda, the paper's) or amplitude "
       "(a three-phase motor's amplitude-invariant alpha-beta: torque 3/2 of it)",
       "clarke", "",
       io::choice<Cfg, dremlib::pmsm::Clarke>(
           [](Cfg& c) -> dremlib::pmsm::Clarke& { return c.clarke; },
           {{"power", dremlib::pmsm::Clarke::power},
            {"amplitude", dremlib::pmsm::Clarke::amplitude}})});
  k.push_back({"compensation.dead_time", "number",
               "inverter dead time [s]: the logged command is corrected by -sign(i_x) vdc "
               "dead_time / T_pwm per phase (with compensation.vdc)",
               "compensation.dead_time", "",
               io::value<Cfg, double>([](Cfg& c) -> double& { return c.compensation.dead_time; })});
  k.push_back({"compensation.vdc", "number", "DC-link voltage [V] for compensation.dead_time",
               "compensation.vdc", "",
               io::value<Cfg, double>([](Cfg& c) -> double& { return c.compensation.vdc; })});
  k.push_back({"compensation.delay_periods", "integer",
               "samples from the logged command to the applied voltage (0 to 8)",
               "compensation.delay_periods", "",
               io::value<Cfg, int>([](Cfg& c) -> int& { return c.compensation.delay_periods; })});
  return k;
}

}  // namespace

const KeyTable<Cfg>& table() {
  static const KeyTable<Cfg> t(rows(), Cfg{}, {{"paper", Cfg::paper()}});
  return t;
}

Cfg read(ConfigReader& r, const std::string& prefix, std::int64_t default_pole_pairs) {
  const std::string preset = r.get(prefix + "preset", "default");
  if (preset != "default" && preset != "paper") {
    r.fail(prefix + "preset", "expected \"default\" or \"paper\", got \"" + preset + "\"");
  }
  const std::string pp_key = prefix + "motor.pole_pairs";
  const auto pole_pairs = default_pole_pairs > 0 ? r.get<std::int64_t>(pp_key, default_pole_pairs)
                                                 : r.require<std::int64_t>(pp_key);
  if (pole_pairs < 1 || pole_pairs > 1000) {
    r.fail(pp_key, "the number of pole pairs must be a positive integer, got " +
                       std::to_string(pole_pairs));
  }
  Cfg c = preset == "paper" ? Cfg::paper(int(pole_pairs)) : Cfg{};
  c.pole_pairs = int(pole_pairs);
  table().read(r, prefix, c);
  // The library's own checks, reported under the same keys (prefixed for the scenario).
  table().report(r, prefix, c.validate());
  return c;
}

}  // namespace pmsm_keys

namespace {

class Pmsm final : public Model {
 public:
  explicit Pmsm(const dremlib::pmsm::Config<double>& cfg)
      : est_(cfg),
        columns_(columns::pmsm_columns(cfg.stage2.friction, cfg.salient, cfg.R_ref > 0)) {}

  std::vector<std::string> inputs() const override {
    return {"theta", "i_alpha", "i_beta", "u_alpha", "u_beta"};
  }
  std::vector<std::string> outputs() const override { return columns_; }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    const auto& e = est_.update({t, in[0], in[1], in[2], in[3], in[4]});
    if (!dremlib::taken(e.status)) return std::string(dremlib::to_string(e.status));
    columns::pmsm_row(est_, out);
    return std::nullopt;
  }

  std::vector<std::string> finish() const override {
    std::vector<std::string> out;
    if (est_.salient()) {
      std::string w = columns::stage1_not_determined(est_.stage1_identified());
      if (!w.empty()) out.push_back("stage 1: " + w);
    }
    const auto& m = est_.stage2();
    if (m.friction() == dremlib::mechanical::Friction::viscous) return out;
    std::string w = columns::not_determined(columns::stage2_parameters(m.friction()),
                                            m.identified(), m.estimate());
    if (!w.empty()) out.push_back("stage 2: " + w);
    return out;
  }

 private:
  dremlib::pmsm::Estimator<double> est_;
  std::vector<std::string> columns_;
};

std::unique_ptr<Model> make_pmsm(ConfigReader& config) {
  return std::make_unique<Pmsm>(pmsm_keys::read(config, ""));
}

}  // namespace

const ModelAdapter& pmsm_model() {
  static const ModelAdapter adapter{
      .name = "pmsm",
      .summary =
          "PMSM: R, L (salient: Ld, Lq), lambda_m, then j, f, tau_L from currents, "
          "voltages, angle",
      .keys = pmsm_keys::keys(),
      .make = make_pmsm,
  };
  return adapter;
}

}  // namespace dremcli

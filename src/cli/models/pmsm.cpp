// Model `pmsm`: online identification of a surface PMSM ([Pyrkin2023], docs/pmsm.md):
//   drem estimate pmsm --input log.csv --set motor.pole_pairs=4
// Input columns t, theta (mechanical angle [rad], wrapped or not), i_alpha, i_beta [A], u_alpha,
// u_beta [V] (the voltage applied from this row's t to the next); output columns t, R, L,
// lambda_m, j, f, tau_L, stage1_w, stage2_w, stage1_converged, stage2_converged (1 or 0).
// The keys are those of pmsm.hpp; the library's dremlib::pmsm::Estimator does the work.
#include <memory>

#include "columns.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "model.hpp"
#include "pmsm.hpp"

namespace dremcli {

namespace {

class Pmsm final : public Model {
 public:
  explicit Pmsm(const dremlib::pmsm::Config<double>& cfg) : est_(cfg) {}

  std::vector<std::string> inputs() const override {
    return {"theta", "i_alpha", "i_beta", "u_alpha", "u_beta"};
  }
  std::vector<std::string> outputs() const override {
    return {columns::pmsm.begin(), columns::pmsm.end()};
  }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    const auto& e = est_.update({t, in[0], in[1], in[2], in[3], in[4]});
    using dremlib::pmsm::SampleStatus;
    if (e.status != SampleStatus::accepted && e.status != SampleStatus::first) {
      return std::string(dremlib::mechanical::to_string(e.status));
    }
    columns::pmsm_row(e, out.first<columns::pmsm.size()>());
    return std::nullopt;
  }

 private:
  dremlib::pmsm::Estimator<double> est_;
};

std::unique_ptr<Model> make_pmsm(ConfigReader& config) {
  return std::make_unique<Pmsm>(pmsm_keys::read(config, ""));
}

}  // namespace

const ModelAdapter& pmsm_model() {
  static const ModelAdapter adapter{
      .name = "pmsm",
      .summary = "surface PMSM: R, L, lambda_m, then j, f, tau_L from currents, voltages, angle",
      .keys = pmsm_keys::keys(),
      .make = make_pmsm,
  };
  return adapter;
}

}  // namespace dremcli

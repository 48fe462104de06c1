// Hidden model `echo`: copies input columns to the output, scaled. It exercises the estimate
// pipeline (tests, and the 10-million-row memory test) without any estimator; drem list and the
// --help overview leave it out.
#include <cmath>
#include <limits>

#include "model.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

constexpr ConfigKey echo_keys[] = {
    {"columns", "array of strings", "", "input columns copied to the output, in this order"},
    {"transform.gain", "number", "1.0", "every value is multiplied by this"},
    {"transform.reject_above", "number", "inf",
     "a row with a value of magnitude above this is rejected (a data error from the model)"},
};

class Echo final : public Model {
 public:
  Echo(std::vector<std::string> columns, double gain, double reject_above)
      : columns_(std::move(columns)), gain_(gain), reject_above_(reject_above) {}

  std::vector<std::string> inputs() const override { return columns_; }
  std::vector<std::string> outputs() const override { return columns_; }

  RowError update(double, std::span<const double> in, std::span<double> out) override {
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (std::abs(in[i]) > reject_above_) {
        return "column '" + columns_[i] + "': " + format_number(in[i]) +
               " is above transform.reject_above = " + format_number(reject_above_);
      }
    }
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = gain_ * in[i];
    return std::nullopt;
  }

 private:
  std::vector<std::string> columns_;
  double gain_;
  double reject_above_;
};

std::unique_ptr<Model> make_echo(ConfigReader& config) {
  auto columns = config.require<std::vector<std::string>>("columns");
  if (columns.empty()) config.fail("columns", "must name at least one column");
  const double gain = config.get("transform.gain", 1.0);
  const double reject_above =
      config.get("transform.reject_above", std::numeric_limits<double>::infinity());
  if (!(reject_above > 0)) {
    config.fail("transform.reject_above", "must be positive, got " + format_number(reject_above));
  }
  return std::make_unique<Echo>(std::move(columns), gain, reject_above);
}

}  // namespace

const ModelAdapter& echo_model() {
  static const ModelAdapter adapter{
      .name = "echo",
      .summary = "copies columns to the output (for testing the pipeline)",
      .keys = echo_keys,
      .make = make_echo,
      .hidden = true,
  };
  return adapter;
}

}  // namespace dremcli

// The estimator keys of the timevarying model ([Dang2021], parameters from known generators),
// shared by `drem estimate timevarying` (models/timevarying.cpp) and `drem simulate nomoto`
// (scenarios/nomoto.cpp):
//   [estimator]  preset ("default" or "paper"), lambdas, gamma, rho, normalized, normalization,
//                peak_decay, extension, forgetting, initial_error, theta0
// Each maps onto dremlib::timevarying::Settings (include/drem/models/timevarying/config.hpp),
// whose validate() reports its problems under these same dotted keys.
#pragma once

#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/timevarying/config.hpp"

namespace dremcli::timevarying_cli {

// The [estimator] keys, for the adapters' key tables (--help).
#define DREM_TIMEVARYING_ESTIMATOR_KEYS                                                       \
  {"estimator.preset", "string", "default",                                                   \
   "default (scale-free, measured) or paper (the paper's settings); other keys override it"}, \
      {"estimator.lambdas", "array of numbers", "1, 2, ..., unknowns",                        \
       "filter constants, distinct, > 0, at least one per unknown"},                          \
      {"estimator.gamma", "number", "1 (paper: 1000)", "gain of the finite-time estimator"},  \
      {"estimator.rho", "number", "0.5 (paper: 1)", "exact once w < rho, in (0, 1]"},         \
      {"estimator.normalized", "boolean", "true (paper: false)",                              \
       "scale-free gain (see normalization) instead of gamma Delta^2"},                       \
      {"estimator.normalization", "string", "energy",                                         \
       "energy (gamma Delta^2 / int Delta^2) or peak (gamma (Delta / max |Delta|)^2)"},       \
      {"estimator.peak_decay", "number", "0", "peak normalisation: forgetting rate [1/s]"},   \
      {"estimator.extension", "string", "kreisselmeier (paper: none)",                        \
       "kreisselmeier (all samples, carried along the generator) or none (per sample)"},      \
      {"estimator.forgetting", "number", "0", "forgetting rate of the extension [1/s]"},      \
      {"estimator.initial_error", "boolean", "true (paper: false)",                           \
       "estimate the error of the first sample of the output (the paper's Remark 2)"},        \
      {"estimator.theta0", "array of numbers", "zeros",                                       \
       "prior of every parameter and its derivatives, in parameter order"},

// Reads the [estimator] keys into s (the preset first, then every key given overrides it).
inline void read_settings(ConfigReader& config, dremlib::timevarying::Settings<double>& s) {
  namespace tv = dremlib::timevarying;
  const std::string preset = config.get("estimator.preset", "default");
  if (preset == "paper") {
    s = tv::Settings<double>::paper();
  } else if (preset == "default") {
    s = tv::Settings<double>{};
  } else {
    config.fail("estimator.preset", "must be \"default\" or \"paper\", got \"" + preset + "\"");
  }
  if (const auto ls = config.find<std::vector<double>>("estimator.lambdas")) {
    if (ls->empty()) config.fail("estimator.lambdas", "must name at least one filter constant");
    if (ls->size() > static_cast<std::size_t>(tv::max_banks)) {
      config.fail("estimator.lambdas", "at most " + std::to_string(tv::max_banks) +
                                           " filter constants, got " + std::to_string(ls->size()));
    }
    s.lambda_count = static_cast<int>(ls->size());
    for (std::size_t i = 0; i < ls->size(); ++i) s.lambdas[i] = (*ls)[i];
  }
  s.gamma = config.get("estimator.gamma", s.gamma);
  s.rho = config.get("estimator.rho", s.rho);
  s.normalized = config.get("estimator.normalized", s.normalized);
  const std::string norm = config.get(
      "estimator.normalization", s.normalization == tv::Normalization::peak ? "peak" : "energy");
  if (norm == "energy") {
    s.normalization = tv::Normalization::energy;
  } else if (norm == "peak") {
    s.normalization = tv::Normalization::peak;
  } else {
    config.fail("estimator.normalization", "must be \"energy\" or \"peak\", got \"" + norm + "\"");
  }
  s.peak_decay = config.get("estimator.peak_decay", s.peak_decay);
  const std::string ext = config.get("estimator.extension",
                                     s.extension == tv::Extension::none ? "none" : "kreisselmeier");
  if (ext == "kreisselmeier") {
    s.extension = tv::Extension::kreisselmeier;
  } else if (ext == "none") {
    s.extension = tv::Extension::none;
  } else {
    config.fail("estimator.extension",
                "must be \"kreisselmeier\" or \"none\", got \"" + ext + "\"");
  }
  s.forgetting = config.get("estimator.forgetting", s.forgetting);
  s.initial_error = config.get("estimator.initial_error", s.initial_error);
  if (const auto th = config.find<std::vector<double>>("estimator.theta0")) {
    if (th->size() > static_cast<std::size_t>(tv::max_states)) {
      config.fail("estimator.theta0", "at most " + std::to_string(tv::max_states) +
                                          " values, got " + std::to_string(th->size()));
    }
    s.theta0_count = static_cast<int>(th->size());
    for (std::size_t i = 0; i < th->size(); ++i) s.theta0[i] = (*th)[i];
  }
}

}  // namespace dremcli::timevarying_cli

// The estimator keys of the chirp model ([Korotina2020], y = A sin(w0 t^n + phi)), shared by
// `drem estimate chirp` (models/chirp.cpp) and `drem simulate chirp` (scenarios/chirp.cpp):
//   [signal]     n (required), t0
//   [estimator]  a, gamma (one number or three), theta0 (three numbers), omega_min, nodes,
//                reanchor, decorrelate, clock ("t" or "tau"), settle_w
// Each maps onto dremlib::chirp::Config (include/drem/models/chirp/config.hpp); its validate()
// problems are reported under these dotted keys.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"
#include "drem/models/chirp/config.hpp"
#include "text.hpp"

namespace dremcli::chirp_cli {

// The [estimator] keys, for the adapters' key tables (--help).
#define DREM_CHIRP_ESTIMATOR_KEYS                                                                \
  {"estimator.a", "number", "0.5", "forgetting rate of the Kreisselmeier extension (eq. 13)"},   \
      {"estimator.gamma", "number or array of 3 numbers", "3.5", "gradient gains (eq. 15)"},     \
      {"estimator.theta0", "array of 3 numbers", "[0, 0, 1]",                                    \
       "initial estimate of (y, y', omega0^2) at the first sample"},                             \
      {"estimator.omega_min", "number", "0", "projection max(omega_min^2, th3) in A; 0: none"},  \
      {"estimator.nodes", "integer", "8", "samples in the quadrature's interpolant, 2..8"},      \
      {"estimator.reanchor", "number", "5", "re-anchoring period once settled [s]; 0: never"},   \
      {"estimator.decorrelate", "boolean", "true",                                               \
       "keep Psi's columns decorrelated (exact; needs equal gains)"},                            \
      {"estimator.clock", "string", "t", "clock of the extension and gradient: t or tau = t^n"}, \
      {"estimator.settle_w", "number", "1e-8",                                                   \
       "settled once the share of the initial error left is below this"},

// Where a Config field's problems are reported.
inline std::string dotted(std::string_view key) {
  if (key == "n" || key == "t0") return "signal." + std::string(key);
  return "estimator." + std::string(key);
}

// Reads the [estimator] keys into cfg (signal.n and signal.t0 are the caller's).
inline void read_estimator(ConfigReader& config, dremlib::chirp::Config<double>& cfg) {
  cfg.a = config.get("estimator.a", cfg.a);
  const std::string_view gamma_type = config.type_of("estimator.gamma");
  if (gamma_type == "array") {
    const auto g = config.require<std::vector<double>>("estimator.gamma");
    if (g.size() != 3) {
      config.fail("estimator.gamma",
                  "needs one number or three, got " + std::to_string(g.size()) + " numbers");
    }
    cfg.gamma = Eigen::Vector3d(g[0], g[1], g[2]);
  } else if (!gamma_type.empty()) {
    cfg.gamma.setConstant(config.require<double>("estimator.gamma"));
  }
  if (const auto th = config.find<std::vector<double>>("estimator.theta0")) {
    if (th->size() != 3) {
      config.fail("estimator.theta0",
                  "needs three numbers (y, y', omega0^2), got " + std::to_string(th->size()));
    }
    cfg.theta0 = Eigen::Vector3d((*th)[0], (*th)[1], (*th)[2]);
  }
  cfg.omega_min = config.get("estimator.omega_min", cfg.omega_min);
  cfg.nodes = config.get("estimator.nodes", cfg.nodes);
  cfg.reanchor = config.get("estimator.reanchor", cfg.reanchor);
  cfg.decorrelate = config.get("estimator.decorrelate", cfg.decorrelate);
  const std::string clock = config.get("estimator.clock", "t");
  if (clock == "t") {
    cfg.clock = dremlib::chirp::Clock::t;
  } else if (clock == "tau") {
    cfg.clock = dremlib::chirp::Clock::tau;
  } else {
    config.fail("estimator.clock", "must be \"t\" or \"tau\", got \"" + clock + "\"");
  }
  cfg.settle_w = config.get("estimator.settle_w", cfg.settle_w);
}

// Reports cfg.validate()'s problems under their dotted keys.
inline void check(const ConfigReader& config, const dremlib::chirp::Config<double>& cfg) {
  struct Item {
    std::string key;
    const char* message;
  };
  std::vector<Item> items;
  for (const auto& p : cfg.validate()) items.push_back({dotted(p.key), p.message});
  config.check(items);
}

}  // namespace dremcli::chirp_cli

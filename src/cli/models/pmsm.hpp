// The PMSM model's configuration keys, read the same way by `drem estimate pmsm` (keys at the top
// level) and by `drem simulate pmsm` (keys under "estimator."): preset, motor.pole_pairs, [stage1],
// [stage2]. Every key maps to a field of dremlib::pmsm::Config
// (include/drem/models/pmsm/config.hpp); the library's validate() then checks the values and its
// problems are reported by key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/pmsm/config.hpp"
#include "mechanical_keys.hpp"
#include "text.hpp"

namespace dremcli::pmsm_keys {

using Cfg = dremlib::pmsm::Config<double>;

// Documentation of the keys (relative to the prefix), for --help and "did you mean".
inline const std::vector<ConfigKey>& keys() {
  static const std::vector<ConfigKey> k = {
      {"preset", "string", "\"default\"",
       "default (works untuned: settles, normalises, accumulates) or paper ([Pyrkin2023]'s own "
       "settings); keys set below override the preset"},
      {"motor.pole_pairs", "integer", "", "number of pole pairs n_p (required)"},
      {"stage1.alphas", "array of numbers", "[50, 100]", "filter constants alpha [rad/s], >= 2"},
      {"stage1.post_filter", "number", "50", "rate a of the post-filter a/(p+a) [rad/s]; 0: none"},
      {"stage1.voltage_hold", "string", "\"zero_order\"", "hold of u: zero_order or first_order"},
      {"stage1.current_hold", "string", "\"first_order\"", "hold of i"},
      {"stage1.angle_hold", "string", "\"first_order\"", "hold of C(theta)"},
      DREM_MECHANICAL_DREM_KEYS("stage1.", "1 (paper: 2000)", "500", "prior (R, L, lambda_m)"),
      DREM_MECHANICAL_FILTER_KEYS("stage2.", "[50, 75, 100]"),
      {"stage2.torque", "string", "\"per_unit_flux\"",
       "per_unit_flux (n_p i^T J C, scaled by lambda_m-hat) or estimated_flux (the paper's "
       "n_p i^T J lambda-hat)"},
      DREM_MECHANICAL_DREM_KEYS("stage2.", "1 (paper: 5000)", "500", "prior (j, f, tau_L)"),
  };
  return k;
}

// The same keys under a prefix ("estimator."), with storage for the prefixed names.
inline std::vector<ConfigKey> prefixed(const std::string& prefix,
                                       std::vector<std::string>& storage) {
  storage.clear();
  storage.reserve(keys().size());
  for (const auto& k : keys()) storage.push_back(prefix + std::string(k.key));
  std::vector<ConfigKey> out;
  for (std::size_t i = 0; i < keys().size(); ++i) {
    out.push_back({storage[i], keys()[i].type, keys()[i].default_value, keys()[i].help});
  }
  return out;
}

// Reads the keys under prefix into a validated library configuration (ConfigError otherwise).
// default_pole_pairs > 0 makes motor.pole_pairs optional (the scenario knows its motor).
inline Cfg read(ConfigReader& r, const std::string& prefix, std::int64_t default_pole_pairs = 0) {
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

  const std::string s1 = prefix + "stage1.";
  mechanical_keys::read_constants(r, s1 + "alphas", c.stage1.alphas);
  c.stage1.post_filter = r.get(s1 + "post_filter", c.stage1.post_filter);
  c.stage1.voltage_hold = mechanical_keys::read_hold(r, s1 + "voltage_hold", c.stage1.voltage_hold);
  c.stage1.current_hold = mechanical_keys::read_hold(r, s1 + "current_hold", c.stage1.current_hold);
  c.stage1.angle_hold = mechanical_keys::read_hold(r, s1 + "angle_hold", c.stage1.angle_hold);
  mechanical_keys::read_drem(r, s1, c.stage1.drem);

  const std::string s2 = prefix + "stage2.";
  mechanical_keys::read(r, s2, c.stage2);
  if (const auto t = r.find<std::string>(s2 + "torque")) {
    if (*t == "per_unit_flux") {
      c.stage2_torque = dremlib::pmsm::Stage2Torque::per_unit_flux;
    } else if (*t == "estimated_flux") {
      c.stage2_torque = dremlib::pmsm::Stage2Torque::estimated_flux;
    } else {
      r.fail(s2 + "torque", "expected \"per_unit_flux\" or \"estimated_flux\", got \"" + *t + "\"");
    }
  }

  // The library's own checks, reported under the same keys (prefixed for the scenario).
  mechanical_keys::check(r, prefix, c.validate());
  return c;
}

}  // namespace dremcli::pmsm_keys

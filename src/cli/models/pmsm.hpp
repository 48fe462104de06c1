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
#include "text.hpp"

namespace dremcli::pmsm_keys {

using Cfg = dremlib::pmsm::Config<double>;

// Documentation of the keys (relative to the prefix), for --help and "did you mean".
inline const std::vector<ConfigKey>& keys() {
  static const std::vector<ConfigKey> k = {
      {"preset", "string", "\"default\"",
       "default (works untuned: settles, normalises, accumulates) or paper (seed 002's own "
       "settings); keys set below override the preset"},
      {"motor.pole_pairs", "integer", "", "number of pole pairs n_p (required)"},
      {"stage1.alphas", "array of numbers", "[50, 100]", "filter constants alpha [rad/s], >= 2"},
      {"stage1.post_filter", "number", "50", "rate a of the post-filter a/(p+a) [rad/s]; 0: none"},
      {"stage1.voltage_hold", "string", "\"zero_order\"", "hold of u: zero_order or first_order"},
      {"stage1.current_hold", "string", "\"first_order\"", "hold of i"},
      {"stage1.angle_hold", "string", "\"first_order\"", "hold of C(theta)"},
      {"stage1.extension", "string", "\"kreisselmeier\"",
       "kreisselmeier (accumulated, least-squares-like) or normal_equations (the paper's, "
       "instantaneous)"},
      {"stage1.forgetting", "number", "0", "Kreisselmeier forgetting rate [1/s]"},
      {"stage1.equilibrated", "boolean", "true", "mix D M D with D = diag(M)^-1/2 (paper: false)"},
      {"stage1.mu", "number", "1", "scale mu_1 once started (paper: 2000)"},
      {"stage1.start", "number", "auto",
       "start [s after the first row] (paper: 0.2); auto: settle_time_constants / slowest pole"},
      {"stage1.settle_time_constants", "number", "15", "time constants the automatic start waits"},
      {"stage1.gamma", "number", "500", "finite-time estimator gain (paper: 5)"},
      {"stage1.rho", "number", "0.9", "clip rho in (0, 1]"},
      {"stage1.normalized", "boolean", "true",
       "gain normalised by the peak |Delta| (paper: false)"},
      {"stage1.peak_decay", "number", "0", "forgetting rate of that peak [1/s]"},
      {"stage1.prior", "array of numbers", "[0, 0, 0]", "prior (R, L, lambda_m)"},
      {"stage2.betas", "array of numbers", "[50, 75, 100]", "filter constants beta [rad/s], >= 3"},
      {"stage2.theta_hold", "string", "\"first_order\"", "hold of theta"},
      {"stage2.torque_hold", "string", "\"first_order\"", "hold of the torque signal"},
      {"stage2.torque", "string", "\"per_unit_flux\"",
       "per_unit_flux (n_p i^T J C, scaled by lambda_m-hat) or estimated_flux (the paper's "
       "n_p i^T J lambda-hat)"},
      {"stage2.extension", "string", "\"kreisselmeier\"", "as stage1.extension"},
      {"stage2.forgetting", "number", "0", "as stage1.forgetting"},
      {"stage2.equilibrated", "boolean", "true", "as stage1.equilibrated"},
      {"stage2.mu", "number", "1", "scale mu_2 once started (paper: 5000)"},
      {"stage2.start", "number", "auto", "start [s] (paper: 0.4)"},
      {"stage2.settle_time_constants", "number", "15", "as stage1.settle_time_constants"},
      {"stage2.gamma", "number", "500", "as stage1.gamma (paper: 5)"},
      {"stage2.rho", "number", "0.9", "as stage1.rho"},
      {"stage2.normalized", "boolean", "true", "as stage1.normalized"},
      {"stage2.peak_decay", "number", "0", "as stage1.peak_decay"},
      {"stage2.prior", "array of numbers", "[0, 0, 0]", "prior (j, f, tau_L)"},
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

namespace detail {

inline dremlib::Hold read_hold(ConfigReader& r, const std::string& key, dremlib::Hold fallback) {
  const auto v = r.find<std::string>(key);
  if (!v) return fallback;
  if (*v == "zero_order") return dremlib::Hold::zero_order;
  if (*v == "first_order") return dremlib::Hold::first_order;
  r.fail(key, "expected \"zero_order\" or \"first_order\", got \"" + *v + "\"");
}

template <int Max>
void read_constants(ConfigReader& r, const std::string& key,
                    dremlib::mechanical::FilterConstants<double, Max>& out) {
  const auto v = r.find<std::vector<double>>(key);
  if (!v) return;
  out.clear();
  for (double x : *v) out.push_back(x);  // too many: validate() reports it by key
}

inline void read_prior(ConfigReader& r, const std::string& key, Eigen::Vector3d& out) {
  const auto v = r.find<std::vector<double>>(key);
  if (!v) return;
  if (v->size() != 3) r.fail(key, "expected 3 numbers, got " + std::to_string(v->size()));
  out = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

inline void read_drem(ConfigReader& r, const std::string& stage,
                      dremlib::mechanical::DremSettings<double>& d) {
  if (const auto e = r.find<std::string>(stage + "extension")) {
    if (*e == "kreisselmeier") {
      d.extension = dremlib::mechanical::Extension::kreisselmeier;
    } else if (*e == "normal_equations") {
      d.extension = dremlib::mechanical::Extension::normal_equations;
    } else {
      r.fail(stage + "extension",
             "expected \"kreisselmeier\" or \"normal_equations\", got \"" + *e + "\"");
    }
  }
  d.forgetting = r.get(stage + "forgetting", d.forgetting);
  d.equilibrated = r.get(stage + "equilibrated", d.equilibrated);
  d.mu = r.get(stage + "mu", d.mu);
  if (r.type_of(stage + "start") == "string") {
    const std::string s = r.require<std::string>(stage + "start");
    if (s != "auto")
      r.fail(stage + "start", "expected a number [s] or \"auto\", got \"" + s + "\"");
    d.start.reset();
  } else if (const auto s = r.find<double>(stage + "start")) {
    d.start = *s;
  }
  d.settle_time_constants = r.get(stage + "settle_time_constants", d.settle_time_constants);
  d.gamma = r.get(stage + "gamma", d.gamma);
  d.rho = r.get(stage + "rho", d.rho);
  d.scaling.normalized = r.get(stage + "normalized", d.scaling.normalized);
  d.scaling.peak_decay = r.get(stage + "peak_decay", d.scaling.peak_decay);
  read_prior(r, stage + "prior", d.theta0);
}

}  // namespace detail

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
  detail::read_constants(r, s1 + "alphas", c.stage1.alphas);
  c.stage1.post_filter = r.get(s1 + "post_filter", c.stage1.post_filter);
  c.stage1.voltage_hold = detail::read_hold(r, s1 + "voltage_hold", c.stage1.voltage_hold);
  c.stage1.current_hold = detail::read_hold(r, s1 + "current_hold", c.stage1.current_hold);
  c.stage1.angle_hold = detail::read_hold(r, s1 + "angle_hold", c.stage1.angle_hold);
  detail::read_drem(r, s1, c.stage1.drem);

  const std::string s2 = prefix + "stage2.";
  detail::read_constants(r, s2 + "betas", c.stage2.betas);
  c.stage2.theta_hold = detail::read_hold(r, s2 + "theta_hold", c.stage2.theta_hold);
  c.stage2.torque_hold = detail::read_hold(r, s2 + "torque_hold", c.stage2.torque_hold);
  if (const auto t = r.find<std::string>(s2 + "torque")) {
    if (*t == "per_unit_flux") {
      c.stage2_torque = dremlib::pmsm::Stage2Torque::per_unit_flux;
    } else if (*t == "estimated_flux") {
      c.stage2_torque = dremlib::pmsm::Stage2Torque::estimated_flux;
    } else {
      r.fail(s2 + "torque", "expected \"per_unit_flux\" or \"estimated_flux\", got \"" + *t + "\"");
    }
  }
  detail::read_drem(r, s2, c.stage2.drem);

  // The library's own checks, reported under the same keys (prefixed for the scenario).
  const dremlib::Problems problems = c.validate();
  if (!problems.ok()) {
    struct Item {
      std::string key;
      const char* message;
    };
    std::vector<Item> items;
    for (const auto& p : problems) {
      std::string key = p.key;
      if (key == "stage1.theta0") key = "stage1.prior";
      if (key == "stage2.theta0") key = "stage2.prior";
      items.push_back({prefix + key, p.message});
    }
    struct View {
      const char* key;
      const char* message;
    };
    std::vector<View> views;
    for (const auto& i : items) views.push_back({i.key.c_str(), i.message});
    r.check(views);
  }
  return c;
}

}  // namespace dremcli::pmsm_keys

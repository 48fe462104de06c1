// The mechanical model's configuration keys ([Pyrkin2023]'s stage 2: j, f, tau_L from an angle
// and a torque), read the same way by `drem estimate mechanical` (keys at the top level) and by the
// PMSM model's stage 2 (keys under "stage2.", models/pmsm.hpp). Every key maps to a field of
// dremlib::mechanical::Config (include/drem/models/mechanical/config.hpp); the library's
// validate() then checks the values and its problems are reported by key.
#pragma once

#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/mechanical/config.hpp"

namespace dremcli::mechanical_keys {

// The DREM back-end keys shared by both PMSM stages and the mechanical model, each as
// {P "key", type, default, help}; P is the prefix (a string literal, "" or "stage2."), and D_*
// the defaults shown, which differ between the models. Used as list items: MACRO(...),
#define DREM_MECHANICAL_DREM_KEYS(P, D_MU, D_GAMMA, D_PRIOR_HELP)                                \
  {P "extension", "string", "\"kreisselmeier\"",                                                 \
   "kreisselmeier (accumulated, least-squares-like) or normal_equations (the paper's, "          \
   "instantaneous)"},                                                                            \
      {P "forgetting", "number", "0", "Kreisselmeier forgetting rate [1/s]"},                    \
      {P "equilibrated", "boolean", "true", "mix D M D with D = diag(M)^-1/2 (paper: false)"},   \
      {P "mu", "number", D_MU, "scale mu once started"},                                         \
      {P "start", "number", "auto",                                                              \
       "start [s after the first row]; auto: settle_time_constants / slowest pole"},             \
      {P "settle_time_constants", "number", "15", "time constants the automatic start waits"},   \
      {P "gamma", "number", D_GAMMA, "finite-time estimator gain (paper: 5)"},                   \
      {P "rho", "number", "0.9", "clip rho in (0, 1]"},                                          \
      {P "normalized", "boolean", "true", "gain normalised by the peak |Delta| (paper: false)"}, \
      {P "peak_decay", "number", "0", "forgetting rate of that peak [1/s]"}, {                   \
    P "prior", "array of numbers", "[0, 0, 0]", D_PRIOR_HELP                                     \
  }

// The filter-bank keys of the mechanical regression (betas and the holds of theta and torque).
#define DREM_MECHANICAL_FILTER_KEYS(P, D_BETAS)                                                    \
  {P "betas", "array of numbers", D_BETAS, "filter constants beta [rad/s], >= 3 distinct"},        \
      {P "theta_hold", "string", "\"first_order\"", "hold of theta: zero_order or first_order"}, { \
    P "torque_hold", "string", "\"first_order\"", "hold of the torque signal"                      \
  }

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

// The DREM back-end keys under prefix ("stage1.", "stage2." or "") into d.
inline void read_drem(ConfigReader& r, const std::string& prefix,
                      dremlib::mechanical::DremSettings<double>& d) {
  if (const auto e = r.find<std::string>(prefix + "extension")) {
    if (*e == "kreisselmeier") {
      d.extension = dremlib::mechanical::Extension::kreisselmeier;
    } else if (*e == "normal_equations") {
      d.extension = dremlib::mechanical::Extension::normal_equations;
    } else {
      r.fail(prefix + "extension",
             "expected \"kreisselmeier\" or \"normal_equations\", got \"" + *e + "\"");
    }
  }
  d.forgetting = r.get(prefix + "forgetting", d.forgetting);
  d.equilibrated = r.get(prefix + "equilibrated", d.equilibrated);
  d.mu = r.get(prefix + "mu", d.mu);
  if (r.type_of(prefix + "start") == "string") {
    const std::string s = r.require<std::string>(prefix + "start");
    if (s != "auto")
      r.fail(prefix + "start", "expected a number [s] or \"auto\", got \"" + s + "\"");
    d.start.reset();
  } else if (const auto s = r.find<double>(prefix + "start")) {
    d.start = *s;
  }
  d.settle_time_constants = r.get(prefix + "settle_time_constants", d.settle_time_constants);
  d.gamma = r.get(prefix + "gamma", d.gamma);
  d.rho = r.get(prefix + "rho", d.rho);
  d.scaling.normalized = r.get(prefix + "normalized", d.scaling.normalized);
  d.scaling.peak_decay = r.get(prefix + "peak_decay", d.scaling.peak_decay);
  read_prior(r, prefix + "prior", d.theta0);
}

// Every key of the mechanical model under prefix into c: the filter bank, then the back end.
template <int MaxBetas>
void read(ConfigReader& r, const std::string& prefix,
          dremlib::mechanical::Config<double, MaxBetas>& c) {
  read_constants(r, prefix + "betas", c.betas);
  c.theta_hold = read_hold(r, prefix + "theta_hold", c.theta_hold);
  c.torque_hold = read_hold(r, prefix + "torque_hold", c.torque_hold);
  read_drem(r, prefix, c.drem);
}

// Reports a library Config's Problems by key: prefix + key, the library's "theta0" shown as the
// config's "prior" (ConfigError; returns when there are none).
template <class Problems>
void check(ConfigReader& r, const std::string& prefix, const Problems& problems) {
  if (problems.ok()) return;
  struct Item {
    std::string key;
    const char* message;
  };
  std::vector<Item> items;
  for (const auto& p : problems) {
    std::string key = p.key;
    const std::string suffix = "theta0";
    if (key.size() >= suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) {
      key.replace(key.size() - suffix.size(), suffix.size(), "prior");
    }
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

}  // namespace dremcli::mechanical_keys

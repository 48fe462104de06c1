// The PMSM model's configuration keys, one table (key_table.hpp) read the same way by `drem
// estimate pmsm` (keys at the top level), `drem simulate pmsm` (keys under "estimator."), `drem
// compare pmsm --input` and the Python module drem.pmsm (python/src/pmsm.cpp): preset,
// motor.pole_pairs, [stage1], [stage2]. Every key maps to a field of dremlib::pmsm::Config
// (include/drem/models/pmsm/config.hpp); the library's validate() then checks the values and its
// problems are reported by key. Defined in models/pmsm.cpp.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/pmsm/config.hpp"
#include "key_table.hpp"

namespace dremcli::pmsm_keys {

using Cfg = dremlib::pmsm::Config<double>;

// The keys (relative to the prefix), their defaults those of Cfg{} (and Cfg::paper() beside).
const KeyTable<Cfg>& table();

// For --help and "did you mean".
inline std::span<const ConfigKey> keys() {
  return table().docs();
}

// The same keys under a prefix ("estimator."), with storage for the prefixed names.
inline std::vector<ConfigKey> prefixed(const std::string& prefix,
                                       std::vector<std::string>& storage) {
  return table().docs(prefix, storage);
}

// Reads the keys under prefix into a validated library configuration (ConfigError otherwise).
// default_pole_pairs > 0 makes motor.pole_pairs optional (the scenario knows its motor).
Cfg read(ConfigReader& r, const std::string& prefix, std::int64_t default_pole_pairs = 0);

}  // namespace dremcli::pmsm_keys

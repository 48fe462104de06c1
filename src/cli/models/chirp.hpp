// The keys of the chirp model ([Korotina2020], y = A sin(w0 t^n + phi)), one table
// (key_table.hpp) shared by `drem estimate chirp` (models/chirp.cpp), `drem simulate chirp`
// (scenarios/chirp.cpp, the [estimator] keys), `drem compare chirp --input` and the Python module
// drem.chirp (python/src/chirp.cpp):
//   [signal]     n (required), t0
//   [estimator]  preset ("default" or "paper", applied first), normalized, a, gamma (one number
//                or three), prior (three numbers; theta0, its deprecated name), omega_min, nodes,
//                reanchor, decorrelate, clock ("t" or "tau"), refine ("none" or "rls"), settle_w
// Each maps onto dremlib::chirp::Config (include/drem/models/chirp/config.hpp); its validate()
// problems are reported under these dotted keys. Defined in models/chirp.cpp.
#pragma once

#include <span>

#include "config.hpp"
#include "drem/models/chirp/config.hpp"
#include "key_table.hpp"

namespace dremcli::chirp_cli {

using Cfg = dremlib::chirp::Config<double>;

// Every key: signal.n and signal.t0 (read by read() below, or by the scenario), then the
// [estimator] keys; the defaults are Cfg{}'s. Python keywords: each key's last part.
const KeyTable<Cfg>& table();

// The [estimator] keys' documentation (the scenario lists its own [signal] keys).
std::span<const ConfigKey> estimator_docs();

// Reads the [estimator] keys into cfg: the preset first (keeping cfg's n and t0, the caller's
// signal.n and signal.t0), then every key given.
void read_estimator(ConfigReader& config, Cfg& cfg);

// Reports cfg.validate()'s problems under their dotted keys.
void check(const ConfigReader& config, const Cfg& cfg);

// The model's keys: signal.n (required), signal.t0 (optional: returns whether it was given),
// the [estimator] keys, then check(). As `drem estimate chirp` reads them.
bool read(ConfigReader& config, Cfg& cfg);

}  // namespace dremcli::chirp_cli

// The estimator keys of the timevarying model ([Dang2021], parameters from known generators), one
// table (key_table.hpp) shared by `drem estimate timevarying` (models/timevarying.cpp, which
// lists its [model] and [[parameter]] keys before them) and `drem simulate nomoto`
// (scenarios/nomoto.cpp):
//   [estimator]  preset ("default" or "paper"), lambdas, gamma, rho, normalized, normalization,
//                peak_decay, extension, forgetting, initial_error, prior (theta0, its
//                deprecated name)
// Each maps onto dremlib::timevarying::Settings (include/drem/models/timevarying/config.hpp),
// whose problems Config::validate() names in the scope "estimator": the same dotted keys.
// Defined in models/timevarying.cpp.
#pragma once

#include "config.hpp"
#include "drem/models/timevarying/config.hpp"
#include "key_table.hpp"

namespace dremcli::timevarying_cli {

using Settings = dremlib::timevarying::Settings<double>;

// The [estimator] keys; the defaults are Settings{}'s, with Settings::paper()'s beside.
const KeyTable<Settings>& estimator_table();

// Reads the [estimator] keys into s (the preset first, then every key given overrides it).
void read_settings(ConfigReader& config, Settings& s);

}  // namespace dremcli::timevarying_cli

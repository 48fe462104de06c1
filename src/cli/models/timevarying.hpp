// The estimator keys of the timevarying model ([Dang2021], parameters from known generators), one
// table (key_table.hpp) shared by `drem estimate timevarying` (models/timevarying.cpp, which
// lists its [model] and [[parameter]] keys before them) and `drem simulate nomoto`
// (scenarios/nomoto.cpp):
//   [estimator]  preset ("default" or "paper"), lambdas, gamma, rho, normalized, normalization,
//                peak_decay, extension, forgetting, initial_error, prior (theta0, its
//                deprecated name)
// Each maps onto dremlib::timevarying::Settings (include/drem/models/timevarying/config.hpp),
// whose problems Config::validate() names in the scope "estimator": the same dotted keys.
// Defined in models/timevarying.cpp, with the [model] and [[parameter]] keys.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/timevarying/config.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "key_table.hpp"
#include "model.hpp"

namespace dremcli::timevarying_cli {

using Settings = dremlib::timevarying::Settings<double>;

// The [estimator] keys; the defaults are Settings{}'s, with Settings::paper()'s beside.
const KeyTable<Settings>& estimator_table();

// Reads the [estimator] keys into s (the preset first, then every key given overrides it).
void read_settings(ConfigReader& config, Settings& s);

// A configuration's regressors, read from the [model], [[parameter]] and [estimator] keys exactly
// as `drem estimate timevarying` reads them (`drem compare timevarying --input` runs on them).
class Regressors {
 public:
  virtual ~Regressors() = default;
  // The estimator's configuration (a regressor of held columns only with zero-order hold).
  virtual const dremlib::timevarying::Config<double>& config() const = 0;
  // The input columns besides t: the output first, then every column the regressors name.
  virtual const std::vector<std::string>& inputs() const = 0;
  // The estimated columns: NAME, NAME_d1, ..., NAME_d(dim-1) for every parameter.
  virtual const std::vector<std::string>& estimated() const = 0;
  // The sample of one row of inputs(); the reason when a regressor is not finite.
  virtual RowError sample(double t, std::span<const double> in,
                          dremlib::timevarying::Sample<double>& s) = 0;
};

// Throws ConfigError for a bad key; does not finish the reader (the caller may read more keys).
std::unique_ptr<Regressors> read_regressors(ConfigReader& config);

}  // namespace dremcli::timevarying_cli

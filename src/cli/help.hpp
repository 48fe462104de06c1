// Text of --help and drem list: the config keys of a model or scenario, with defaults.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "config.hpp"

namespace dremcli {

// "NAME: SUMMARY" followed by one aligned line per key: key, type, default (or "required"), help.
std::string describe_keys(std::string_view name, std::string_view summary,
                          std::span<const ConfigKey> keys);

}  // namespace dremcli

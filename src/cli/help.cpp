#include "help.hpp"

#include <algorithm>

namespace dremcli {

std::string describe_keys(std::string_view name, std::string_view summary,
                          std::span<const ConfigKey> keys) {
  std::string out = std::string(name) + ": " + std::string(summary) + "\n";
  if (keys.empty()) return out + "    (no config keys)\n";
  std::size_t wk = 3, wt = 4, wd = 7;
  for (const auto& k : keys) {
    wk = std::max(wk, k.key.size());
    wt = std::max(wt, k.type.size());
    wd = std::max(wd, k.default_value.empty() ? std::size_t{8} : k.default_value.size());
  }
  const auto pad = [](std::string_view s, std::size_t w) {
    return std::string(s) + std::string(w - s.size() + 2, ' ');
  };
  out += "    " + pad("key", wk) + pad("type", wt) + pad("default", wd) + "\n";
  for (const auto& k : keys) {
    out += "    " + pad(k.key, wk) + pad(k.type, wt) +
           pad(k.default_value.empty() ? "required" : k.default_value, wd) + std::string(k.help) +
           "\n";
  }
  return out;
}

}  // namespace dremcli

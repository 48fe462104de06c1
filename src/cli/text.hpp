// Small text helpers shared by the command: numbers in shortest round-trip form, quoting.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

#include "number_format.hpp"

namespace dremcli {

// A double as drem writes it in CSV (number_format.hpp): "0.1", "0.0001", "1e-07", "nan".
inline std::string format_number(double v) {
  char buf[max_number_chars];
  return std::string(buf, format_double(buf, v));
}

// A field of input data quoted for a message, cut short when it is long.
inline std::string quote_field(std::string_view s) {
  constexpr std::size_t max = 40;
  std::string out = "'";
  if (s.size() > max) {
    out.append(s.substr(0, max));
    out += "...";
  } else {
    out.append(s);
  }
  out += "'";
  return out;
}

}  // namespace dremcli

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

// Text from an input file made safe for a message on a terminal: control characters (bytes below
// 0x20 and 0x7f, e.g. ESC starting a terminal escape sequence) are written as \xNN; other bytes,
// UTF-8 included, are kept.
inline std::string printable(std::string_view s) {
  constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

// A field of input data quoted for a message, cut short when it is long, control characters
// escaped (printable()).
inline std::string quote_field(std::string_view s) {
  constexpr std::size_t max = 40;
  std::string out = "'";
  if (s.size() > max) {
    out += printable(s.substr(0, max));
    out += "...";
  } else {
    out += printable(s);
  }
  out += "'";
  return out;
}

}  // namespace dremcli

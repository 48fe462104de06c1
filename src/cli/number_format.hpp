// Numbers as drem writes them: text that reads back as the same double, as short as
// std::to_chars makes it (the shortest round-trip form), laid out like Python's repr without its
// ".0": fixed for exponents -4 to 15 (0.0001, 100000, 123.25), scientific below (1e-05); from 1e16
// up, whichever of the two std::to_chars finds shorter (1e+16, 1763847956430294784). nan, inf and
// -inf as such.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dremcli {

// Longest text format_double() writes: "-2.2250738585072014e-308".
inline constexpr std::size_t max_number_chars = 24;

// Writes v at p (at most max_number_chars characters) and returns the end.
inline char* format_double(char* p, double v) {
  if (std::abs(v) < 1e15 && v == std::trunc(v) && !(v == 0 && std::signbit(v))) {
    return std::to_chars(p, p + max_number_chars, static_cast<std::int64_t>(v)).ptr;
  }
  // Shortest form; to_chars picks fixed when it is no longer than scientific.
  char* const end = std::to_chars(p, p + max_number_chars, v).ptr;
  char* const e = static_cast<char*>(std::memchr(p, 'e', static_cast<std::size_t>(end - p)));
  if (e == nullptr) return end;
  int exp = 0;
  for (const char* c = e + 2; c < end; ++c) exp = exp * 10 + (*c - '0');
  if (e[1] == '-') exp = -exp;
  if (exp < -4 || exp > 15) return end;

  // Scientific but short (1e-04, 1.5e+06): lay the same digits out in fixed notation.
  char* s = p;
  if (*s == '-') ++s;
  char digits[20];
  int n = 0;
  for (const char* c = s; c < e; ++c) {
    if (*c != '.') digits[n++] = *c;
  }
  char* w = s;
  if (exp < 0) {
    *w++ = '0';
    *w++ = '.';
    for (int i = -1; i > exp; --i) *w++ = '0';
    std::memcpy(w, digits, static_cast<std::size_t>(n));
    return w + n;
  }
  for (int i = 0; i <= exp; ++i) *w++ = i < n ? digits[i] : '0';
  if (n > exp + 1) {
    *w++ = '.';
    std::memcpy(w, digits + exp + 1, static_cast<std::size_t>(n - exp - 1));
    w += n - exp - 1;
  }
  return w;
}

}  // namespace dremcli

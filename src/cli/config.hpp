// Configuration of a model or scenario: a TOML table (from --config FILE.toml, then --set
// key=value overrides) read through ConfigReader, which checks types and remembers which keys
// were read, so that a key nobody read is reported as unknown instead of being silently ignored.
//
// Keys are dotted paths: "stage1.gamma" is key gamma of table [stage1]; a numeric part indexes an
// array, so "parameter.1.degree" is key degree of the second [[parameter]] table. Keys containing
// dots or quotes are not supported (TOML would allow them; drem's configs do not use them).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "errors.hpp"

namespace dremcli {

// Reads a TOML file. A syntax error is a ConfigError "FILE:LINE:COL: message"; a file that cannot
// be read is a UsageError.
toml::table load_config_file(const std::string& path);

// Applies one --set argument "a.b=value" to root. The value is read as a TOML value (number,
// boolean, array, inline table, quoted string); anything else is taken as a bare string, so
// --set model.output=y sets the string "y". Tables on the path are created as needed; a path
// through a value that is not a table, or an array index past the end, is a UsageError.
void apply_set(toml::table& root, std::string_view assignment);

// Documentation of one config key, for --help and for "did you mean" hints.
struct ConfigKey {
  std::string_view key;            // dotted path, e.g. "stage1.gamma"
  std::string_view type;           // "number", "integer", "boolean", "string", "array of numbers"
  std::string_view default_value;  // as written in TOML; empty means the key is required
  std::string_view help;           // one line
};

// Typed, tracked access to a config table. Every getter marks the key as read (whether or not it
// was present). Errors are thrown as ConfigError and name the key:
//   config key 'signal.n': expected a number, got string
//   missing required config key 'motor.pole_pairs'
// Supported T: double (an integer is accepted), std::int64_t, int, bool, std::string,
// std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>.
class ConfigReader {
 public:
  explicit ConfigReader(toml::table root);

  // The value at key, or nullopt when absent; a value of the wrong type is an error.
  template <class T>
  std::optional<T> find(std::string_view key);

  // The value at key, or fallback when absent. Mind the literal's type: get(key, 1.0) reads a
  // number, get(key, 1) an integer.
  template <class T>
  T get(std::string_view key, T fallback) {
    auto v = find<T>(key);
    return v ? std::move(*v) : std::move(fallback);
  }
  std::string get(std::string_view key, const char* fallback) {
    return get<std::string>(key, std::string(fallback));
  }

  // The value at key; absent is an error.
  template <class T>
  T require(std::string_view key) {
    auto v = find<T>(key);
    if (!v) missing(key);
    return std::move(*v);
  }

  // Whether key is present (does not mark it read).
  bool has(std::string_view key) const;
  // TOML type of the value at key: "string", "integer", "float", "boolean", "array", "table",
  // "date", "time", "date-time"; empty when absent. Does not mark it read.
  std::string_view type_of(std::string_view key) const;
  // Number of elements of the array at key (0 when absent), e.g. the [[parameter]] tables; their
  // keys are read one by one as "parameter.0.name". A non-array is an error.
  std::size_t array_size(std::string_view key);
  // Marks key and everything below it as read (for a table the model reads by itself).
  void mark_read(std::string_view key);

  // Reports a problem with a key's value: throws ConfigError "config key 'KEY': MESSAGE".
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  // Reports the problems a library Config's validate() found (a range of items with .key and
  // .message, such as dremlib::Problems, whose scope is joined as "scope.key"; keys are the
  // config's dotted paths): one ConfigError naming every key, one line each. Returns when there
  // are none.
  template <class Problems>
  void check(const Problems& problems) const {
    std::string text, first;
    std::vector<ConfigError::Problem> items;
    for (const auto& p : problems) {
      std::string key(p.key);
      if constexpr (requires { p.scope; }) {  // a library Problem: scope.key
        if (p.scope) key = std::string(p.scope) + "." + key;
      }
      if (!text.empty()) text += "\ndrem: ";
      text += describe(key, p.message);
      if (first.empty()) first = key;
      items.push_back({key, std::string(p.message)});
    }
    if constexpr (requires { problems.overflowed(); }) {
      if (problems.overflowed()) text += "\ndrem: (and more problems)";
    }
    if (!text.empty()) throw ConfigError(first, text, std::move(items));
  }
  [[noreturn]] void missing(std::string_view key) const;

  // Accepts old_key as the deprecated name of new_key: when the config has old_key and not
  // new_key, every getter of new_key reads old_key's value (errors name new_key, at old_key's
  // FILE:LINE) and warnings() gets "config key 'OLD' is deprecated: it is now 'NEW'". Both given
  // is a ConfigError naming old_key.
  void accept_old_name(std::string_view old_key, std::string_view new_key);
  // The deprecation warnings so far, one line each.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Prints them to stderr, "drem: warning: " before each.
  void print_warnings() const;

  // Keys offered as "did you mean" hints for an unknown key (besides the keys already asked for).
  void add_hints(std::span<const ConfigKey> keys);

  // Keys present in the table that no getter read, in key order.
  std::vector<std::string> unread_keys() const;
  // Throws ConfigError "unknown key 'stage1.gama' (did you mean 'stage1.gamma'?)" for the first
  // unread key (the message lists the others too).
  void finish() const;

  const toml::table& table() const { return root_; }

 private:
  const toml::node* lookup(std::string_view key) const;
  const toml::node* lookup_exact(std::string_view key) const;
  // "config key 'KEY': MESSAGE (FILE:LINE)".
  std::string describe(std::string_view key, std::string_view message) const;
  const toml::node* mark(std::string_view key);
  [[noreturn]] void wrong_type(std::string_view key, const toml::node& node,
                               std::string_view expected) const;
  std::string hint_for(const std::string& key) const;
  void collect_unread(const toml::node& node, const std::string& path,
                      std::vector<std::string>& out) const;

  toml::table root_;
  std::set<std::string, std::less<>> read_;     // keys marked read
  std::set<std::string, std::less<>> subtree_;  // keys whose whole subtree is read
  std::set<std::string, std::less<>> hints_;
  std::map<std::string, std::string, std::less<>> old_names_;  // new key -> its old name, given
  std::vector<std::string> warnings_;
};

template <>
std::optional<double> ConfigReader::find<double>(std::string_view key);
template <>
std::optional<std::int64_t> ConfigReader::find<std::int64_t>(std::string_view key);
template <>
std::optional<int> ConfigReader::find<int>(std::string_view key);
template <>
std::optional<bool> ConfigReader::find<bool>(std::string_view key);
template <>
std::optional<std::string> ConfigReader::find<std::string>(std::string_view key);
template <>
std::optional<std::vector<double>> ConfigReader::find<std::vector<double>>(std::string_view key);
template <>
std::optional<std::vector<std::int64_t>> ConfigReader::find<std::vector<std::int64_t>>(
    std::string_view key);
template <>
std::optional<std::vector<std::string>> ConfigReader::find<std::vector<std::string>>(
    std::string_view key);

// The TOML type name of a node, as used in messages ("string", "integer", "float", ...).
std::string_view type_name(const toml::node& node);

}  // namespace dremcli

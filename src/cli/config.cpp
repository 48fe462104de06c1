#include "config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>

namespace dremcli {

namespace {

std::vector<std::string_view> split_key(std::string_view key) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_bare_key(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::optional<std::size_t> as_index(std::string_view s) {
  std::size_t i = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), i);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return i;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// " (FILE:LINE)" for a node read from a file, empty otherwise (--set values).
std::string where(const toml::node* node) {
  if (node == nullptr) return {};
  const auto& src = node->source();
  if (!src.path || src.path->empty() || src.begin.line == 0) return {};
  return " (" + *src.path + ":" + std::to_string(src.begin.line) + ")";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// "an integer", "a string".
std::string with_article(std::string_view noun) {
  const bool vowel =
      !noun.empty() && std::string_view("aeiou").find(noun.front()) != std::string_view::npos;
  return (vowel ? "an " : "a ") + std::string(noun);
}

bool has_prefix_in(const std::set<std::string, std::less<>>& set, const std::string& key) {
  // Is some element equal to key, or below it ("key." + ...)?
  auto it = set.lower_bound(key);
  if (it == set.end()) return false;
  if (*it == key) return true;
  return it->size() > key.size() && it->compare(0, key.size(), key) == 0 &&
         (*it)[key.size()] == '.';
}

bool is_table_array(const toml::array& a) {
  return !a.empty() &&
         std::all_of(a.begin(), a.end(), [](const toml::node& n) { return n.is_table(); });
}

}  // namespace

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

toml::table load_config_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw UsageError("cannot read config file '" + path + "': " +
                     (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError("", path + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                              ": " + std::string(e.description()));
  }
}

void apply_set(toml::table& root, std::string_view assignment) {
  const std::string arg(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw UsageError("--set '" + arg + "': expected key=value");
  }
  const std::string_view key = trim(assignment.substr(0, eq));
  const std::string_view text = trim(assignment.substr(eq + 1));
  const auto parts = split_key(key);
  for (auto p : parts) {
    if (!is_bare_key(p)) {
      throw UsageError("--set '" + arg + "': '" + std::string(key) +
                       "' is not a key (letters, digits, '_' and '-', parts joined by '.')");
    }
  }

  // The value: a TOML value if it parses as one, else the text itself as a string.
  toml::table parsed;
  bool is_toml = false;
  try {
    parsed = toml::parse("v = " + std::string(text));
    is_toml = parsed.size() == 1 && parsed.contains("v");
  } catch (const toml::parse_error& e) {
    if (!text.empty() && (text.front() == '[' || text.front() == '{' || text.front() == '"' ||
                          text.front() == '\'')) {
      throw UsageError("--set '" + arg +
                       "': not a valid TOML value: " + std::string(e.description()));
    }
  }
  if (!is_toml) {
    parsed = toml::table{};
    parsed.insert_or_assign("v", std::string(text));
  }
  toml::node& value = *parsed.get("v");

  // Walk to the parent, creating tables.
  toml::node* node = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string part(parts[i]);
    walked += (walked.empty() ? "" : ".") + part;
    if (auto* t = node->as_table()) {
      toml::node* child = t->get(part);
      if (child == nullptr) {
        child = &t->insert_or_assign(part, toml::table{}).first->second;
      }
      node = child;
    } else if (auto* a = node->as_array()) {
      const auto idx = as_index(part);
      if (!idx || *idx >= a->size()) {
        throw UsageError("--set '" + arg + "': '" + walked + "' is not an element of the array (" +
                         std::to_string(a->size()) + " elements, numbered from 0)");
      }
      node = a->get(*idx);
    }
    if (!node->is_table() && !node->is_array()) {
      throw UsageError("--set '" + arg + "': '" + walked + "' is " +
                       with_article(type_name(*node)) + ", not a table");
    }
  }
  const std::string last(parts.back());
  if (auto* t = node->as_table()) {
    t->insert_or_assign(last, std::move(value));
  } else {
    auto* a = node->as_array();
    const auto idx = as_index(last);
    if (!idx || *idx >= a->size()) {
      throw UsageError("--set '" + arg + "': '" + std::string(key) +
                       "' is not an element of the array (" + std::to_string(a->size()) +
                       " elements, numbered from 0)");
    }
    a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(*idx), std::move(value));
  }
}

ConfigReader::ConfigReader(toml::table root) : root_(std::move(root)) {}

const toml::node* ConfigReader::lookup(std::string_view key) const {
  if (!old_names_.empty()) {
    if (const auto it = old_names_.find(key); it != old_names_.end()) {
      return lookup_exact(it->second);
    }
  }
  return lookup_exact(key);
}

void ConfigReader::accept_old_name(std::string_view old_key, std::string_view new_key) {
  const toml::node* old_node = lookup_exact(old_key);
  if (old_node == nullptr) return;
  if (lookup_exact(new_key) != nullptr) {
    const std::string message =
        "is the deprecated name of '" + std::string(new_key) + "', which is given too";
    throw ConfigError(std::string(old_key), describe(old_key, message),
                      {{std::string(old_key), message}});
  }
  old_names_.insert_or_assign(std::string(new_key), std::string(old_key));
  warnings_.push_back("config key '" + std::string(old_key) + "' is deprecated: it is now '" +
                      std::string(new_key) + "'" + where(old_node));
}

void ConfigReader::print_warnings() const {
  for (const auto& w : warnings_) std::fprintf(stderr, "drem: warning: %s\n", w.c_str());
}

const toml::node* ConfigReader::lookup_exact(std::string_view key) const {
  const toml::node* node = &root_;
  for (auto part : split_key(key)) {
    if (const auto* t = node->as_table()) {
      node = t->get(part);
    } else if (const auto* a = node->as_array()) {
      const auto idx = as_index(part);
      node = idx ? a->get(*idx) : nullptr;
    } else {
      node = nullptr;
    }
    if (node == nullptr) return nullptr;
  }
  return node;
}

const toml::node* ConfigReader::mark(std::string_view key) {
  read_.emplace(key);
  if (const auto it = old_names_.find(key); it != old_names_.end()) read_.emplace(it->second);
  return lookup(key);
}

bool ConfigReader::has(std::string_view key) const {
  return lookup(key) != nullptr;
}

std::string_view ConfigReader::type_of(std::string_view key) const {
  const auto* n = lookup(key);
  return n ? type_name(*n) : std::string_view{};
}

std::size_t ConfigReader::array_size(std::string_view key) {
  const auto* n = lookup(key);
  if (n == nullptr) {
    read_.emplace(key);
    return 0;
  }
  const auto* a = n->as_array();
  if (a == nullptr) wrong_type(key, *n, "an array");
  return a->size();
}

void ConfigReader::mark_read(std::string_view key) {
  read_.emplace(key);
  subtree_.emplace(key);
  if (const auto it = old_names_.find(key); it != old_names_.end()) {
    read_.emplace(it->second);
    subtree_.emplace(it->second);
  }
}

std::string ConfigReader::describe(std::string_view key, std::string_view message) const {
  return "config key '" + std::string(key) + "': " + std::string(message) + where(lookup(key));
}

void ConfigReader::fail(std::string_view key, std::string_view message) const {
  throw ConfigError(std::string(key), describe(key, message),
                    {{std::string(key), std::string(message)}});
}
void ConfigReader::missing(std::string_view key) const {
  throw ConfigError(std::string(key), "missing required config key '" + std::string(key) + "'",
                    {{std::string(key), "required"}});
}

void ConfigReader::wrong_type(std::string_view key, const toml::node& node,
                              std::string_view expected) const {
  std::string got(type_name(node));
  if (const auto* a = node.as_array(); a != nullptr && expected.rfind("an array of", 0) == 0) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& e = *a->get(i);
      const bool ok = expected == "an array of numbers" ? (e.is_integer() || e.is_floating_point())
                      : expected == "an array of integers" ? e.is_integer()
                      : expected == "an array of strings"  ? e.is_string()
                                                           : true;
      if (!ok) {
        got = "an array with " + with_article(type_name(e)) + " at index " + std::to_string(i);
        break;
      }
    }
  }
  const std::string message = "expected " + std::string(expected) + ", got " + got;
  throw ConfigError(std::string(key),
                    "config key '" + std::string(key) + "': " + message + where(&node),
                    {{std::string(key), message}});
}

void ConfigReader::add_hints(std::span<const ConfigKey> keys) {
  for (const auto& k : keys) hints_.emplace(k.key);
}

template <>
std::optional<double> ConfigReader::find<double>(std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n->as_floating_point()) return f->get();
  wrong_type(key, *n, "a number");
}

template <>
std::optional<std::int64_t> ConfigReader::find<std::int64_t>(std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* i = n->as_integer()) return i->get();
  wrong_type(key, *n, "an integer");
}

template <>
std::optional<int> ConfigReader::find<int>(std::string_view key) {
  const auto v = find<std::int64_t>(key);
  if (!v) return std::nullopt;
  if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) {
    fail(key, std::to_string(*v) + " is out of range");
  }
  return static_cast<int>(*v);
}

template <>
std::optional<bool> ConfigReader::find<bool>(std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  wrong_type(key, *n, "a boolean (true or false)");
}

template <>
std::optional<std::string> ConfigReader::find<std::string>(std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* s = n->as_string()) return s->get();
  wrong_type(key, *n, "a string");
}

template <>
std::optional<std::vector<double>> ConfigReader::find<std::vector<double>>(std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a == nullptr) wrong_type(key, *n, "an array of numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    if (const auto* i = e.as_integer()) {
      out.push_back(static_cast<double>(i->get()));
    } else if (const auto* f = e.as_floating_point()) {
      out.push_back(f->get());
    } else {
      wrong_type(key, *n, "an array of numbers");
    }
  }
  return out;
}

template <>
std::optional<std::vector<std::int64_t>> ConfigReader::find<std::vector<std::int64_t>>(
    std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a == nullptr) wrong_type(key, *n, "an array of integers");
  std::vector<std::int64_t> out;
  for (const auto& e : *a) {
    const auto* i = e.as_integer();
    if (i == nullptr) wrong_type(key, *n, "an array of integers");
    out.push_back(i->get());
  }
  return out;
}

template <>
std::optional<std::vector<std::string>> ConfigReader::find<std::vector<std::string>>(
    std::string_view key) {
  const auto* n = mark(key);
  if (n == nullptr) return std::nullopt;
  const auto* a = n->as_array();
  if (a == nullptr) wrong_type(key, *n, "an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    const auto* s = e.as_string();
    if (s == nullptr) wrong_type(key, *n, "an array of strings");
    out.push_back(s->get());
  }
  return out;
}

void ConfigReader::collect_unread(const toml::node& node, const std::string& path,
                                  std::vector<std::string>& out) const {
  if (!path.empty()) {
    if (read_.count(path) != 0) return;
    // Under a subtree read as a whole?
    for (std::string p = path;;) {
      if (subtree_.count(p) != 0) return;
      const auto dot = p.rfind('.');
      if (dot == std::string::npos) break;
      p.resize(dot);
    }
  }
  const auto child = [&](const std::string& part) {
    return path.empty() ? part : path + "." + part;
  };
  if (const auto* t = node.as_table(); t != nullptr && (!t->empty() || path.empty())) {
    for (const auto& [k, v] : *t) collect_unread(v, child(std::string(k.str())), out);
    return;
  }
  if (const auto* a = node.as_array(); a != nullptr && is_table_array(*a)) {
    for (std::size_t i = 0; i < a->size(); ++i)
      collect_unread(*a->get(i), child(std::to_string(i)), out);
    return;
  }
  // A leaf (or an empty table): known if some key below it was asked for.
  if (!has_prefix_in(read_, path)) out.push_back(path);
}

std::vector<std::string> ConfigReader::unread_keys() const {
  std::vector<std::string> out;
  collect_unread(root_, "", out);
  return out;
}

std::string ConfigReader::hint_for(const std::string& key) const {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  const auto consider = [&](const std::string& cand) {
    if (cand == key || lookup(cand) != nullptr) return;
    const std::size_t d = edit_distance(key, cand);
    if (d < best_d) {
      best_d = d;
      best = cand;
    }
  };
  for (const auto& k : read_) consider(k);
  for (const auto& k : hints_) consider(k);
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 4);
  if (best.empty() || best_d > limit) return {};
  return " (did you mean '" + best + "'?)";
}

void ConfigReader::finish() const {
  const auto unread = unread_keys();
  if (unread.empty()) return;
  std::string msg;
  std::vector<ConfigError::Problem> items;
  for (const auto& k : unread) {
    if (!msg.empty()) msg += "\ndrem: ";
    msg += "unknown key '" + k + "'" + hint_for(k) + where(lookup(k));
    items.push_back({k, "unknown key" + hint_for(k)});
  }
  throw ConfigError(unread.front(), msg, std::move(items));
}

}  // namespace dremcli

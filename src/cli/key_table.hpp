// A model's configuration keys as one table: for every key its dotted name, type, help, the
// name the library's validate() gives the value, the Python keyword where it is not the key's own
// (python/drem/_options.py makes "stage1.gamma" the keyword stage1_gamma), the reader that
// applies a value to the library Config, and the writer that shows a Config's value, so that the
// default --help lists is the library's own Config{} (with the presets' values beside it).
//
// The one table serves `drem estimate|simulate|compare` (reading, --help, "did you mean"), the
// Python module (python/src: it exports the rows and reads a dict through the same readers) and
// the fuzzers. A scenario's own keys are one table too (src/cli/scenarios/NAME.cpp), over a
// struct whose defaults are the simulator's (include/drem/sim). A key that was renamed is listed
// under renamed(): its old name is still accepted, with a deprecation warning naming the new one
// (ConfigReader::accept_old_name).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "config.hpp"
#include "drem/common.hpp"
#include "drem/models/mechanical/filter_constants.hpp"
#include "drem/signal/hold.hpp"
#include "text.hpp"

namespace dremcli {

// How a key's value is read into a Config and shown from one.
template <class Cfg>
struct KeyIo {
  // Applies the value at the (prefixed) key when present; ConfigError for a bad one. Null: the
  // model reads the key itself (a preset, a required key, a key that is not a Config field).
  std::function<void(ConfigReader&, const std::string& key, Cfg&)> read;
  // The value in a Config as TOML text. Null: `fixed` is the default shown.
  std::function<std::string(const Cfg&)> show;
  std::string fixed;  // the default shown when show is null; empty: the key is required
};

template <class Cfg>
struct Key {
  std::string key;    // dotted, below the table's prefix
  std::string type;   // as --help shows it: "number", "array of 3 numbers", ...
  std::string help;   // one line
  std::string field;  // validate()'s name of it: KEY or SCOPE.KEY; empty: validate() has none
  std::string alias;  // the Python keyword, when it is not the key with '.' made '_'
  KeyIo<Cfg> io;
};

// A renamed key: old_key (below the table's prefix) is accepted with a deprecation warning.
struct RenamedKey {
  std::string old_key;
  std::string new_key;
};

template <class Cfg>
class KeyTable {
 public:
  // base: the Config the defaults are shown from (the library's Config{} or the model's default
  // preset); presets: the other presets by name, whose differing values --help shows beside.
  KeyTable(std::vector<Key<Cfg>> keys, const Cfg& base,
           std::vector<std::pair<std::string, Cfg>> presets = {},
           std::vector<RenamedKey> renamed = {})
      : keys_(std::move(keys)), renamed_(std::move(renamed)) {
    defaults_.reserve(keys_.size());
    for (const auto& k : keys_) {
      if (!k.io.show) {
        defaults_.push_back(k.io.fixed);
        continue;
      }
      std::string d = k.io.show(base), others;
      for (const auto& [name, cfg] : presets) {
        const std::string v = k.io.show(cfg);
        if (v != d) others += (others.empty() ? "" : ", ") + name + ": " + v;
      }
      defaults_.push_back(others.empty() ? d : d + " (" + others + ")");
    }
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      docs_.push_back({keys_[i].key, keys_[i].type, defaults_[i], keys_[i].help});
    }
  }
  KeyTable(const KeyTable&) = delete;  // docs_ views its own strings
  KeyTable& operator=(const KeyTable&) = delete;

  const std::vector<Key<Cfg>>& keys() const { return keys_; }
  const std::vector<RenamedKey>& renamed() const { return renamed_; }
  // The default as --help shows it ("" for a required key).
  const std::string& default_text(std::size_t i) const { return defaults_[i]; }

  // For --help and "did you mean" (ModelAdapter::keys).
  std::span<const ConfigKey> docs() const { return docs_; }
  // The same under a prefix ("estimator."), with storage for the prefixed names.
  std::vector<ConfigKey> docs(const std::string& prefix, std::vector<std::string>& storage) const {
    storage.clear();
    storage.reserve(docs_.size());
    for (const auto& d : docs_) storage.push_back(prefix + std::string(d.key));
    std::vector<ConfigKey> out;
    for (std::size_t i = 0; i < docs_.size(); ++i) {
      out.push_back({storage[i], docs_[i].type, docs_[i].default_value, docs_[i].help});
    }
    return out;
  }

  // Applies every key with a reader under prefix to c, in table order; an old name of a renamed
  // key is read as the new one (with a warning).
  void read(ConfigReader& r, const std::string& prefix, Cfg& c) const {
    for (const auto& n : renamed_) r.accept_old_name(prefix + n.old_key, prefix + n.new_key);
    for (const auto& k : keys_) {
      if (k.io.read) k.io.read(r, prefix + k.key, c);
    }
  }

  // Reports a library Config's validate() problems under the keys (prefix + the key whose field
  // the problem names; a name no key has is shown as the library gives it). Returns when there
  // are none.
  void report(const ConfigReader& r, const std::string& prefix, const dremlib::Problems& p) const {
    struct Item {
      std::string key;
      const char* message;
    };
    struct Items {
      std::vector<Item> items;
      bool more = false;
      auto begin() const { return items.begin(); }
      auto end() const { return items.end(); }
      bool overflowed() const { return more; }
    } mapped;
    mapped.more = p.overflowed();
    for (const auto& q : p) {
      const std::string name = q.scope ? std::string(q.scope) + "." + q.key : std::string(q.key);
      std::string key = name;
      for (const auto& k : keys_) {
        if (k.field == name) {
          key = k.key;
          break;
        }
      }
      mapped.items.push_back({prefix + key, q.message});
    }
    r.check(mapped);
  }

 private:
  std::vector<Key<Cfg>> keys_;
  std::vector<RenamedKey> renamed_;
  std::vector<std::string> defaults_;
  std::vector<ConfigKey> docs_;
};

// Two tables' documentation as one list: a scenario's own keys, then its estimator's.
inline std::vector<ConfigKey> joined(std::span<const ConfigKey> first,
                                     std::span<const ConfigKey> then) {
  std::vector<ConfigKey> out(first.begin(), first.end());
  out.insert(out.end(), then.begin(), then.end());
  return out;
}

// The keys of a part of a Config (a member: the PMSM model's stage1.drem) as keys of the whole:
// names under prefix, fields under scope (the name validate() gives the part; empty: none).
template <class Outer, class Inner>
std::vector<Key<Outer>> nest(const std::vector<Key<Inner>>& inner, const std::string& prefix,
                             const std::string& scope, std::function<Inner&(Outer&)> part) {
  std::vector<Key<Outer>> out;
  for (const auto& k : inner) {
    Key<Outer> o;
    o.key = prefix + k.key;
    o.type = k.type;
    o.help = k.help;
    o.field = k.field.empty() || scope.empty() ? k.field : scope + "." + k.field;
    o.alias = k.alias;
    o.io.fixed = k.io.fixed;
    if (k.io.read) {
      o.io.read = [read = k.io.read, part](ConfigReader& r, const std::string& key, Outer& c) {
        read(r, key, part(c));
      };
    }
    if (k.io.show) {
      o.io.show = [show = k.io.show, part](const Outer& c) {
        Outer copy = c;
        return show(part(copy));
      };
    }
    out.push_back(std::move(o));
  }
  return out;
}

// Readers and writers of the common kinds of value; `field` picks the value out of a Config.
namespace key_io {

template <class Cfg, class T>
using Field = std::function<T&(Cfg&)>;

// A key the model reads by itself (no reader); `fixed` is the default shown ("" when required).
template <class Cfg>
KeyIo<Cfg> read_by_model(std::string fixed) {
  return {nullptr, nullptr, std::move(fixed)};
}

inline std::string show_number(double v) {
  return format_number(v);
}

// A number (an integer is accepted), an integer or a boolean.
template <class Cfg, class T>
KeyIo<Cfg> value(Field<Cfg, T> field) {
  return {[field](ConfigReader& r, const std::string& key, Cfg& c) {
            T& v = field(c);
            v = r.get<T>(key, v);
          },
          [field](const Cfg& c) {
            Cfg copy = c;
            const T v = field(copy);
            if constexpr (std::is_same_v<T, bool>) {
              return std::string(v ? "true" : "false");
            } else if constexpr (std::is_integral_v<T>) {
              return std::to_string(v);
            } else {
              return show_number(static_cast<double>(v));
            }
          },
          ""};
}

// "a" or "b" / "a", "b" or "c", quoted.
inline std::string alternatives(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("\"" + names[i] + "\"");
  }
  return s;
}

// One of a few strings, each naming a value of E; a bad one: "VERB "a" or "b", got "x"".
template <class Cfg, class E>
KeyIo<Cfg> choice(Field<Cfg, E> field, std::vector<std::pair<std::string, E>> names,
                  std::string verb = "expected") {
  return {[field, names, verb](ConfigReader& r, const std::string& key, Cfg& c) {
            const auto s = r.find<std::string>(key);
            if (!s) return;
            std::vector<std::string> all;
            for (const auto& [name, value] : names) {
              if (name == *s) {
                field(c) = value;
                return;
              }
              all.push_back(name);
            }
            r.fail(key, verb + " " + alternatives(all) + ", got \"" + *s + "\"");
          },
          [field, names](const Cfg& c) {
            Cfg copy = c;
            const E v = field(copy);
            for (const auto& [name, value] : names) {
              if (value == v) return "\"" + name + "\"";
            }
            return std::string("?");
          },
          ""};
}

// A hold: "zero_order" or "first_order".
template <class Cfg>
KeyIo<Cfg> hold(Field<Cfg, dremlib::Hold> field) {
  return choice<Cfg, dremlib::Hold>(
      std::move(field),
      {{"zero_order", dremlib::Hold::zero_order}, {"first_order", dremlib::Hold::first_order}});
}

inline std::string show_numbers(const double* v, std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + show_number(v[i]);
  return s + "]";
}

// Filter constants: an array of numbers (too many for the capacity: validate() reports it).
template <class Cfg, int Max>
KeyIo<Cfg> constants(Field<Cfg, dremlib::mechanical::FilterConstants<double, Max>> field) {
  return {[field](ConfigReader& r, const std::string& key, Cfg& c) {
            const auto v = r.find<std::vector<double>>(key);
            if (!v) return;
            auto& out = field(c);
            out.clear();
            for (double x : *v) out.push_back(x);
          },
          [field](const Cfg& c) {
            Cfg copy = c;
            const auto& f = field(copy);
            std::vector<double> v;
            for (int i = 0; i < f.size(); ++i) v.push_back(f[i]);
            return show_numbers(v.data(), v.size());
          },
          ""};
}

// An array of numbers, shown as "[a, b]".
template <class Cfg>
KeyIo<Cfg> numbers(Field<Cfg, std::vector<double>> field) {
  return {[field](ConfigReader& r, const std::string& key, Cfg& c) {
            if (const auto v = r.find<std::vector<double>>(key)) field(c) = *v;
          },
          [field](const Cfg& c) {
            Cfg copy = c;
            const std::vector<double>& v = field(copy);
            return show_numbers(v.data(), v.size());
          },
          ""};
}

// A seed: an integer >= 0 ("must be >= 0" otherwise).
template <class Cfg>
KeyIo<Cfg> seed(Field<Cfg, std::uint64_t> field) {
  return {[field](ConfigReader& r, const std::string& key, Cfg& c) {
            const auto v = r.get<std::int64_t>(key, static_cast<std::int64_t>(field(c)));
            if (v < 0) r.fail(key, "must be >= 0");
            field(c) = static_cast<std::uint64_t>(v);
          },
          [field](const Cfg& c) {
            Cfg copy = c;
            return std::to_string(field(copy));
          },
          ""};
}

// Three numbers; another count: "WRONG_COUNT N" (e.g. "expected 3 numbers, got 2").
template <class Cfg>
KeyIo<Cfg> vector3(Field<Cfg, Eigen::Vector3d> field, std::string wrong_count) {
  return {[field, wrong_count](ConfigReader& r, const std::string& key, Cfg& c) {
            const auto v = r.find<std::vector<double>>(key);
            if (!v) return;
            if (v->size() != 3) r.fail(key, wrong_count + std::to_string(v->size()));
            field(c) = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
          },
          [field](const Cfg& c) {
            Cfg copy = c;
            const Eigen::Vector3d v = field(copy);
            return show_numbers(v.data(), 3);
          },
          ""};
}

}  // namespace key_io

}  // namespace dremcli

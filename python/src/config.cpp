// Config dicts of the bindings as the drem command's TOML tables, and config errors as ValueError
// (bindings.hpp).
#include <cstdint>
#include <string>
#include <utility>

#include "bindings.hpp"

namespace drempy {

namespace {

void append_node(toml::array& arr, const py::handle& v, const std::string& key);

// A Python value as a TOML node (bool before int: bool is an int in Python).
template <class Put>
void put_value(const py::handle& v, const std::string& key, Put&& put) {
  if (py::isinstance<py::bool_>(v)) {
    put(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    put(v.cast<std::int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    put(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    put(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    put(to_table(v.cast<py::dict>(), key + "."));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array arr;
    std::size_t i = 0;
    for (const auto& item : v) append_node(arr, item, key + "." + std::to_string(i++));
    put(std::move(arr));
  } else {
    throw py::value_error("config key '" + key + "': a value of type " +
                          py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                          " is not a TOML value (number, boolean, string, list or dict)");
  }
}

void append_node(toml::array& arr, const py::handle& v, const std::string& key) {
  put_value(v, key, [&arr](auto&& x) { arr.push_back(std::forward<decltype(x)>(x)); });
}

// The table at the dotted path below t, created as needed (ValueError through a non-table).
toml::table& table_at(toml::table& t, const std::string& path, const std::string& key) {
  toml::table* node = &t;
  std::size_t start = 0;
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
    const std::string part = path.substr(start, dot - start);
    toml::node* child = node->get(part);
    if (child == nullptr) child = &node->insert_or_assign(part, toml::table{}).first->second;
    node = child->as_table();
    if (node == nullptr) {
      throw py::value_error("config key '" + key + "': '" + path.substr(0, dot) +
                            "' is not a table");
    }
  }
  return *node;
}

}  // namespace

toml::table to_table(const py::dict& d, const std::string& prefix) {
  toml::table t;
  for (const auto& item : d) {
    if (!py::isinstance<py::str>(item.first)) {
      throw py::value_error("config: keys must be strings, got " +
                            py::repr(item.first).cast<std::string>());
    }
    const auto name = item.first.cast<std::string>();
    toml::table& parent = table_at(t, name, prefix + name);
    const std::string last = name.substr(name.rfind('.') + 1);
    put_value(item.second, prefix + name, [&parent, &last](auto&& x) {
      parent.insert_or_assign(last, std::forward<decltype(x)>(x));
    });
  }
  return t;
}

void raise_config_error(const dremcli::UsageError& e, const std::string& model) {
  const auto* c = dynamic_cast<const dremcli::ConfigError*>(&e);
  if (c == nullptr || c->problems().empty()) throw py::value_error(e.what());
  std::string msg = "invalid " + model + " configuration: ";
  bool first = true;
  for (const auto& p : c->problems()) {
    msg += (first ? "" : "; ") + p.key + ": " + p.message;
    first = false;
  }
  throw py::value_error(msg);
}

void warn(const dremcli::ConfigReader& r) {
  for (const auto& w : r.warnings()) {
    if (PyErr_WarnEx(PyExc_DeprecationWarning, w.c_str(), 1) != 0) throw py::error_already_set();
  }
}

}  // namespace drempy

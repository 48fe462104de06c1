// Helpers shared by the model bindings of the `_drem` extension (python/src/*.cpp).
//
// The Python layer (python/drem/*.py) turns keyword arguments and TOML files into a dict of the
// drem command's dotted config keys, by the key table each binding exports (`keys`: the rows of
// the command's table, src/cli/key_table.hpp); the bindings read that dict through the command's
// own readers (ConfigReader and the model's table), so the library Config and its validate()
// problems are the command's, reported as one ValueError. Batch runs hold no GIL while they loop.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

#include "config.hpp"
#include "drem/common.hpp"
#include "errors.hpp"
#include "key_table.hpp"

namespace drempy {

namespace py = pybind11;

/// A contiguous 1-D float64 array (converted if needed).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A config dict as a TOML table: nested as in the file, or flat with dotted keys
/// ({"stage1.gamma": 300.0}); prefix names the keys in messages.
toml::table to_table(const py::dict& d, const std::string& prefix = "");

/// Raises ValueError for a config error of the command's reader: "invalid MODEL configuration:
/// KEY: MESSAGE; ..." (a UsageError that names no key: its message).
[[noreturn]] void raise_config_error(const dremcli::UsageError& e, const std::string& model);

/// The reader's deprecation warnings as Python DeprecationWarnings.
void warn(const dremcli::ConfigReader& r);

/// A key table for Python: `keys`, one tuple (key, type, default, help, alias) per row (alias: the
/// keyword when it is not the key with '.' made '_'; empty otherwise), and `renamed`, one tuple
/// (old key, new key) per renamed key.
template <class Cfg>
void export_keys(py::module_& m, const dremcli::KeyTable<Cfg>& table) {
  py::list rows;
  for (std::size_t i = 0; i < table.keys().size(); ++i) {
    const auto& k = table.keys()[i];
    rows.append(py::make_tuple(k.key, k.type, table.default_text(i), k.help, k.alias));
  }
  m.attr("keys") = py::tuple(rows);
  py::list renamed;
  for (const auto& r : table.renamed()) renamed.append(py::make_tuple(r.old_key, r.new_key));
  m.attr("renamed") = py::tuple(renamed);
}

/// A number as Python's repr() writes it.
inline std::string repr(double v) {
  return py::repr(py::float_(v)).cast<std::string>();
}

/// Rows 0, every, 2 every, ... of n rows.
inline std::size_t decimated(std::size_t n, std::size_t every) {
  return n == 0 ? 0 : (n - 1) / every + 1;
}

void bind_chirp(py::module_& m);
void bind_pmsm(py::module_& m);
void bind_timevarying(py::module_& m);

}  // namespace drempy

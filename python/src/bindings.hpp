// Helpers shared by the model bindings of the `_drem` extension (python/src/*.cpp).
//
// The Python layer (python/drem/*.py) turns keyword arguments and TOML files into a dict whose
// keys are the C++ Config's field names; the bindings read that dict, run Config::validate()
// once, and report its problems as one ValueError. Batch runs hold no GIL while they loop.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

#include "drem/common.hpp"

namespace drempy {

namespace py = pybind11;

/// A contiguous 1-D float64 array (converted if needed).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Raises ValueError listing every problem of a Config::validate() ("what: key: message; ...").
inline void raise_problems(const dremlib::Problems& problems, const std::string& what) {
  if (problems.ok()) return;
  std::string msg = "invalid " + what + " configuration: ";
  bool first = true;
  for (const auto& p : problems) {
    if (!first) msg += "; ";
    msg += std::string(p.key) + ": " + p.message;
    first = false;
  }
  throw py::value_error(msg);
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

// drem.chirp's C++ side: dremlib::chirp::Estimator<double> (include/drem/models/chirp/), reached
// the way `drem estimate chirp` reaches it (src/cli/models/chirp.cpp): the same reader and
// Config, the same output columns, the same rule that without t0 the first sample's t is t0.
//
//   _drem.chirp.keys, .renamed         the command's key table (bindings.hpp: export_keys)
//   _drem.chirp.Estimator(cfg: dict)   cfg keys: the CLI's dotted keys (signal.n, signal.t0,
//                                      estimator.*), values already typed by drem.chirp
//     .update(t, y) -> tuple           one sample; the columns below
//     .run(t, y, every) -> dict        whole arrays in C++, GIL released; rows 0, every, ...
//                                      (A, omega0, phi recovered at those rows only)
//     .reset()
//   _drem.chirp.columns                t, A, omega0, phi, theta1, theta2, theta3, delta,
//                                      settled, w, anchor, refined, A_sd, omega0_sd, phi_sd,
//                                      noise_sd (the CLI's output, after t)
//
// A rejected sample (t or y not finite, t before t0, t not increasing, t <= 0 as the first t
// when there is no t0) raises ValueError and leaves the state as it was; run() names the row.
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "models/chirp.hpp"
#include "models/columns.hpp"

namespace drempy {

namespace {

namespace chirp = dremlib::chirp;
using Est = chirp::Estimator<double>;

namespace columns = dremcli::columns;
constexpr std::size_t ncols = 1 + columns::chirp.size();  // t, then the drem command's columns
constexpr std::size_t settled_col = 1 + columns::chirp_settled;
constexpr std::size_t refined_col = 1 + columns::chirp_refined;
constexpr bool is_flag(std::size_t j) {
  return j == settled_col || j == refined_col;
}
const char* name(std::size_t j) {
  return j == 0 ? "t" : columns::chirp[j - 1];
}

class Stream {
 public:
  explicit Stream(const py::dict& d) {
    try {
      dremcli::ConfigReader reader(to_table(d));
      t0_given_ = dremcli::chirp_cli::read(reader, cfg_);  // validated with t0 = 1 if not given
      reader.finish();
      warn(reader);
    } catch (const dremcli::UsageError& e) {
      raise_config_error(e, "chirp");
    }
    reset();
  }

  void reset() {
    est_.reset();
    if (t0_given_) est_.emplace(cfg_);
  }

  py::tuple update(double t, double y) {
    std::array<double, ncols> row{};
    if (const char* why = step(t, y, row)) throw py::value_error(reason(why, t, y));
    py::tuple out(ncols);
    for (std::size_t j = 0; j < row.size(); ++j) {
      out[j] = is_flag(j) ? py::object(py::bool_(row[j] != 0)) : py::object(py::float_(row[j]));
    }
    return out;
  }

  py::dict run(const Array& t, const Array& y, std::size_t every) {
    if (t.ndim() != 1 || y.ndim() != 1 || t.shape(0) != y.shape(0)) {
      throw py::value_error("t and y must be 1-D arrays of the same length");
    }
    if (every < 1) throw py::value_error("every must be >= 1");
    const auto n = static_cast<std::size_t>(t.shape(0));
    const std::size_t rows = decimated(n, every);
    std::vector<Array> out;
    std::array<double*, ncols> ptr{};
    for (std::size_t j = 0; j < ncols; ++j) {
      out.emplace_back(static_cast<py::ssize_t>(rows));
      ptr[j] = out.back().mutable_data();
    }
    const double* tp = t.data();
    const double* yp = y.data();
    const char* why = nullptr;
    std::size_t bad = 0;
    {
      py::gil_scoped_release release;
      std::array<double, ncols> row{};
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i) {
        why = step(tp[i], yp[i], row, i % every == 0);
        if (why) {
          bad = i;
          break;
        }
        if (i % every == 0) {
          for (std::size_t j = 0; j < row.size(); ++j) ptr[j][k] = row[j];
          ++k;
        }
      }
    }
    if (why) {
      throw py::value_error("row " + std::to_string(bad) + ": " + reason(why, tp[bad], yp[bad]));
    }
    py::dict d;
    for (std::size_t j = 0; j < ncols; ++j) {
      if (!is_flag(j)) {
        d[name(j)] = out[j];
        continue;
      }
      py::array_t<bool> flag(static_cast<py::ssize_t>(rows));
      auto f = flag.mutable_unchecked<1>();
      for (std::size_t k = 0; k < rows; ++k) f(static_cast<py::ssize_t>(k)) = ptr[j][k] != 0;
      d[name(j)] = flag;
    }
    return d;
  }

  double t0() const { return est_ ? est_->config().t0 : cfg_.t0; }
  bool started() const { return est_ && est_->estimate().samples > 0; }

 private:
  // One sample, into row when `want`; nullptr when taken, else why not (state unchanged). A
  // sample not wanted only advances the state (update_state(): A, omega0, phi are recovered at
  // the next wanted one, bit for bit update()'s). No GIL needed.
  const char* step(double t, double y, std::array<double, ncols>& row, bool want = true) {
    if (!est_) {  // t0 = the first sample's t, as in the CLI
      if (!std::isfinite(t) || !std::isfinite(y))
        return dremlib::to_string(dremlib::SampleStatus::rejected_non_finite);
      if (!(t > 0)) return "first t not > 0";
      chirp::Config<double> c = cfg_;
      c.t0 = t;
      est_.emplace(c);
    }
    const auto status = est_->update_state({t, y});
    if (!dremlib::taken(status)) return dremlib::to_string(status);
    if (!want) return nullptr;
    const auto& e = est_->recovered();
    row[0] = static_cast<double>(e.t);
    columns::chirp_row(e, std::span(row).subspan<1>());
    return nullptr;
  }

  std::string reason(const char* why, double t, double y) const {
    const std::string w(why);
    if (w == "first t not > 0") {
      return "t = " + repr(t) +
             " must be > 0 for the phase omega0 t^n (or set t0 and start the data there)";
    }
    if (w == dremlib::to_string(dremlib::SampleStatus::rejected_before_t0)) {
      return "t = " + repr(t) + " is before t0 = " + repr(t0());
    }
    if (w == dremlib::to_string(dremlib::SampleStatus::rejected_time)) {
      return "t = " + repr(t) + " is not greater than the previous t = " + repr(est_->estimate().t);
    }
    if (w == dremlib::to_string(dremlib::SampleStatus::rejected_non_finite)) {
      return "t or y is not finite (t = " + repr(t) + ", y = " + repr(y) + ")";
    }
    return w;
  }

  chirp::Config<double> cfg_;
  bool t0_given_ = false;
  std::optional<Est> est_;
};

}  // namespace

void bind_chirp(py::module_& m) {
  export_keys(m, dremcli::chirp_cli::table());
  py::list cols;
  for (std::size_t j = 0; j < ncols; ++j) cols.append(name(j));
  m.attr("columns") = py::tuple(cols);
  py::class_<Stream>(m, "Estimator", "dremlib::chirp::Estimator<double> (see drem.chirp)")
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def("update", &Stream::update, py::arg("t"), py::arg("y"),
           "One sample; returns the output columns as a tuple. ValueError if rejected.")
      .def("run", &Stream::run, py::arg("t"), py::arg("y"), py::arg("every") = 1,
           "Whole arrays, in C++ without the GIL; returns a dict of the output columns.")
      .def("reset", &Stream::reset)
      .def_property_readonly("t0", &Stream::t0)
      .def_property_readonly("started", &Stream::started);
}

}  // namespace drempy

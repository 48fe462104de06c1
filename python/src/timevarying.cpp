// drem.timevarying's C++ side: the model of `drem estimate timevarying`, built by the CLI's own
// adapter (src/cli/models/timevarying.cpp, compiled into this extension with the CLI's
// ConfigReader, src/cli/config.cpp). So the config keys, their checks and messages, the regressor
// expressions (muparser, constants pi and deg), the holds and the output columns are the CLI's,
// and the numbers are the CLI's bit for bit.
//
//   _drem.timevarying.Estimator(config)   config: a TOML file path (read as the CLI reads it,
//                                         errors name FILE:LINE) or a nested dict (the TOML's
//                                         tables; [[parameter]] a list of dicts)
//     .inputs -> tuple                    the signals it needs: the output, then every column
//                                         the regressors name (t itself is not one)
//     .columns -> tuple                   t, NAME, NAME_d1, ..., w, delta, converged, refined,
//                                         NAME_sd, ..., noise_sd
//     .update(t, signals: dict) -> tuple  one sample; ValueError if rejected (state unchanged)
//     .run(t, signals: dict of arrays, every) -> dict   whole arrays, GIL released
//     .reset()
//
// A config error raises ValueError with the CLI's message ("config key 'parameter.0.regressor':
// ..."); an unknown key the CLI's "unknown key 'estimator.gama' (did you mean ...)".
//
//   _drem.timevarying.keys, .renamed      the command's [estimator] key table (bindings.hpp)
#include <pybind11/stl.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "config.hpp"
#include "errors.hpp"
#include "model.hpp"
#include "models/timevarying.hpp"
#include "text.hpp"

namespace dremcli {
const ModelAdapter& timevarying_model();  // src/cli/models/timevarying.cpp
}  // namespace dremcli

namespace drempy {

namespace {

namespace cli = dremcli;

class Stream {
 public:
  explicit Stream(const py::object& config) {
    try {
      toml::table root;
      if (py::isinstance<py::str>(config)) {
        root = cli::load_config_file(config.cast<std::string>());
      } else if (py::isinstance<py::dict>(config)) {
        root = to_table(config.cast<py::dict>(), "");
      } else {
        throw py::type_error("config must be a TOML file path or a dict");
      }
      root_ = root;  // a copy, for reset() (a copy drops the nodes' FILE:LINE, the original not)
      build(std::move(root), true);
    } catch (const cli::UsageError& e) {  // ConfigError too: the CLI's message, naming the key
      throw py::value_error(e.what());
    }
    inputs_ = model_->inputs();
    outputs_ = model_->outputs();
    in_.assign(inputs_.size(), 0.0);
    out_.assign(outputs_.size(), 0.0);
  }

  py::tuple inputs() const { return py::tuple(py::cast(inputs_)); }
  py::tuple columns() const {
    std::vector<std::string> c{"t"};
    c.insert(c.end(), outputs_.begin(), outputs_.end());
    return py::tuple(py::cast(c));
  }

  void reset() {
    build(toml::table(root_), false);
    started_ = false;
  }

  py::tuple update(double t, const py::dict& signals) {
    std::vector<double> in(inputs_.size());
    gather(signals, [&](std::size_t j, const py::handle& v) { in[j] = v.cast<double>(); });
    std::string why;
    if (!step(t, in.data(), why)) throw py::value_error(why);
    py::tuple row(outputs_.size() + 1);
    row[0] = py::float_(t);
    for (std::size_t j = 0; j < outputs_.size(); ++j) {
      row[j + 1] =
          is_flag(j) ? py::object(py::bool_(out_[j] != 0)) : py::object(py::float_(out_[j]));
    }
    return row;
  }

  py::dict run(const Array& t, const py::dict& signals, std::size_t every) {
    if (t.ndim() != 1) throw py::value_error("t must be a 1-D array");
    if (every < 1) throw py::value_error("every must be >= 1");
    const auto n = static_cast<std::size_t>(t.shape(0));
    std::vector<Array> arrays(inputs_.size());
    gather(signals, [&](std::size_t j, const py::handle& v) {
      arrays[j] = v.cast<Array>();
      if (arrays[j].ndim() != 1 || static_cast<std::size_t>(arrays[j].shape(0)) != n) {
        throw py::value_error(inputs_[j] + ": must be a 1-D array of " + std::to_string(n) +
                              " samples like t");
      }
    });
    std::vector<const double*> src(inputs_.size());
    for (std::size_t j = 0; j < src.size(); ++j) src[j] = arrays[j].data();
    const std::size_t rows = decimated(n, every);
    const std::size_t ncol = outputs_.size() + 1;
    std::vector<Array> out;
    std::vector<double*> dst;
    for (std::size_t j = 0; j < ncol; ++j) {
      out.emplace_back(static_cast<py::ssize_t>(rows));
      dst.push_back(out.back().mutable_data());
    }
    const double* tp = t.data();
    std::string why;
    std::size_t bad = n;
    {
      py::gil_scoped_release release;
      std::vector<double> in(inputs_.size());
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < in.size(); ++j) in[j] = src[j][i];
        if (!step(tp[i], in.data(), why)) {
          bad = i;
          break;
        }
        if (i % every == 0) {
          dst[0][k] = tp[i];
          for (std::size_t j = 0; j < outputs_.size(); ++j) dst[j + 1][k] = out_[j];
          ++k;
        }
      }
    }
    if (bad < n) throw py::value_error("row " + std::to_string(bad) + ": " + why);
    py::dict d;
    d["t"] = out[0];
    for (std::size_t j = 0; j < outputs_.size(); ++j) {
      if (!is_flag(j)) {
        d[py::str(outputs_[j])] = out[j + 1];
        continue;
      }
      py::array_t<bool> flag(static_cast<py::ssize_t>(rows));
      auto c = flag.mutable_unchecked<1>();
      for (std::size_t k = 0; k < rows; ++k) c(static_cast<py::ssize_t>(k)) = dst[j + 1][k] != 0;
      d[py::str(outputs_[j])] = flag;
    }
    return d;
  }

  // The 0/1 columns, bool in Python (docs/outputs.md's flags).
  bool is_flag(std::size_t j) const {
    return outputs_[j] == "converged" || outputs_[j] == "refined";
  }

 private:
  // The model from a config; the deprecation warnings of its keys as Python warnings if asked.
  void build(toml::table root, bool warn_deprecated) {
    cli::ConfigReader reader(std::move(root));
    const auto& adapter = cli::timevarying_model();
    reader.add_hints(adapter.keys);
    model_ = adapter.make(reader);
    reader.finish();
    if (warn_deprecated) warn(reader);
  }

  // signals (name -> value) in the order of inputs_; ValueError for a missing or unknown name.
  template <class Take>
  void gather(const py::dict& signals, Take&& take) const {
    std::vector<bool> seen(inputs_.size(), false);
    for (const auto& item : signals) {
      const auto name = py::str(item.first).cast<std::string>();
      std::size_t j = 0;
      while (j < inputs_.size() && inputs_[j] != name) ++j;
      if (j == inputs_.size()) {
        throw py::value_error("unknown signal '" + name + "' (this model's signals: " + joined() +
                              ")");
      }
      take(j, item.second);
      seen[j] = true;
    }
    for (std::size_t j = 0; j < inputs_.size(); ++j) {
      if (!seen[j]) {
        throw py::value_error("missing signal '" + inputs_[j] +
                              "' (this model's signals: " + joined() + ")");
      }
    }
  }

  std::string joined() const {
    std::string s;
    for (const auto& c : inputs_) s += (s.empty() ? "" : ", ") + c;
    return s;
  }

  // One sample, as the CLI's framework takes a row: t and every value finite, t after the
  // previous sample's, then the model. False (and why) when rejected; the state is unchanged.
  // Needs no GIL.
  bool step(double t, const double* in, std::string& why) {
    bool finite = std::isfinite(t);
    for (std::size_t j = 0; j < inputs_.size(); ++j) finite = finite && std::isfinite(in[j]);
    if (!finite) {
      why = "t";
      for (const auto& c : inputs_) why += " or " + c;
      why += " is not finite (t = " + cli_number(t);
      for (std::size_t j = 0; j < inputs_.size(); ++j) {
        why += ", " + inputs_[j] + " = " + cli_number(in[j]);
      }
      why += ")";
      return false;
    }
    if (started_ && !(t > prev_t_)) {
      why = "t = " + cli_number(t) + " is not greater than the previous t = " + cli_number(prev_t_);
      return false;
    }
    for (std::size_t j = 0; j < inputs_.size(); ++j) in_[j] = in[j];
    if (const auto e = model_->update(t, in_, out_)) {
      why = *e;
      return false;
    }
    prev_t_ = t;
    started_ = true;
    return true;
  }

  // A number as the drem command writes it (shortest round-trip form); needs no GIL.
  static std::string cli_number(double v) { return cli::format_number(v); }

  toml::table root_;
  std::unique_ptr<cli::Model> model_;
  std::vector<std::string> inputs_, outputs_;
  std::vector<double> in_, out_;
  double prev_t_ = 0;
  bool started_ = false;
};

}  // namespace

void bind_timevarying(py::module_& m) {
  export_keys(m, cli::timevarying_cli::estimator_table());
  py::class_<Stream>(
      m, "Estimator",
      "dremlib::timevarying through the drem command's adapter (see drem.timevarying)")
      .def(py::init<const py::object&>(), py::arg("config"))
      .def_property_readonly("inputs", &Stream::inputs)
      .def_property_readonly("columns", &Stream::columns)
      .def("update", &Stream::update, py::arg("t"), py::arg("signals"),
           "One sample; returns the output columns as a tuple. ValueError if rejected.")
      .def("run", &Stream::run, py::arg("t"), py::arg("signals"), py::arg("every") = 1,
           "Whole arrays, in C++ without the GIL; returns a dict of the output columns.")
      .def("reset", &Stream::reset);
}

}  // namespace drempy

// drem.pmsm's C++ side: dremlib::pmsm::Estimator<double> (include/drem/models/pmsm/), configured
// as `drem estimate pmsm` configures it (src/cli/models/pmsm.hpp): the preset first, then each
// key given overrides it; the same output columns.
//
//   _drem.pmsm.Estimator(cfg: dict)    cfg keys: the CLI's dotted keys (preset, motor.pole_pairs,
//                                      stage1.*, stage2.*), values already typed by drem.pmsm
//     .update(t, theta, i_alpha, i_beta, u_alpha, u_beta) -> tuple
//     .run(t, theta, i[2, N], u[2, N], every) -> dict   in C++, GIL released
//     .reset()
//   _drem.pmsm.columns   t, R, L, lambda_m, j, f, tau_L, stage1_w, stage2_w, stage1_converged,
//                        stage2_converged
#include <pybind11/stl.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "models/columns.hpp"

namespace drempy {

namespace {

namespace pmsm = dremlib::pmsm;
namespace mech = dremlib::mechanical;
using Est = pmsm::Estimator<double>;
using Cfg = pmsm::Config<double>;
namespace columns = dremcli::columns;
constexpr std::size_t ncols = 1 + columns::pmsm.size();  // t, then the drem command's columns
constexpr std::size_t first_flag = 1 + columns::pmsm_first_flag;
const char* name(std::size_t j) {
  return j == 0 ? "t" : columns::pmsm[j - 1];
}

dremlib::Hold hold(const py::handle& v, const std::string& key) {
  const auto s = v.cast<std::string>();
  if (s == "zero_order") return dremlib::Hold::zero_order;
  if (s == "first_order") return dremlib::Hold::first_order;
  throw py::value_error(key + ": expected \"zero_order\" or \"first_order\", got \"" + s + "\"");
}

template <int Max>
void constants(const py::handle& v, mech::FilterConstants<double, Max>& out) {
  out.clear();
  for (double x : v.cast<std::vector<double>>()) out.push_back(x);  // too many: validate()
}

Eigen::Vector3d prior(const py::handle& v, const std::string& key) {
  const auto p = v.cast<std::vector<double>>();
  if (p.size() != 3) {
    throw py::value_error(key + ": expected 3 numbers, got " + std::to_string(p.size()));
  }
  return {p[0], p[1], p[2]};
}

// One [stageN] key of DremSettings; false if `name` is not one.
bool drem_key(const std::string& name, const std::string& key, const py::handle& v,
              mech::DremSettings<double>& d) {
  if (name == "extension") {
    const auto e = v.cast<std::string>();
    if (e == "kreisselmeier") {
      d.extension = mech::Extension::kreisselmeier;
    } else if (e == "normal_equations") {
      d.extension = mech::Extension::normal_equations;
    } else {
      throw py::value_error(key + ": expected \"kreisselmeier\" or \"normal_equations\", got \"" +
                            e + "\"");
    }
  } else if (name == "forgetting") {
    d.forgetting = v.cast<double>();
  } else if (name == "equilibrated") {
    d.equilibrated = v.cast<bool>();
  } else if (name == "mu") {
    d.mu = v.cast<double>();
  } else if (name == "start") {
    if (py::isinstance<py::str>(v)) {
      if (v.cast<std::string>() != "auto") {
        throw py::value_error(key + ": expected a number [s] or \"auto\", got \"" +
                              v.cast<std::string>() + "\"");
      }
      d.start.reset();
    } else {
      d.start = v.cast<double>();
    }
  } else if (name == "settle_time_constants") {
    d.settle_time_constants = v.cast<double>();
  } else if (name == "gamma") {
    d.gamma = v.cast<double>();
  } else if (name == "rho") {
    d.rho = v.cast<double>();
  } else if (name == "normalized") {
    d.scaling.normalized = v.cast<bool>();
  } else if (name == "peak_decay") {
    d.scaling.peak_decay = v.cast<double>();
  } else if (name == "prior") {
    d.theta0 = prior(v, key);
  } else {
    return false;
  }
  return true;
}

Cfg make_config(const py::dict& d) {
  std::string preset = "default";
  if (d.contains("preset")) preset = d["preset"].cast<std::string>();
  if (preset != "default" && preset != "paper") {
    throw py::value_error("preset: expected \"default\" or \"paper\", got \"" + preset + "\"");
  }
  if (!d.contains("motor.pole_pairs")) throw py::value_error("motor.pole_pairs: required");
  const auto pp = d["motor.pole_pairs"].cast<long long>();
  if (pp < 1 || pp > 1000) {
    throw py::value_error(
        "motor.pole_pairs: the number of pole pairs must be a positive integer, got " +
        std::to_string(pp));
  }
  Cfg c = preset == "paper" ? Cfg::paper(int(pp)) : Cfg{};
  c.pole_pairs = int(pp);
  for (const auto& item : d) {
    const auto key = item.first.cast<std::string>();
    const py::handle v = item.second;
    if (key == "preset" || key == "motor.pole_pairs") continue;
    const auto dot = key.find('.');
    const std::string stage = key.substr(0, dot);
    const std::string name = dot == std::string::npos ? "" : key.substr(dot + 1);
    bool known = false;
    if (stage == "stage1") {
      known = true;
      if (name == "alphas") {
        constants(v, c.stage1.alphas);
      } else if (name == "post_filter") {
        c.stage1.post_filter = v.cast<double>();
      } else if (name == "voltage_hold") {
        c.stage1.voltage_hold = hold(v, key);
      } else if (name == "current_hold") {
        c.stage1.current_hold = hold(v, key);
      } else if (name == "angle_hold") {
        c.stage1.angle_hold = hold(v, key);
      } else {
        known = drem_key(name, key, v, c.stage1.drem);
      }
    } else if (stage == "stage2") {
      known = true;
      if (name == "betas") {
        constants(v, c.stage2.betas);
      } else if (name == "theta_hold") {
        c.stage2.theta_hold = hold(v, key);
      } else if (name == "torque_hold") {
        c.stage2.torque_hold = hold(v, key);
      } else if (name == "torque") {
        const auto t = v.cast<std::string>();
        if (t == "per_unit_flux") {
          c.stage2_torque = pmsm::Stage2Torque::per_unit_flux;
        } else if (t == "estimated_flux") {
          c.stage2_torque = pmsm::Stage2Torque::estimated_flux;
        } else {
          throw py::value_error(key + ": expected \"per_unit_flux\" or \"estimated_flux\", got \"" +
                                t + "\"");
        }
      } else {
        known = drem_key(name, key, v, c.stage2.drem);
      }
    }
    if (!known) throw py::value_error("unknown pmsm option '" + key + "'");
  }
  const dremlib::Problems problems = c.validate();
  if (!problems.ok()) {
    std::string msg = "invalid pmsm configuration: ";
    bool first = true;
    for (const auto& p : problems) {
      std::string key = p.key;
      if (key == "stage1.theta0") key = "stage1.prior";
      if (key == "stage2.theta0") key = "stage2.prior";
      msg += (first ? "" : "; ") + key + ": " + p.message;
      first = false;
    }
    throw py::value_error(msg);
  }
  return c;
}

class Stream {
 public:
  explicit Stream(const py::dict& d) : cfg_(make_config(d)) { reset(); }

  void reset() { est_ = std::make_unique<Est>(cfg_); }

  py::tuple update(double t, double theta, double ia, double ib, double ua, double ub) {
    std::array<double, ncols> row{};
    if (const char* why = step({t, theta, ia, ib, ua, ub}, row)) throw py::value_error(why);
    py::tuple out(ncols);
    for (std::size_t j = 0; j < ncols; ++j) {
      out[j] =
          j >= first_flag ? py::object(py::bool_(row[j] != 0)) : py::object(py::float_(row[j]));
    }
    return out;
  }

  py::dict run(const Array& t, const Array& theta, const Array& i, const Array& u,
               std::size_t every) {
    const py::ssize_t n = t.ndim() == 1 ? t.shape(0) : -1;
    if (n < 0 || theta.ndim() != 1 || theta.shape(0) != n || i.ndim() != 2 || i.shape(0) != 2 ||
        i.shape(1) != n || u.ndim() != 2 || u.shape(0) != 2 || u.shape(1) != n) {
      throw py::value_error("t, theta must have shape (N,) and i, u shape (2, N)");
    }
    if (every < 1) throw py::value_error("every must be >= 1");
    const std::size_t rows = decimated(std::size_t(n), every);
    std::vector<Array> out;
    std::array<double*, ncols> ptr{};
    for (std::size_t j = 0; j < ncols; ++j) {
      out.emplace_back(static_cast<py::ssize_t>(rows));
      ptr[j] = out.back().mutable_data();
    }
    const double* tp = t.data();
    const double* th = theta.data();
    const double* ip = i.data();
    const double* up = u.data();
    const char* why = nullptr;
    std::size_t bad = 0;
    {
      py::gil_scoped_release release;
      std::array<double, ncols> row{};
      std::size_t k = 0;
      for (std::size_t r = 0; r < std::size_t(n); ++r) {
        why = step({tp[r], th[r], ip[r], ip[n + r], up[r], up[n + r]}, row);
        if (why) {
          bad = r;
          break;
        }
        if (r % every == 0) {
          for (std::size_t j = 0; j < ncols; ++j) ptr[j][k] = row[j];
          ++k;
        }
      }
    }
    if (why) {
      throw py::value_error("row " + std::to_string(bad) + ": " + why + " (t = " + repr(tp[bad]) +
                            ")");
    }
    py::dict d;
    for (std::size_t j = 0; j < ncols; ++j) {
      if (j >= first_flag) {
        d[name(j)] = py::array(out[j]).attr("astype")("bool");
      } else {
        d[name(j)] = out[j];
      }
    }
    return d;
  }

 private:
  const char* step(const pmsm::Sample<double>& s, std::array<double, ncols>& row) {
    const auto& e = est_->update(s);
    if (e.status != pmsm::SampleStatus::accepted && e.status != pmsm::SampleStatus::first) {
      return mech::to_string(e.status);
    }
    row[0] = e.t;
    columns::pmsm_row(e, std::span(row).subspan<1>());
    return nullptr;
  }

  Cfg cfg_;
  std::unique_ptr<Est> est_;
};

}  // namespace

void bind_pmsm(py::module_& m) {
  py::list cols;
  for (std::size_t j = 0; j < ncols; ++j) cols.append(name(j));
  m.attr("columns") = py::tuple(cols);
  py::class_<Stream>(m, "Estimator", "dremlib::pmsm::Estimator<double> (see drem.pmsm)")
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def("update", &Stream::update, py::arg("t"), py::arg("theta"), py::arg("i_alpha"),
           py::arg("i_beta"), py::arg("u_alpha"), py::arg("u_beta"))
      .def("run", &Stream::run, py::arg("t"), py::arg("theta"), py::arg("i"), py::arg("u"),
           py::arg("every") = 1)
      .def("reset", &Stream::reset);
}

}  // namespace drempy

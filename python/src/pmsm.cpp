// drem.pmsm's C++ side: dremlib::pmsm::Estimator<double> (include/drem/models/pmsm/), configured
// by the reader of `drem estimate pmsm` (src/cli/models/pmsm.hpp, in the command's library): the
// preset first, then each key given overrides it; the same output columns.
//
//   _drem.pmsm.keys, .renamed          the command's key table (bindings.hpp: export_keys)
//   _drem.pmsm.Estimator(cfg: dict)    cfg keys: the CLI's dotted keys (preset, motor.pole_pairs,
//                                      stage1.*, stage2.*), values already typed by drem.pmsm
//     .update(t, theta, i_alpha, i_beta, u_alpha, u_beta) -> tuple
//     .run(t, theta, i[2, N], u[2, N], every) -> dict   in C++, GIL released
//     .reset()
//   _drem.pmsm.columns   t, R, L, lambda_m, j, f, tau_L, stage1_w, stage2_w, stage1_converged,
//                        stage2_converged (the viscous stage 2; Estimator.columns: its own, with
//                        f_c and NAME_identified for stage2.friction coulomb / asymmetric, Ld,
//                        Lq and every NAME_identified for motor.salient)
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "models/columns.hpp"
#include "models/pmsm.hpp"

namespace drempy {

namespace {

namespace pmsm = dremlib::pmsm;
using Est = pmsm::Estimator<double>;
using Cfg = pmsm::Config<double>;
namespace columns = dremcli::columns;

class Stream : public RowStream<Est, &columns::pmsm_row<Est>> {
 public:
  explicit Stream(const py::dict& d)
      : Stream(read_config(
            d, "pmsm", [](dremcli::ConfigReader& r) { return dremcli::pmsm_keys::read(r, ""); })) {}

  py::tuple update(double t, double theta, double ia, double ib, double ua, double ub) {
    return update_one({t, theta, ia, ib, ua, ub});
  }

  py::dict run(const Array& t, const Array& theta, const Array& i, const Array& u,
               std::size_t every) {
    const py::ssize_t n = t.ndim() == 1 ? t.shape(0) : -1;
    if (n < 0 || theta.ndim() != 1 || theta.shape(0) != n || i.ndim() != 2 || i.shape(0) != 2 ||
        i.shape(1) != n || u.ndim() != 2 || u.shape(0) != 2 || u.shape(1) != n) {
      throw py::value_error("t, theta must have shape (N,) and i, u shape (2, N)");
    }
    const double* tp = t.data();
    const double* th = theta.data();
    const double* ip = i.data();
    const double* up = u.data();
    return run_all(tp, std::size_t(n), every, [&](std::size_t r) {
      return Sample{tp[r], th[r], ip[r], ip[n + r], up[r], up[n + r]};
    });
  }

 private:
  explicit Stream(const Cfg& c)
      : RowStream(c, columns::pmsm_columns(c.stage2.friction, c.salient, c.R_ref > 0)) {}
};

}  // namespace

void bind_pmsm(py::module_& m) {
  export_keys(m, dremcli::pmsm_keys::table());
  m.attr("columns") = OutputColumns(columns::pmsm_columns(Cfg{}.stage2.friction)).names();
  py::class_<Stream>(m, "Estimator", "dremlib::pmsm::Estimator<double> (see drem.pmsm)")
      .def(py::init<const py::dict&>(), py::arg("config"))
      .def("update", &Stream::update, py::arg("t"), py::arg("theta"), py::arg("i_alpha"),
           py::arg("i_beta"), py::arg("u_alpha"), py::arg("u_beta"))
      .def("run", &Stream::run, py::arg("t"), py::arg("theta"), py::arg("i"), py::arg("u"),
           py::arg("every") = 1)
      .def("reset", &Stream::reset)
      .def_property_readonly("columns", &Stream::columns);
}

}  // namespace drempy

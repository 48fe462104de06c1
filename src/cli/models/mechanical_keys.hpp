// The mechanical model's configuration keys ([Pyrkin2023]'s stage 2: j, f, tau_L from an angle
// and a torque), one table (key_table.hpp) read the same way by `drem estimate mechanical` (keys
// at the top level, models/mechanical.cpp) and by the PMSM model's stage 2 (keys under "stage2.",
// models/pmsm.hpp). Every key maps to a field of dremlib::mechanical::Config
// (include/drem/models/mechanical/config.hpp); the library's validate() then checks the values and
// its problems are reported by key.
#pragma once

#include <string>
#include <vector>

#include "config.hpp"
#include "drem/models/mechanical/config.hpp"
#include "key_table.hpp"

namespace dremcli::mechanical_keys {

using Drem = dremlib::mechanical::DremSettings<double>;
using Mech = dremlib::mechanical::Config<double>;
using dremlib::mechanical::Friction;

// The DREM back end shared by both PMSM stages and the mechanical model (keys as DremSettings'
// validate() names them); prior_help says what the three numbers are.
inline std::vector<Key<Drem>> drem_keys(const std::string& prior_help) {
  namespace io = key_io;
  using dremlib::mechanical::Extension;
  KeyIo<Drem> start{
      [](ConfigReader& r, const std::string& key, Drem& d) {
        if (r.type_of(key) == "string") {
          const std::string s = r.require<std::string>(key);
          if (s != "auto") r.fail(key, "expected a number [s] or \"auto\", got \"" + s + "\"");
          d.start.reset();
        } else if (const auto s = r.find<double>(key)) {
          d.start = *s;
        }
      },
      [](const Drem& d) { return d.start ? io::show_number(*d.start) : std::string("auto"); }, ""};
  return {
      {"extension", "string",
       "kreisselmeier (accumulated, least-squares-like) or normal_equations (the paper's, "
       "instantaneous)",
       "extension", "",
       io::choice<Drem, Extension>([](Drem& d) -> Extension& { return d.extension; },
                                   {{"kreisselmeier", Extension::kreisselmeier},
                                    {"normal_equations", Extension::normal_equations}})},
      {"refine", "string",
       "rls (once converged, the least squares of the kreisselmeier extension) or none (the "
       "finite-time estimate throughout)",
       "refine", "",
       io::choice<Drem, dremlib::Refine>(
           [](Drem& d) -> dremlib::Refine& { return d.refine; },
           {{"rls", dremlib::Refine::rls}, {"none", dremlib::Refine::none}})},
      {"forgetting", "number", "Kreisselmeier forgetting rate [1/s]", "forgetting", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.forgetting; })},
      {"equilibrated", "boolean", "mix D M D with D = diag(M)^-1/2", "", "",
       io::value<Drem, bool>([](Drem& d) -> bool& { return d.equilibrated; })},
      {"mu", "number", "scale mu once started", "mu", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.mu; })},
      {"start", "number or \"auto\"",
       "start [s after the first row]; auto: settle_time_constants / slowest pole", "start", "",
       start},
      {"settle_time_constants", "number", "time constants the automatic start waits",
       "settle_time_constants", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.settle_time_constants; })},
      {"gamma", "number", "finite-time estimator gain", "gamma", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.gamma; })},
      {"rho", "number", "clip rho in (0, 1]", "rho", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.rho; })},
      {"normalized", "boolean", "gain normalised by the peak |Delta|", "", "",
       io::value<Drem, bool>([](Drem& d) -> bool& { return d.scaling.normalized; })},
      {"peak_decay", "number", "forgetting rate of that peak [1/s]", "peak_decay", "",
       io::value<Drem, double>([](Drem& d) -> double& { return d.scaling.peak_decay; })},
      {"prior", "array of 3 numbers", prior_help, "prior", "",
       io::vector3<Drem>([](Drem& d) -> Eigen::Vector3d& { return d.prior; },
                         "expected 3 numbers, got ")},
  };
}

// Every key of the mechanical model's Config: the filter bank (betas and the holds of theta and
// torque), then the back end.
inline std::vector<Key<Mech>> keys() {
  namespace io = key_io;
  std::vector<Key<Mech>> k = {
      {"betas", "array of numbers", "filter constants beta [rad/s], >= 3 distinct", "betas", "",
       io::constants<Mech, 4>([](Mech & c) -> auto& { return c.betas; })},
      {"theta_hold", "string", "hold of theta: zero_order or first_order", "theta_hold", "",
       io::hold<Mech>([](Mech& c) -> dremlib::Hold& { return c.theta_hold; })},
      {"torque_hold", "string", "hold of the torque signal", "torque_hold", "",
       io::hold<Mech>([](Mech& c) -> dremlib::Hold& { return c.torque_hold; })},
      {"friction", "string",
       "viscous (f theta'), coulomb (+ f_c sign(theta')) or asymmetric (f_pos, f_neg by the "
       "direction, + f_c sign(theta'))",
       "friction", "",
       io::choice<Mech, Friction>([](Mech& c) -> Friction& { return c.friction; },
                                  {{"viscous", Friction::viscous},
                                   {"coulomb", Friction::coulomb},
                                   {"asymmetric", Friction::asymmetric}})},
      {"theta_wrapped", "boolean",
       "the angle may wrap at 2 pi (false: a linear position, every step taken as it is)", "", "",
       io::value<Mech, bool>([](Mech& c) -> bool& { return c.theta_wrapped; })},
      {"direction_hysteresis", "number",
       "coulomb, asymmetric: the angle must come back by more than this to reverse [angle "
       "units]; 0: the smallest step seen (one encoder count)",
       "direction_hysteresis", "",
       io::value<Mech, double>([](Mech& c) -> double& { return c.direction_hysteresis; })},
      {"reversal_guard", "number",
       "coulomb, asymmetric: zero weight after each reversal and standstill, in time constants "
       "of the slowest beta",
       "reversal_guard", "",
       io::value<Mech, double>([](Mech& c) -> double& { return c.reversal_guard; })},
  };
  for (auto& d : nest<Mech, Drem>(drem_keys("prior (j, f, tau_L)"), "", "",
                                  [](Mech& c) -> Drem& { return c.drem; })) {
    k.push_back(std::move(d));
  }
  return k;
}

}  // namespace dremcli::mechanical_keys

// drem/models/mechanical/config.hpp: configuration of the mechanical model
// ([Pyrkin2023]'s stage 2).
//
// The model ([Pyrkin2023] eq. 1, second line, with T the torque signal):
//     j theta'' = -f theta' + T - tau_L
// is filtered by 1/(p+beta)^2 for each beta (eqs. 12-13) into the regression
//     1/(p+beta)^2[T] = j p^2/(p+beta)^2[theta] + f p/(p+beta)^2[theta] + tau_L 1/(p+beta)^2[1].
// Units: those of the signals (theta in rad, T in N m give j in kg m^2, f in N m s, tau_L in N m;
// a torque signal in other units scales all three alike).
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/estimator/drem_stage.hpp"
#include "drem/signal/filter_constants.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib::mechanical {

// The core's names the configuration is written in, under the model's name too
// (mechanical::DremSettings, ...), as the drem command and the Python module spell them.
using dremlib::DremSettings;
using dremlib::Extension;
using dremlib::FilterConstants;

template <Real S, int MaxBetas = 4>
struct Config {
  /// beta_1..beta_k [rad/s]: k >= 3 distinct constants (the paper: 50, 75, 100).
  FilterConstants<S, MaxBetas> betas{S(50), S(75), S(100)};
  /// The angle and torque are smooth: first-order hold (held piecewise constant instead, j is
  /// off by 6 % at 100 kHz in [Ref-Pyrkin2023] and by 7.4 % here, docs/pmsm.md).
  Hold theta_hold = Hold::first_order;
  Hold torque_hold = Hold::first_order;
  /// Start, scaling, extension and the finite-time estimator; prior (j, f, tau_L).
  DremSettings<S> drem;

  /// [Pyrkin2023]'s stage-2 settings: betas 50, 75, 100, mu_2 = 0 before 0.4 s and 5000 after,
  /// instantaneous normal equations, gamma_2 = 5, rho = 0.9, unnormalised gain, prior 0.
  static Config paper() {
    Config c;
    c.drem.mu = S(5000);
    c.drem.start = S(0.4);
    c.drem.extension = Extension::normal_equations;
    c.drem.gamma = S(5);
    c.drem.rho = S(0.9);
    c.drem.scaling = {false, S(0)};
    c.drem.equilibrated = false;
    return c;
  }

  /// The standalone model's defaults (`drem estimate mechanical`), for measured signals sampled at
  /// about 1 kHz with a quantised encoder: betas 20, 40, 80, the rest as the defaults. Slower
  /// filters pass less of the encoder's quantisation noise into p^2/(p+beta)^2[theta] (with 50,
  /// 75, 100 one HSM150 run ends with j 28 % low; docs/real-data.md) and start later (15 / 20 s).
  static Config measured() {
    Config c;
    c.betas = {S(20), S(40), S(80)};
    return c;
  }

  /// Problems named by field: "betas", "theta_hold", "torque_hold", and the back end's as
  /// DremSettings::validate() names them ("gamma", "prior", ...; the PMSM model reports them in the
  /// scope of its member stage2).
  Problems validate() const {
    Problems p = betas.validate("betas", 3);
    p.check(theta_hold != Hold::zero_order && theta_hold != Hold::first_order, "theta_hold",
            "unknown hold");
    p.check(torque_hold != Hold::zero_order && torque_hold != Hold::first_order, "torque_hold",
            "unknown hold");
    p.append(drem.validate());
    return p;
  }
};

}  // namespace dremlib::mechanical

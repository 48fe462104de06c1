// drem/models/mechanical/config.hpp: configuration of the mechanical model
// ([Pyrkin2023]'s stage 2).
//
// The model ([Pyrkin2023] eq. 1, second line, with T the torque signal):
//     j theta'' = -f theta' + T - tau_L
// is filtered by 1/(p+beta)^2 for each beta (eqs. 12-13) into the regression
//     1/(p+beta)^2[T] = j p^2/(p+beta)^2[theta] + f p/(p+beta)^2[theta] + tau_L 1/(p+beta)^2[1].
// Units: those of the signals (theta in rad, T in N m give j in kg m^2, f in N m s, tau_L in N m;
// a torque signal in other units scales all three alike; a linear axis with the position in m and
// a force in N gives a mass in kg, f in N s/m and forces f_c, tau_L in N).
//
// Friction models (`friction`), sigma = sign(theta'):
//     viscous:     j theta'' = T - f theta'                          - tau_L   eta = (j, f, tau_L)
//     coulomb:     j theta'' = T - f theta'          - f_c sigma     - tau_L   (j, f, f_c, tau_L)
//     asymmetric:  j theta'' = T - f_+- theta'       - f_c sigma     - tau_L   (j, f_pos, f_neg,
//                  f_+- = f_pos while theta' > 0, f_neg while theta' < 0              f_c, tau_L)
// each filtered by 1/(p+beta)^2 like the viscous model; sigma enters through 1/(p+beta)^2[sigma]
// and f_+- theta' through p/(p+beta)^2 of the positive and the negative part of the motion.
// Direction-dependent Coulomb friction is not separable from tau_L: away from zero speed only
// f_c+ + tau_L and f_c- - tau_L are seen, so one f_c is estimated and tau_L carries the
// asymmetry (docs/mechanical.md).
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

/// The friction model.
enum class Friction {
  viscous,     ///< f theta' (the [Pyrkin2023] model)
  coulomb,     ///< f theta' + f_c sign(theta')
  asymmetric,  ///< f_pos or f_neg (by the direction) times theta', + f_c sign(theta')
};

/// Unknowns of each friction model, in the regression's (and the output columns') order.
constexpr int parameter_count(Friction f) {
  return f == Friction::viscous ? 3 : f == Friction::coulomb ? 4 : 5;
}

template <Real S, int MaxBetas = 4>
struct Config {
  /// beta_1..beta_k [rad/s]: k >= 3 distinct constants (the paper: 50, 75, 100).
  FilterConstants<S, MaxBetas> betas{S(50), S(75), S(100)};
  /// The angle and torque are smooth: first-order hold (held piecewise constant instead, j is
  /// off by 6 % at 100 kHz in [Ref-Pyrkin2023] and by 7.4 % here, docs/pmsm.md).
  Hold theta_hold = Hold::first_order;
  Hold torque_hold = Hold::first_order;
  /// Start, scaling, extension and the finite-time estimator; prior (j, f, tau_L) (f is the
  /// prior of f_pos and f_neg too, and f_c's prior is 0); error bars on (FrictionEstimator::
  /// error_bars).
  DremSettings<S> drem = with_error_bars();
  Friction friction = Friction::viscous;
  /// The angle may arrive wrapped to [0, 2 pi) (an encoder): a step beyond pi is taken as a wrap.
  /// false for a linear axis (a position that never wraps): every step is taken as it is.
  bool theta_wrapped = true;
  /// Direction of motion (coulomb, asymmetric): it changes once the angle has come back by more
  /// than this from its extreme [angle units, >= 0]; 0: by more than the smallest non-zero step
  /// seen so far (one count of a quantised encoder). A noisy analogue angle needs a few times its
  /// noise.
  S direction_hysteresis = S(0);
  /// After each detected reversal, and after the axis stood still, the samples get zero weight for
  /// this many time constants 1/beta of the slowest filter (>= 0): near a reversal the direction is
  /// uncertain and real friction is not a sign function (docs/mechanical.md).
  S reversal_guard = S(3);

  /// [Pyrkin2023]'s stage-2 settings: betas 50, 75, 100, mu_2 = 0 before 0.4 s and 5000 after,
  /// instantaneous normal equations, gamma_2 = 5, rho = 0.9, unnormalised gain, prior 0.
  static Config paper() {
    Config c;
    c.drem.mu = S(5000);
    c.drem.start = S(0.4);
    c.drem.extension = Extension::normal_equations;
    c.drem.refine = Refine::none;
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

  static DremSettings<S> with_error_bars() {
    DremSettings<S> d;
    d.error_bars = true;
    return d;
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
    p.check(friction != Friction::viscous && friction != Friction::coulomb &&
                friction != Friction::asymmetric,
            "friction", "unknown friction model");
    p.check(!(std::isfinite(direction_hysteresis) && direction_hysteresis >= S(0)),
            "direction_hysteresis", "must be finite and >= 0");
    p.check(!(std::isfinite(reversal_guard) && reversal_guard >= S(0)), "reversal_guard",
            "must be finite and >= 0");
    return p;
  }
};

}  // namespace dremlib::mechanical

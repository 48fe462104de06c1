// drem/models/pmsm/config.hpp: configuration of the PMSM estimator ([Pyrkin2023]).
//
// Only the pole-pair count is required. The defaults are chosen to work on a motor nobody tuned
// for (from 0.05 Ohm / 20 uH to 10 Ohm / 50 mH): each stage starts once its filters have settled
// and its gain is normalised by the running peak of |Delta| (docs/pmsm.md), so no mu or switch time
// has to fit the motor; the regression is accumulated (Kreisselmeier) so that noise is averaged
// and mixed equilibrated (estimator/drem_stage.hpp), which keeps float as good as double.
// Config::paper() is the paper's own settings (mu_1 = 2000 from 0.2 s, mu_2 = 5000 from 0.4 s,
// instantaneous normal equations, unnormalised gains 5, rho 0.9).
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/estimator/drem_stage.hpp"
#include "drem/models/mechanical/config.hpp"
#include "drem/signal/filter_constants.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib::pmsm {

// The core's names the configuration is written in, under the model's name too.
using dremlib::DremSettings;
using dremlib::Extension;
using dremlib::FilterConstants;

/// The torque signal stage 2 is given.
enum class Stage2Torque {
  /// T / lambda_m = n_p i^T J C(theta) (no estimate in it): stage 2 estimates (j, f, tau_L) /
  /// lambda_m and multiplies by stage 1's lambda_m-hat. Same regression, divided by the constant
  /// lambda_m; exact as soon as both stages are, with no torque-filter transient to wait out after
  /// stage 1 converges, so both stages run side by side.
  per_unit_flux,
  /// The paper's eq. 13: T-hat = n_p i^T J lambda-hat, lambda-hat = L-hat i + lambda_m-hat
  /// C(theta),
  /// filtered as it comes (stage 1's estimates at each instant).
  estimated_flux,
};

/// Stage 1 (R, L, lambda_m), [Pyrkin2023] eqs. 4-11.
template <Real S, int MaxAlphas = 4>
struct Stage1Config {
  /// alpha_1..alpha_k [rad/s], k >= 2 distinct (the paper: 50, 100).
  FilterConstants<S, MaxAlphas> alphas{S(50), S(100)};
  /// Rate a of the extra filter a/(p+a) on every entry of mu Phi_1 and mu Psi_1 (the paper: 50);
  /// 0 switches it off.
  S post_filter = S(50);
  /// The inverter's voltage is piecewise constant; currents and angle are continuous: first-order
  /// hold, error O(h^2). Held piecewise constant the current lags half a step and biases L in
  /// proportion to h (docs/pmsm.md).
  Hold voltage_hold = Hold::zero_order;
  Hold current_hold = Hold::first_order;
  Hold angle_hold = Hold::first_order;  ///< the hold of C(theta)
  /// Start, scaling, extension, estimator; prior (R, L, lambda_m).
  DremSettings<S> drem;
  /// Follow R and lambda_m that drift slowly (a winding warming up): the accumulated regression
  /// forgets at drem.forgetting, or, left at 0, at a fifth of the slowest pole of the bank
  /// (10 /s for the default 50 rad/s: a window five filter time constants long), and stage 2 is
  /// given the torque with stage 1's current lambda_m-hat, so its parameters stay constant
  /// (docs/pmsm.md measures the error against the drift's size, speed and shape).
  bool track_drift = false;

  /// The Kreisselmeier forgetting rate stage 1 runs with [1/s].
  S forgetting_rate() const {
    if (!track_drift || drem.forgetting > S(0)) return drem.forgetting;
    S slowest = alphas.smallest();
    if (post_filter > S(0) && post_filter < slowest) slowest = post_filter;
    return slowest / S(5);
  }

  /// Problems named by field ("alphas", "post_filter", ...; the back end's as DremSettings names
  /// them: "gamma", "prior", ...).
  Problems validate() const {
    Problems p = alphas.validate("alphas", 2);
    p.check(!(std::isfinite(post_filter) && post_filter >= S(0)), "post_filter",
            "must be finite and >= 0 [rad/s] (0: no post-filter)");
    const auto hold_ok = [](Hold h) { return h == Hold::zero_order || h == Hold::first_order; };
    p.check(!hold_ok(voltage_hold), "voltage_hold", "unknown hold");
    p.check(!hold_ok(current_hold), "current_hold", "unknown hold");
    p.check(!hold_ok(angle_hold), "angle_hold", "unknown hold");
    p.append(drem.validate());
    p.check(track_drift && drem.extension != Extension::kreisselmeier, "track_drift",
            "needs the accumulated extension (extension = \"kreisselmeier\"), which forgets");
    return p;
  }
};

/// The Clarke transform of the log's alpha-beta quantities, which sets the torque's factor:
/// power-invariant (T = n_p i^T J lambda, the paper's model and drem's simulator), or
/// amplitude-invariant for a three-phase motor (T = 3/2 n_p i^T J lambda). Stage 2's j, f, tau_L
/// are in SI for the log's convention; stage 1's R, L are the same in both, lambda_m is the log's.
enum class Clarke { power, amplitude };

/// The torque's factor for a Clarke convention: 1 or 3/2.
template <Real S>
constexpr S torque_factor(Clarke c) {
  return c == Clarke::amplitude ? S(1.5) : S(1);
}

/// Corrections for a log whose voltages are the controller's commands rather than the voltages
/// the inverter applied (most drives), each off by default (docs/pmsm.md):
///   delay_periods d: the voltage over [t_k, t_{k+1}) is the command logged at t_{k-d} (0 before);
///   dead_time, vdc: each phase's voltage is off by -sign(i_x) vdc dead_time / T_pwm, x = a, b, c
///                   of the amplitude-invariant Clarke transform, i_x from the logged currents,
///                   T_pwm the sample spacing (the step before; the first sample is not corrected).
template <Real S>
struct Compensation {
  static constexpr int max_delay = 8;
  S dead_time = S(0);     ///< [s]
  S vdc = S(0);           ///< [V]
  int delay_periods = 0;  ///< 0..max_delay

  bool dead_time_on() const { return dead_time > S(0) && vdc > S(0); }
  bool on() const { return dead_time_on() || delay_periods > 0; }

  /// Problems named by field: "dead_time", "vdc", "delay_periods".
  Problems validate() const {
    Problems p;
    p.check(!(std::isfinite(dead_time) && dead_time >= S(0)), "dead_time",
            "must be finite and >= 0 [s]");
    p.check(!(std::isfinite(vdc) && vdc >= S(0)), "vdc", "must be finite and >= 0 [V]");
    p.check(delay_periods < 0 || delay_periods > max_delay, "delay_periods",
            "must be an integer from 0 to 8");
    p.check((dead_time > S(0)) != (vdc > S(0)) && std::isfinite(dead_time) && std::isfinite(vdc),
            "dead_time", "the dead-time compensation needs both dead_time and vdc");
    return p;
  }
};

template <Real S, int MaxAlphas = 4, int MaxBetas = 4>
struct Config {
  /// n_p, the number of pole pairs: required (0 means not given).
  int pole_pairs = 0;
  /// A salient motor (L_d != L_q): stage 1 estimates (R, L_d, L_q, lambda_m) and stage 2's torque
  /// carries the reluctance term (stage1.hpp). The prior stays (R, L, lambda_m), L for both axes.
  bool salient = false;
  /// The log's alpha-beta convention: the torque's factor (above).
  Clarke clarke = Clarke::power;
  /// The winding's resistance R_ref [Ohm] at the temperature T_ref [deg C]: given (> 0), the
  /// estimator reports the winding temperature T_ref + (R-hat / R_ref - 1) / alpha_cu, copper's
  /// alpha_cu = 3.93e-3 /K. 0: none.
  S R_ref = S(0);
  S T_ref = S(20);
  static constexpr double alpha_copper = 3.93e-3;
  Stage1Config<S, MaxAlphas> stage1;
  /// Stage 2 (j, f, tau_L), [Pyrkin2023] eqs. 12-14: the mechanical model; prior in physical units.
  mechanical::Config<S, MaxBetas> stage2;
  Stage2Torque stage2_torque = Stage2Torque::per_unit_flux;
  /// The inverter's delay and dead time, for logged commands (off by default).
  Compensation<S> compensation;

  /// [Pyrkin2023]'s settings (its motor has 5 pole pairs).
  static Config paper(int pole_pairs = 5) {
    Config c;
    c.pole_pairs = pole_pairs;
    c.stage1.alphas = {S(50), S(100)};
    c.stage1.post_filter = S(50);
    c.stage1.drem.mu = S(2000);
    c.stage1.drem.start = S(0.2);
    c.stage1.drem.extension = Extension::normal_equations;
    c.stage1.drem.refine = Refine::none;
    c.stage1.drem.gamma = S(5);
    c.stage1.drem.rho = S(0.9);
    c.stage1.drem.scaling = {false, S(0)};
    c.stage1.drem.equilibrated = false;
    c.stage2 = mechanical::Config<S, MaxBetas>::paper();
    c.stage2_torque = Stage2Torque::estimated_flux;
    return c;
  }

  /// Problems are named by field: pole_pairs, stage2_torque, and each stage's own names in the
  /// scope of its member (scope "stage1", key "alphas"; scope "stage2", key "prior").
  Problems validate() const {
    Problems p;
    p.check(pole_pairs < 1, "pole_pairs", "required: the number of pole pairs, a positive integer");
    p.append(stage1.validate(), "stage1");
    p.append(stage2.validate(), "stage2");
    p.append(compensation.validate(), "compensation");
    p.check(clarke != Clarke::power && clarke != Clarke::amplitude, "clarke", "unknown transform");
    p.check(!(std::isfinite(R_ref) && R_ref >= S(0)), "R_ref", "must be finite and >= 0 [Ohm]");
    p.check(!std::isfinite(T_ref), "T_ref", "must be finite [deg C]");
    p.check(stage2_torque != Stage2Torque::per_unit_flux &&
                stage2_torque != Stage2Torque::estimated_flux,
            "stage2_torque", "unknown torque signal");
    p.check(stage2_torque == Stage2Torque::per_unit_flux && !stage2.drem.prior.isZero() &&
                !(stage1.drem.prior(2) > S(0)),
            "prior",
            "a nonzero stage-2 prior with the per-unit-flux torque needs a positive "
            "stage-1 lambda_m prior",
            "stage2");
    return p;
  }
};

}  // namespace dremlib::pmsm

// Digital field-oriented control (FOC) of a surface PMSM: a PI speed loop and PI dq current loops,
// executed once per control period h = 1 / f_c.
//
// [Pyrkin2023], simulation section: "vector control" with speed PI
// (kp = 0.0528, ki = 23.6871) producing i_q*, i_d* = 0.5 sin(50 t) (high-frequency injection so
// that stage 1 of the estimator is excited, paper's discussion of condition (11)), current PIs
// (kp = 0.1601, ki = 35.5) on both axes, speed reference 15 rad/s, no decoupling.
//
// At control instant t_k, from the measured mechanical angle theta_k, currents i_k (alpha-beta)
// and speed w_k:
//
//     theta_e = n_p theta_k                                       electrical angle [rad]
//     (i_d, i_q) = Park(i_k, theta_e)
//     i_q* = PI_w(w*(t_k) - w_k),          limited to |i_q*| <= current_limit
//     i_d* = i_d_ref(t_k)
//     v_d = PI_d(i_d* - i_d) - n_p w_k L^ i_q          (feed-forward only if decoupling is on)
//     v_q = PI_q(i_q* - i_q) + n_p w_k (L^ i_d + lam_m^)
//     (u_d, u_q) = (v_d, v_q) scaled so that |u_dq| <= voltage_limit   (vector limit)
//     u_k = inverse Park(u_d, u_q, theta_e)                       held by the inverter until
//     t_{k+1}
//
// Each PI is the backward-Euler discretisation of kp + ki / s:
//     I_k = I_{k-1} + ki h e_k,   y_k = kp e_k + I_k.
// Anti-windup when a limit is active: kClamping (conditional integration: the integrator of an
// axis is frozen at a step where the limit is active and its error pushes further into the limit),
// kBackCalculation (I_k += k_t h (y_sat - y_unsat), tracking gain k_t, default ki / kp), or kNone.
// With no limits (the default, as in the paper) the three coincide.
//
// L^, lam_m^ are the controller's nominal motor parameters (decoupling only); n_p is always used.
// Units: rad, rad/s, A, V, s. Not real-time code: the references are std::function.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "drem/assert.hpp"
#include "drem/sim/clarke_park.hpp"
#include "drem/sim/pmsm_plant.hpp"

namespace dremlib::sim {

/// Gains of a parallel PI, kp + ki / s.
struct PiGains {
  double kp = 0.0;  ///< proportional gain
  double ki = 0.0;  ///< integral gain [1/s times the unit of kp]
};

enum class AntiWindup {
  kNone,             ///< integrate regardless of saturation
  kClamping,         ///< conditional integration
  kBackCalculation,  ///< feed the saturation excess back into the integrator
};

struct FocConfig {
  /// The paper's references: a constant speed of 15 rad/s and the injection
  /// i_d* = 0.5 sin(50 t) [A].
  static constexpr double paper_speed_reference = 15.0;
  static constexpr double paper_injection_amplitude = 0.5;
  static constexpr double paper_injection_frequency = 50.0;  ///< [rad/s]

  PiGains speed{0.0528, 23.6871};  ///< speed loop: rad/s error -> A (i_q*)
  PiGains current{0.1601, 35.5};   ///< d and q current loops: A error -> V
  /// Speed reference w*(t) [rad/s] (mechanical).
  std::function<double(double)> speed_reference = [](double) { return paper_speed_reference; };
  /// d-axis current reference i_d*(t) [A]; the paper injects 0.5 sin(50 t).
  std::function<double(double)> d_current_reference = [](double t) {
    return paper_injection_amplitude * std::sin(paper_injection_frequency * t);
  };
  bool decoupling = false;  ///< add the dq cross-coupling and back-EMF feed-forward
  double voltage_limit = std::numeric_limits<double>::infinity();  ///< on |u_dq| [V]
  double current_limit = std::numeric_limits<double>::infinity();  ///< on |i_q*| [A]
  AntiWindup anti_windup = AntiWindup::kClamping;
  double tracking_gain = 0.0;  ///< back-calculation gain k_t [1/s]; 0 means ki / kp

  /// The paper's controller (identical to the defaults).
  static FocConfig paper() { return FocConfig{}; }

  /// Problems with the settings, one line each, naming the field ("speed gains ..."); empty when
  /// usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    const auto gains = [&problems](const PiGains& g, const char* name) {
      if (!(std::isfinite(g.kp) && g.kp >= 0.0 && std::isfinite(g.ki) && g.ki >= 0.0)) {
        problems.push_back(std::string(name) + " gains must be finite and >= 0");
      }
      if (g.kp == 0.0 && g.ki == 0.0) {
        problems.push_back(std::string(name) + " gains are both zero");
      }
    };
    gains(speed, "speed");
    gains(current, "current");
    if (!speed_reference) problems.push_back("speed_reference is empty");
    if (!d_current_reference) problems.push_back("d_current_reference is empty");
    if (!(voltage_limit > 0.0)) problems.push_back("voltage_limit must be > 0 (inf: none)");
    if (!(current_limit > 0.0)) problems.push_back("current_limit must be > 0 (inf: none)");
    if (!(std::isfinite(tracking_gain) && tracking_gain >= 0.0)) {
      problems.push_back("tracking_gain must be finite and >= 0");
    }
    if (anti_windup == AntiWindup::kBackCalculation && tracking_gain == 0.0 &&
        (speed.kp == 0.0 || current.kp == 0.0)) {
      problems.push_back("tracking_gain = 0 means ki / kp, which needs kp > 0");
    }
    return problems;
  }
};

/// What the controller reads at a control instant.
struct FocMeasurement {
  double t = 0.0;      ///< [s]
  double theta = 0.0;  ///< mechanical angle [rad] (wrapped or not: only n_p theta mod 2 pi matters)
  double omega = 0.0;  ///< mechanical speed [rad/s]
  double i_alpha = 0.0;  ///< [A]
  double i_beta = 0.0;   ///< [A]
};

/// What the controller computes at a control instant.
struct FocOutput {
  double u_alpha = 0.0;  ///< voltage command, held until the next instant [V]
  double u_beta = 0.0;
  double u_d = 0.0;  ///< limited dq voltage [V]
  double u_q = 0.0;
  double i_d = 0.0;  ///< measured dq current [A]
  double i_q = 0.0;
  double i_d_ref = 0.0;    ///< [A]
  double i_q_ref = 0.0;    ///< after the current limit [A]
  double omega_ref = 0.0;  ///< [rad/s]
  double theta_e = 0.0;    ///< electrical angle used by Park [rad]
  bool voltage_limited = false;
  bool current_limited = false;
};

class FocController {
 public:
  /// cfg: gains, references, limits; model: the controller's nominal motor (n_p; L and lam_m for
  /// decoupling); period: control period h > 0 [s]. A configuration that validate() accepts
  /// (the drive checks it; DREM_ASSERT in debug builds).
  FocController(const FocConfig& cfg, const MotorParams& model, double period)
      : cfg_(cfg), model_(model), h_(period) {
    DREM_ASSERT(cfg.validate().empty() && period > 0.0);
  }

  /// One control step at instant m.t (paper's FOC; equations in the file comment).
  FocOutput update(const FocMeasurement& m) {
    FocOutput out;
    out.theta_e = model_.pole_pairs * m.theta;
    const Dq i = park({m.i_alpha, m.i_beta}, out.theta_e);
    out.i_d = i.d;
    out.i_q = i.q;

    // Speed loop -> i_q*.
    out.omega_ref = cfg_.speed_reference(m.t);
    const double e_w = out.omega_ref - m.omega;
    out.i_q_ref =
        scalar_pi(cfg_.speed, e_w, cfg_.current_limit, speed_integral_, out.current_limited);
    out.i_d_ref = cfg_.d_current_reference(m.t);

    // Current loops -> u_dq.
    const double e_d = out.i_d_ref - i.d;
    const double e_q = out.i_q_ref - i.q;
    double ff_d = 0.0;
    double ff_q = 0.0;
    if (cfg_.decoupling) {
      const double w_e = model_.pole_pairs * m.omega;
      ff_d = -w_e * model_.lq() * i.q;
      ff_q = w_e * (model_.ld() * i.d + model_.lambda_m);
    }
    const PiGains& g = cfg_.current;
    double cand_d = d_integral_ + g.ki * h_ * e_d;
    double cand_q = q_integral_ + g.ki * h_ * e_q;
    double v_d = g.kp * e_d + cand_d + ff_d;
    double v_q = g.kp * e_q + cand_q + ff_q;
    double u_d = v_d;
    double u_q = v_q;
    limit_vector(u_d, u_q, out.voltage_limited);
    if (out.voltage_limited) {
      switch (cfg_.anti_windup) {
        case AntiWindup::kNone:
          break;
        case AntiWindup::kClamping: {
          if (e_d * v_d > 0.0) cand_d = d_integral_;
          if (e_q * v_q > 0.0) cand_q = q_integral_;
          v_d = g.kp * e_d + cand_d + ff_d;
          v_q = g.kp * e_q + cand_q + ff_q;
          u_d = v_d;
          u_q = v_q;
          limit_vector(u_d, u_q, out.voltage_limited);
          break;
        }
        case AntiWindup::kBackCalculation: {
          const double kt = tracking_gain(g);
          cand_d += kt * h_ * (u_d - v_d);
          cand_q += kt * h_ * (u_q - v_q);
          break;
        }
      }
    }
    d_integral_ = cand_d;
    q_integral_ = cand_q;
    out.u_d = u_d;
    out.u_q = u_q;
    const AlphaBeta u = inverse_park({u_d, u_q}, out.theta_e);
    out.u_alpha = u.alpha;
    out.u_beta = u.beta;
    return out;
  }

  /// Clears the three integrators.
  void reset() { speed_integral_ = d_integral_ = q_integral_ = 0.0; }

  double period() const { return h_; }
  const FocConfig& config() const { return cfg_; }
  const MotorParams& model() const { return model_; }

 private:
  double tracking_gain(const PiGains& g) const {
    return cfg_.tracking_gain > 0.0 ? cfg_.tracking_gain : g.ki / g.kp;
  }

  // Backward-Euler PI with output limit |y| <= limit and the configured anti-windup.
  double scalar_pi(const PiGains& g, double e, double limit, double& integral, bool& limited) {
    double cand = integral + g.ki * h_ * e;
    const double y_unsat = g.kp * e + cand;
    double y = std::clamp(y_unsat, -limit, limit);
    limited = y != y_unsat;
    if (limited) {
      switch (cfg_.anti_windup) {
        case AntiWindup::kNone:
          break;
        case AntiWindup::kClamping:
          if (e * y_unsat > 0.0) {
            cand = integral;
            y = std::clamp(g.kp * e + cand, -limit, limit);
          }
          break;
        case AntiWindup::kBackCalculation:
          cand += tracking_gain(g) * h_ * (y - y_unsat);
          break;
      }
    }
    integral = cand;
    return y;
  }

  // Scales (x, y) onto the disc of radius voltage_limit if outside it.
  void limit_vector(double& x, double& y, bool& limited) const {
    const double r = std::hypot(x, y);
    limited = r > cfg_.voltage_limit;
    if (limited) {
      const double s = cfg_.voltage_limit / r;
      x *= s;
      y *= s;
    }
  }

  FocConfig cfg_;
  MotorParams model_;
  double h_;
  double speed_integral_ = 0.0;
  double d_integral_ = 0.0;
  double q_integral_ = 0.0;
};

}  // namespace dremlib::sim

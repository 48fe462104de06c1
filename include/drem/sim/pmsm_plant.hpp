// Permanent-magnet synchronous motor (PMSM) in the stationary alpha-beta frame: a surface motor
// (one L) as in the paper, or a salient one (L_d != L_q).
//
// [Pyrkin2023] (Pyrkin, Vedyakov, Golubev 2023; docs/references.md), eqs. (1) and (2):
//
//     theta' = w
//     j w'   = -f w + n_p i^T J lam - tau_L
//     lam'   = u - R i
//     L i    = lam - lam_m C(theta)        (the paper prints "L i' = ...": a typo)
//
// with J = [[0, -1], [1, 0]] and C(theta) = (cos n_p theta, sin n_p theta). Eliminating the flux
// lam gives the state-space form integrated here, state x = (theta, w, i_alpha, i_beta):
//
//     theta' = w
//     w'     = (-f w + n_p lam_m i^T J C(theta) - tau_L) / j               (torque = n_p lam_m i_q)
//     i'     = (-R i - lam_m n_p w J C(theta) + u) / L                      (paper eq. 2)
//
// (n_p i^T J lam = n_p lam_m i^T J C(theta) because i^T J i = 0.)
//
// Coulomb friction f_c (0 by default, the paper's motor has none) with static friction f_s >= f_c
// adds to the speed equation, with T = n_p lam_m i^T J C(theta) the electromagnetic torque,
//
//     j w' = T - f w - f_c sign(w) - tau_L      while slipping (w != 0)
//     w = 0 while |T - tau_L| <= f_s             (stuck, Karnopp's rule)
//
// The right-hand side is then switched by the direction of slip (derivative(x, in, dxdt, slip)),
// which the drive keeps and changes where the speed reaches zero or the rotor breaks away
// (pmsm_drive.hpp).
//
// A salient motor (L_d != L_q, MotorParams::salient()) is integrated in the rotor frame
// (i_d, i_q) = Park(i, n_p theta), w_e = n_p w, and rotated back:
//
//     L_d i_d' = -R i_d + w_e L_q i_q + u_d
//     L_q i_q' = -R i_q - w_e (L_d i_d + lam_m) + u_q
//     i_alpha' = cos i_d' - sin i_q' - w_e i_beta,  i_beta' = sin i_d' + cos i_q' + w_e i_alpha
//     torque   = n_p (lam_m i_q + (L_d - L_q) i_d i_q)
//
// (the flux lam = R(n_p theta) (L_d i_d + lam_m, L_q i_q)). With L_d = L_q = L it is the surface
// model; a surface motor takes the alpha-beta path above.
//
// Units: theta [rad, MECHANICAL angle, unwrapped], w [rad/s, mechanical], i [A], u [V],
// tau_L [N m], R [Ohm], L [H], lam_m [Wb], j [kg m^2], f [N m s], f_c, f_s [N m]. The electrical
// angle is
// n_p theta.
//
// Inputs:  u = (u_alpha, u_beta) stator voltage, tau_L load torque.
// Outputs: the full state (theta, w, i_alpha, i_beta); flux lam and electromagnetic torque as
//          derived quantities.
//
// Parameters are immutable after construction (MotorParams); the state lives with the caller.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace dremlib::sim {

/// Motor parameters. Defaults: the paper's Schneider Electric BMP0701F.
struct MotorParams {
  double R = 8.875;             ///< stator resistance [Ohm]
  double L = 0.04003;           ///< stator inductance [H] (surface magnets: L_d = L_q = L)
  double lambda_m = 0.2086;     ///< permanent-magnet flux linkage [Wb]
  int pole_pairs = 5;           ///< n_p, number of pole pairs (known to every estimator)
  double j = 6e-5;              ///< rotor inertia [kg m^2]
  double f = 0.05;              ///< viscous friction coefficient [N m s]
  double f_c = 0.0;             ///< Coulomb friction [N m]
  std::optional<double> f_s{};  ///< static (breakaway) friction [N m], >= f_c; empty: f_c
  /// The torque's factor: 1 for the paper's model (the torque n_p i^T J lam of its alpha-beta
  /// quantities), 3/2 for a three-phase motor whose alpha-beta quantities are amplitude-invariant.
  double torque_factor = 1.0;
  /// Drift of R and lam_m (a winding that warms up): R(t) = R (1 + R_drift g(t)),
  /// lam_m(t) = lam_m (1 + lambda_m_drift g(t)), g = t / drift_time (linear) or
  /// 1 - exp(-t / drift_time) (first order). 0: constant (the default).
  double R_drift = 0.0;
  double lambda_m_drift = 0.0;
  bool drift_first_order = false;  ///< the shape of g: first order, else linear
  double drift_time = 1.0;      ///< [s]: the time of the full linear change, or the time constant
  std::optional<double> L_d{};  ///< d-axis inductance [H] of a salient motor; empty: L
  std::optional<double> L_q{};  ///< q-axis inductance [H]; empty: L

  /// The paper's motor (identical to the defaults).
  static MotorParams paper() { return MotorParams{}; }

  bool drifts() const { return R_drift != 0.0 || lambda_m_drift != 0.0; }
  /// g(t) and g'(t) of the drift.
  double drift(double t) const {
    return drift_first_order ? -std::expm1(-t / drift_time) : t / drift_time;
  }
  double drift_rate(double t) const {
    return drift_first_order ? std::exp(-t / drift_time) / drift_time : 1.0 / drift_time;
  }
  /// R and lam_m at time t (R, lam_m without drift, bit for bit), and d lam_m / dt.
  double R_at(double t) const { return R_drift == 0.0 ? R : R * (1.0 + R_drift * drift(t)); }
  double lambda_m_at(double t) const {
    return lambda_m_drift == 0.0 ? lambda_m : lambda_m * (1.0 + lambda_m_drift * drift(t));
  }
  double lambda_m_rate(double t) const {
    return lambda_m_drift == 0.0 ? 0.0 : lambda_m * lambda_m_drift * drift_rate(t);
  }
  double ld() const { return L_d.value_or(L); }
  double lq() const { return L_q.value_or(L); }
  /// L_d != L_q: the rotor-frame equations (the surface motor's are the paper's).
  bool salient() const { return ld() != lq(); }
  /// (L_d + L_q) / 2, L for a surface motor (the controller's current-loop gains use it).
  double mean_inductance() const { return salient() ? 0.5 * (ld() + lq()) : L; }

  /// Torque constant k n_p lam_m [N m / A], k = torque_factor: torque = k n_p lam_m i_q
  /// (+ k n_p (L_d - L_q) i_d i_q).
  double torque_constant() const { return torque_factor * pole_pairs * lambda_m; }

  /// The static friction f_s, f_c unless given.
  double static_friction() const { return f_s.value_or(f_c); }

  /// Coulomb or static friction: the plant switches at zero speed (the stick rule applies).
  bool has_coulomb_friction() const { return f_c > 0.0 || static_friction() > 0.0; }

  /// Problems with the parameters, one human-readable line each, naming the field ("R must be
  /// ..."); empty when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    const auto positive = [&problems](double v, const char* name) {
      if (!(std::isfinite(v) && v > 0.0)) {
        problems.push_back(std::string(name) + " must be finite and > 0 (got " + std::to_string(v) +
                           ")");
      }
    };
    positive(R, "R");
    positive(L, "L");
    if (L_d) positive(*L_d, "L_d");
    positive(drift_time, "drift_time");
    if (!(std::isfinite(R_drift) && R_drift > -1.0)) {
      problems.push_back("R_drift must be finite and > -1");
    }
    if (!(std::isfinite(lambda_m_drift) && lambda_m_drift > -1.0)) {
      problems.push_back("lambda_m_drift must be finite and > -1");
    }
    if (L_q) positive(*L_q, "L_q");
    positive(lambda_m, "lambda_m");
    if (torque_factor != 1.0 && torque_factor != 1.5) {
      problems.push_back("torque_factor must be 1 or 1.5 (got " + std::to_string(torque_factor) +
                         ")");
    }
    positive(j, "j");
    if (!(std::isfinite(f) && f >= 0.0)) {
      problems.push_back("f must be finite and >= 0 (got " + std::to_string(f) + ")");
    }
    if (!(std::isfinite(f_c) && f_c >= 0.0)) {
      problems.push_back("f_c must be finite and >= 0 (got " + std::to_string(f_c) + ")");
    }
    if (f_s && !(std::isfinite(*f_s) && *f_s >= f_c)) {
      problems.push_back("f_s must be finite and >= f_c (got " + std::to_string(*f_s) + ")");
    }
    if (pole_pairs < 1) {
      problems.push_back("pole_pairs must be >= 1 (got " + std::to_string(pole_pairs) + ")");
    }
    return problems;
  }
};

/// Named view of the plant state, for configuration and reporting.
struct PmsmState {
  double theta = 0.0;    ///< mechanical angle [rad], unwrapped
  double omega = 0.0;    ///< mechanical speed [rad/s]
  double i_alpha = 0.0;  ///< stator current, alpha axis [A]
  double i_beta = 0.0;   ///< stator current, beta axis [A]
};

/// The PMSM right-hand side. A value type: parameters only, no state.
class PmsmPlant {
 public:
  /// ODE state (theta, omega, i_alpha, i_beta), the type handed to Boost.Odeint.
  using State = std::array<double, 4>;
  static constexpr std::size_t kTheta = 0;
  static constexpr std::size_t kOmega = 1;
  static constexpr std::size_t kIAlpha = 2;
  static constexpr std::size_t kIBeta = 3;

  /// Inputs, held constant by the caller over an integration interval.
  struct Input {
    double u_alpha = 0.0;  ///< [V]
    double u_beta = 0.0;   ///< [V]
    double tau_L = 0.0;    ///< load torque [N m]
    double t = 0.0;        ///< time [s] (the drift of R and lam_m)
  };

  explicit PmsmPlant(const MotorParams& params) : p_(params) {}

  const MotorParams& params() const { return p_; }

  /// dx/dt at state x for inputs `in` ([Pyrkin2023] eqs. 1, 2), the Coulomb friction as
  /// f_c sign(w) (0 at w = 0: no stick rule; PmsmDrive applies it with the overload below).
  void derivative(const State& x, const Input& in, State& dxdt) const {
    const double w = x[kOmega];
    rates(x, in, dxdt, w > 0.0 ? 1 : w < 0.0 ? -1 : 0);
  }

  /// dx/dt with the Coulomb friction of a slip direction held over the interval: slip = +1 or -1
  /// subtracts f_c slip from the torque, whatever the sign of w (the integrator locates where w
  /// crosses zero); slip = 0 is the rotor stuck, theta' = w' = 0 (w is 0 there), the currents
  /// driven as at rest.
  void derivative(const State& x, const Input& in, State& dxdt, int slip) const {
    rates(x, in, dxdt, slip);
    if (slip == 0) {
      dxdt[kTheta] = 0.0;
      dxdt[kOmega] = 0.0;
    }
  }

  /// Electromagnetic torque n_p i^T J lam [N m]: n_p lam_m i^T J C(theta) for a surface motor,
  /// n_p (lam_m i_q + (L_d - L_q) i_d i_q) for a salient one.
  double electromagnetic_torque(const State& x, double t = 0.0) const {
    const double th_e = p_.pole_pairs * x[kTheta];
    const double c = std::cos(th_e), s = std::sin(th_e);
    const double i_q = -x[kIAlpha] * s + x[kIBeta] * c;
    const double k = p_.torque_factor * p_.pole_pairs;
    const double lm = p_.lambda_m_at(t);
    if (!p_.salient()) return k * lm * i_q;
    const double i_d = x[kIAlpha] * c + x[kIBeta] * s;
    return k * (lm * i_q + (p_.ld() - p_.lq()) * i_d * i_q);
  }

  /// Stator flux linkage lam = R(n_p theta) (L_d i_d + lam_m, L_q i_q) [Wb] (L i + lam_m C(theta)
  /// for a surface motor).
  std::array<double, 2> flux(const State& x, double t = 0.0) const {
    const double th_e = p_.pole_pairs * x[kTheta];
    const double c = std::cos(th_e), s = std::sin(th_e);
    const double lm = p_.lambda_m_at(t);
    if (!p_.salient()) return {p_.L * x[kIAlpha] + lm * c, p_.L * x[kIBeta] + lm * s};
    const double i_d = x[kIAlpha] * c + x[kIBeta] * s;
    const double i_q = -x[kIAlpha] * s + x[kIBeta] * c;
    const double l_d = p_.ld() * i_d + lm, l_q = p_.lq() * i_q;
    return {c * l_d - s * l_q, s * l_d + c * l_q};
  }

  static State to_state(const PmsmState& s) { return {s.theta, s.omega, s.i_alpha, s.i_beta}; }
  static PmsmState from_state(const State& x) {
    return {x[kTheta], x[kOmega], x[kIAlpha], x[kIBeta]};
  }

 private:
  // The rates with the Coulomb friction acting against `direction` (0: none).
  void rates(const State& x, const Input& in, State& dxdt, int direction) const {
    const double w = x[kOmega];
    const double ia = x[kIAlpha];
    const double ib = x[kIBeta];
    const double th_e = p_.pole_pairs * x[kTheta];
    const double c = std::cos(th_e);
    const double s = std::sin(th_e);
    // J C(theta) = (-sin n_p theta, cos n_p theta).
    const double jc_a = -s;
    const double jc_b = c;
    const double r = p_.R_at(in.t);
    const double np_lm = p_.pole_pairs * p_.lambda_m_at(in.t);
    double torque = p_.torque_factor * np_lm * (ia * jc_a + ib * jc_b);  // n_p lam_m i^T J C
    // Without Coulomb friction the term is +0, and x - (+0) is x bit for bit.
    const double coulomb = p_.f_c > 0.0 && direction != 0 ? direction * p_.f_c : 0.0;
    // A drifting lam_m adds lam_m' C(theta) to the flux's rate (0 without drift: x - 0 is x).
    const double dlm = p_.lambda_m_rate(in.t);
    dxdt[kTheta] = w;
    if (!p_.salient()) {
      dxdt[kIAlpha] = (-r * ia - np_lm * w * jc_a - dlm * c + in.u_alpha) / p_.L;
      dxdt[kIBeta] = (-r * ib - np_lm * w * jc_b - dlm * s + in.u_beta) / p_.L;
    } else {
      // The rotor frame (file comment).
      const double w_e = p_.pole_pairs * w;
      const double l_d = p_.ld(), l_q = p_.lq();
      const double i_d = c * ia + s * ib, i_q = -s * ia + c * ib;
      const double u_d = c * in.u_alpha + s * in.u_beta, u_q = -s * in.u_alpha + c * in.u_beta;
      const double lm = p_.lambda_m_at(in.t);
      const double di_d = (-r * i_d + w_e * l_q * i_q - dlm + u_d) / l_d;
      const double di_q = (-r * i_q - w_e * (l_d * i_d + lm) + u_q) / l_q;
      dxdt[kIAlpha] = c * di_d - s * di_q - w_e * ib;
      dxdt[kIBeta] = s * di_d + c * di_q + w_e * ia;
      torque += p_.torque_factor * p_.pole_pairs * (l_d - l_q) * i_d * i_q;
    }
    dxdt[kOmega] = (-p_.f * w + torque - coulomb - in.tau_L) / p_.j;
  }

  MotorParams p_;
};

}  // namespace dremlib::sim

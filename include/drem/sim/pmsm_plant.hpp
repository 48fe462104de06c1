// Surface permanent-magnet synchronous motor (PMSM) in the stationary alpha-beta frame.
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
// Units: theta [rad, MECHANICAL angle, unwrapped], w [rad/s, mechanical], i [A], u [V],
// tau_L [N m], R [Ohm], L [H], lam_m [Wb], j [kg m^2], f [N m s]. The electrical angle is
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
#include <string>
#include <vector>

namespace dremlib::sim {

/// Motor parameters. Defaults: the paper's Schneider Electric BMP0701F.
struct MotorParams {
  double R = 8.875;          ///< stator resistance [Ohm]
  double L = 0.04003;        ///< stator inductance [H] (surface magnets: L_d = L_q = L)
  double lambda_m = 0.2086;  ///< permanent-magnet flux linkage [Wb]
  int pole_pairs = 5;        ///< n_p, number of pole pairs (known to every estimator)
  double j = 6e-5;           ///< rotor inertia [kg m^2]
  double f = 0.05;           ///< viscous friction coefficient [N m s]

  /// The paper's motor (identical to the defaults).
  static MotorParams paper() { return MotorParams{}; }

  /// Torque constant n_p lam_m [N m / A]: torque = n_p lam_m i_q.
  double torque_constant() const { return pole_pairs * lambda_m; }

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
    positive(lambda_m, "lambda_m");
    positive(j, "j");
    if (!(std::isfinite(f) && f >= 0.0)) {
      problems.push_back("f must be finite and >= 0 (got " + std::to_string(f) + ")");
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
  };

  explicit PmsmPlant(const MotorParams& params) : p_(params) {}

  const MotorParams& params() const { return p_; }

  /// dx/dt at state x for inputs `in` ([Pyrkin2023] eqs. 1, 2).
  void derivative(const State& x, const Input& in, State& dxdt) const {
    const double w = x[kOmega];
    const double ia = x[kIAlpha];
    const double ib = x[kIBeta];
    const double th_e = p_.pole_pairs * x[kTheta];
    const double c = std::cos(th_e);
    const double s = std::sin(th_e);
    // J C(theta) = (-sin n_p theta, cos n_p theta).
    const double jc_a = -s;
    const double jc_b = c;
    const double np_lm = p_.pole_pairs * p_.lambda_m;
    const double torque = np_lm * (ia * jc_a + ib * jc_b);  // n_p lam_m i^T J C
    dxdt[kTheta] = w;
    dxdt[kOmega] = (-p_.f * w + torque - in.tau_L) / p_.j;
    dxdt[kIAlpha] = (-p_.R * ia - np_lm * w * jc_a + in.u_alpha) / p_.L;
    dxdt[kIBeta] = (-p_.R * ib - np_lm * w * jc_b + in.u_beta) / p_.L;
  }

  /// Electromagnetic torque n_p lam_m i^T J C(theta) = n_p i^T J lam [N m].
  double electromagnetic_torque(const State& x) const {
    const double th_e = p_.pole_pairs * x[kTheta];
    return p_.pole_pairs * p_.lambda_m *
           (-x[kIAlpha] * std::sin(th_e) + x[kIBeta] * std::cos(th_e));
  }

  /// Stator flux linkage lam = L i + lam_m C(theta) [Wb].
  std::array<double, 2> flux(const State& x) const {
    const double th_e = p_.pole_pairs * x[kTheta];
    return {p_.L * x[kIAlpha] + p_.lambda_m * std::cos(th_e),
            p_.L * x[kIBeta] + p_.lambda_m * std::sin(th_e)};
  }

  static State to_state(const PmsmState& s) { return {s.theta, s.omega, s.i_alpha, s.i_beta}; }
  static PmsmState from_state(const State& x) {
    return {x[kTheta], x[kOmega], x[kIAlpha], x[kIBeta]};
  }

 private:
  MotorParams p_;
};

}  // namespace dremlib::sim

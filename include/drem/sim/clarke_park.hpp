// Clarke and Park transforms between the phase (abc), stator (alpha-beta) and rotor (dq) frames.
//
// Clarke, amplitude invariant (a balanced set of amplitude I maps to a vector of length I):
//
//     alpha = (2/3) (a - b/2 - c/2),    beta = (b - c) / sqrt(3)
//     a = alpha,  b = -alpha/2 + (sqrt(3)/2) beta,  c = -alpha/2 - (sqrt(3)/2) beta   (a+b+c = 0)
//
// Park, by the electrical angle theta_e = n_p theta (theta the mechanical angle):
//
//     d =  cos(theta_e) alpha + sin(theta_e) beta      = C(theta)^T x
//     q = -sin(theta_e) alpha + cos(theta_e) beta      = (J C(theta))^T x
//
// with C, J as in [Pyrkin2023] eq. 1, so the motor torque n_p lam_m i^T J C(theta) is
// n_p lam_m i_q.
// Inverse Park: alpha = cos d - sin q, beta = sin d + cos q. Angles in rad.
#pragma once

#include <cmath>

namespace dremlib::sim {

struct Abc {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
};

struct AlphaBeta {
  double alpha = 0.0;
  double beta = 0.0;
};

struct Dq {
  double d = 0.0;
  double q = 0.0;
};

inline AlphaBeta clarke(const Abc& x) {
  return {(2.0 / 3.0) * (x.a - 0.5 * x.b - 0.5 * x.c), (x.b - x.c) / std::sqrt(3.0)};
}

inline Abc inverse_clarke(const AlphaBeta& x) {
  const double h = 0.5 * std::sqrt(3.0) * x.beta;
  return {x.alpha, -0.5 * x.alpha + h, -0.5 * x.alpha - h};
}

/// alpha-beta -> dq at electrical angle theta_e [rad].
inline Dq park(const AlphaBeta& x, double theta_e) {
  const double c = std::cos(theta_e);
  const double s = std::sin(theta_e);
  return {c * x.alpha + s * x.beta, -s * x.alpha + c * x.beta};
}

/// dq -> alpha-beta at electrical angle theta_e [rad].
inline AlphaBeta inverse_park(const Dq& x, double theta_e) {
  const double c = std::cos(theta_e);
  const double s = std::sin(theta_e);
  return {c * x.d - s * x.q, s * x.d + c * x.q};
}

}  // namespace dremlib::sim

// tests/reliability/synthetic.hpp: exact synthetic data in closed form for the soak program and
// the model edge tests: a rotor's motion with the torque that moves it, and the PMSM signals
// (q-axis current making that torque, the voltage of the electrical equation) on that motion.
#pragma once

#include <cmath>
#include <numbers>

namespace dremtest {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A rotor turning 3 times a second on average with two superposed oscillations (1 and 5 Hz):
// theta, its derivatives and the torque j theta'' + f theta' + tau_L in closed form. Every
// signal repeats each second, the angle modulo 2 pi too. (The defaults; any field may be changed.)
struct Motion {
  double v = 3 * kTwoPi, a = 2.0, w1 = kTwoPi, b = 0.3, w2 = 5 * kTwoPi;
  double j = 2e-4, f = 3e-3, tau = 0.05;
  double theta(double t) const { return v * t + a * (1 - std::cos(w1 * t)) + b * std::sin(w2 * t); }
  double omega(double t) const { return v + a * w1 * std::sin(w1 * t) + b * w2 * std::cos(w2 * t); }
  double accel(double t) const {
    return a * w1 * w1 * std::cos(w1 * t) - b * w2 * w2 * std::sin(w2 * t);
  }
  double jerk(double t) const {
    return -a * w1 * w1 * w1 * std::sin(w1 * t) - b * w2 * w2 * w2 * std::cos(w2 * t);
  }
  double torque(double t) const { return j * accel(t) + f * omega(t) + tau; }
  double torque_rate(double t) const { return j * jerk(t) + f * accel(t); }
};

inline double wrapped(double th) {
  return th - kTwoPi * std::floor(th / kTwoPi);
}

// A surface PMSM on a Motion: i = q(t) (-sin, cos)(n_p theta) with q = T / (lambda_m n_p), and
// u = R i + L i' + lambda_m d/dt C(theta), C = (cos, sin)(n_p theta).
struct PmsmSignals {
  double ia, ib, ua, ub;
};
inline PmsmSignals pmsm_signals(const Motion& m, double t, double R, double L, double lam,
                                double np) {
  const double th = m.theta(t), w = m.omega(t), e = np * th;
  const double s = std::sin(e), c = std::cos(e);
  const double q = m.torque(t) / (lam * np), qd = m.torque_rate(t) / (lam * np);
  PmsmSignals r;
  r.ia = -q * s;
  r.ib = q * c;
  const double dia = -qd * s - q * np * w * c, dib = qd * c - q * np * w * s;
  r.ua = R * r.ia + L * dia - lam * np * w * s;
  r.ub = R * r.ib + L * dib + lam * np * w * c;
  return r;
}

}  // namespace dremtest

// Built with -fno-exceptions -fno-rtti: the mechanical model with each friction model runs on
// synthetic data; exit code 0 when the estimates are right. In double: the code is the same
// whatever the scalar, and the float instances of all three friction models are compiled
// without exceptions or RTTI by the PMSM model's check (the host build of the embedded program,
// tests/embedded), whose stage 2 they are. (This unit compiles in 27 s in double alone, in 77 s
// in both; release, the shared 2-core machine.)
#include <cmath>
#include <cstdio>

#include "drem/models/mechanical/mechanical.hpp"

// Viscous friction and a load torque on a motion that does not reverse.
template <typename S>
int run() {
  dremlib::mechanical::Estimator<S> mech{dremlib::mechanical::Config<S>{}};
  const double j = 1e-4, f = 1e-3, tau = 0.02;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k / 20e3;
    const double th = 2 * (1 - std::cos(5 * t)) + 10 * t * t;
    const double om = 10 * std::sin(5 * t) + 20 * t;
    const double ac = 50 * std::cos(5 * t) + 20;
    mech.update({t, S(th), S(j * ac + f * om + tau)});
  }
  const auto& e = mech.estimate();
  const double err = std::abs(double(e.j) / j - 1) + std::abs(double(e.f) / f - 1) +
                     std::abs(double(e.tau_L) / tau - 1);
  std::printf("%s: mechanical relative error %g\n", sizeof(S) == 4 ? "float" : "double", err);
  return (e.converged && err < 1e-3) ? 0 : 1;
}

// Coulomb and asymmetric friction on a motion that reverses: theta = sin 20 t + 0.3 sin 47 t.
template <typename S>
int run_friction(dremlib::mechanical::Friction fr) {
  dremlib::mechanical::Config<S> cfg;
  cfg.friction = fr;
  dremlib::mechanical::Estimator<S> mech{cfg};
  const double j = 1e-4, f = 1e-3, f_c = 0.01, tau = 0.004;
  for (int k = 0; k <= 40000; ++k) {
    const double t = k / 10e3;
    const double th = std::sin(20 * t) + 0.3 * std::sin(47 * t);
    const double om = 20 * std::cos(20 * t) + 14.1 * std::cos(47 * t);
    const double ac = -400 * std::sin(20 * t) - 662.7 * std::sin(47 * t);
    const double sign = om > 0 ? 1.0 : om < 0 ? -1.0 : 0.0;
    mech.update({t, S(th), S(j * ac + f * om + f_c * sign + tau)});
  }
  const auto& e = mech.estimate();
  const double err = std::abs(double(e.j) / j - 1) + std::abs(double(e.f) / f - 1) +
                     std::abs(double(e.f_c) / f_c - 1) + std::abs(double(e.tau_L) / tau - 1);
  std::printf("%s, friction %d: relative error %g\n", sizeof(S) == 4 ? "float" : "double", int(fr),
              err);
  return (std::isfinite(err) && err < 0.05) ? 0 : 1;
}

int main() {
  using dremlib::mechanical::Friction;
  return run<double>() | run_friction<double>(Friction::coulomb) |
         run_friction<double>(Friction::asymmetric);
}

// Built with -fno-exceptions -fno-rtti: both models (the mechanical model with each friction model
// in float and double, the PMSM surface, paper and salient in float, the embedded target's type:
// the same code whatever the scalar, and a double instance would double the unit's 60 s of
// compile time) run on synthetic data; exit code 0 when the mechanical estimates are right and
// the PMSM ones finite.
#include <cmath>
#include <cstdio>

#include "drem/models/mechanical/mechanical.hpp"
#include "drem/models/pmsm/pmsm.hpp"

template <typename S, bool WithPmsm>
int run() {
  dremlib::mechanical::Estimator<S> mech{dremlib::mechanical::Config<S>{}};
  dremlib::pmsm::Config<S> cfg;
  cfg.pole_pairs = 4;
  dremlib::pmsm::Estimator<S> pmsm(cfg);
  dremlib::pmsm::Estimator<S> paper(dremlib::pmsm::Config<S>::paper());
  cfg.salient = true;
  dremlib::pmsm::Estimator<S> salient(cfg);
  const double j = 1e-4, f = 1e-3, tau = 0.02;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k / 20e3;
    const double th = 2 * (1 - std::cos(5 * t)) + 10 * t * t;
    const double om = 10 * std::sin(5 * t) + 20 * t;
    const double ac = 50 * std::cos(5 * t) + 20;
    mech.update({t, S(th), S(j * ac + f * om + tau)});
    const dremlib::pmsm::Sample<S> s{t,
                                     S(th),
                                     S(std::cos(4 * th)),
                                     S(std::sin(4 * th)),
                                     S(std::sin(30 * t)),
                                     S(std::cos(30 * t))};
    if constexpr (WithPmsm) {
      pmsm.update(s);
      paper.update(s);
      salient.update(s);
    }
  }
  const auto& e = mech.estimate();
  const double err = std::abs(double(e.j) / j - 1) + std::abs(double(e.f) / f - 1) +
                     std::abs(double(e.tau_L) / tau - 1);
  const bool finite = !WithPmsm || (std::isfinite(double(pmsm.estimate().R)) &&
                                    std::isfinite(double(pmsm.estimate().j)) &&
                                    std::isfinite(double(salient.estimate().L_d)) &&
                                    std::isfinite(double(salient.estimate().j)));
  std::printf("%s: mechanical relative error %g%s\n", sizeof(S) == 4 ? "float" : "double", err,
              !WithPmsm ? ""
              : finite  ? ", pmsm finite"
                        : ", pmsm not finite");
  return (e.converged && err < 1e-3 && finite) ? 0 : 1;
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
  return run<float, true>() | run<double, false>() | run_friction<float>(Friction::coulomb) |
         run_friction<double>(Friction::coulomb) | run_friction<float>(Friction::asymmetric) |
         run_friction<double>(Friction::asymmetric);
}

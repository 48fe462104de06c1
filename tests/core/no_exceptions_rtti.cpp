// Built with -fno-exceptions -fno-rtti: the whole core instantiated for float and double and a
// small DREM pipeline run end to end; exit code 0 when the estimate is right.
#include <cmath>
#include <cstdio>

#include "drem/drem.hpp"

template <typename S>
int run() {
  dremlib::Kreisselmeier<S, 3> ext(S(1));
  dremlib::Gradient<S, 3> grad(typename dremlib::Gradient<S, 3>::Config(3, S(50)));
  dremlib::FiniteTime<S, 3> ft(typename dremlib::FiniteTime<S, 3>::Config(3, S(50)));
  dremlib::LagChain<S, 2, 2> chain(S(10), dremlib::Hold::first_order);
  dremlib::Generator<S, 3> gen;
  gen.add_sinusoid(S(2));
  typename dremlib::Generator<S, 3>::Square e;
  gen.transition(S(0.1), e);
  const auto constants = dremlib::Generator<S, 3>::constant(3);
  dremlib::SquareRootKreisselmeier<S, 3> root(3, S(0));
  dremlib::DremStage<S, 4> stage{dremlib::DremSettings<S>{}};
  const Eigen::Matrix<S, 3, 1> theta(1, 2, 3);
  {
    const Eigen::Matrix<S, 1, 3> phi0(S(0), S(1), S(1));
    stage.first(phi0, Eigen::Matrix<S, 1, 1>(phi0 * theta));
  }
  S t = S(0);
  for (int k = 0; k < 20000; ++k) {
    const S h = S(1e-3);
    t += h;
    const Eigen::Matrix<S, 1, 3> phi(std::sin(t), std::cos(S(2) * t), S(1));
    const auto& sq = ext.step(phi, Eigen::Matrix<S, 1, 1>(phi * theta), h);
    const auto mixed = dremlib::mix(sq.m, sq.n);
    grad.update(mixed.delta, mixed.z, h);
    ft.update(mixed.delta, mixed.z, h);
    chain.step(Eigen::Matrix<S, 2, 1>(phi(0), phi(1)), h);
    root.step(constants, phi, Eigen::Matrix<S, 1, 1>(phi * theta), h);
    stage.step(phi, Eigen::Matrix<S, 1, 1>(phi * theta), h);
  }
  const auto accumulated = dremlib::mix(root.r(), root.zeta());
  const S err_root = (accumulated.z / accumulated.delta - theta).norm();
  const S err_stage = (stage.theta() - theta).norm();
  std::printf("%s: square-root Kreisselmeier error %g, stage error %g, converged %d\n",
              sizeof(S) == 4 ? "float" : "double", static_cast<double>(err_root),
              static_cast<double>(err_stage), stage.converged() ? 1 : 0);
  const S err = (ft.theta() - theta).norm();
  std::printf("%s: finite-time error %g, converged %d\n", sizeof(S) == 4 ? "float" : "double",
              static_cast<double>(err), ft.converged() ? 1 : 0);
  const S tol = sizeof(S) == 4 ? S(1e-3) : S(1e-9);
  return (ft.converged() && err < tol && err_root < tol && stage.converged() && err_stage < tol)
             ? 0
             : 1;
}

int main() {
  return run<float>() | run<double>();
}

// Built with -fno-exceptions -fno-rtti: the chirp model for float and double, run on the paper's
// example; exit code 0 when the estimates are right.
#include <cmath>
#include <cstdio>

#include "drem/models/chirp/estimator.hpp"

template <typename S, typename T>
int run(double tol) {
  dremlib::chirp::Estimator<S, T> est{dremlib::chirp::Config<S>{}};
  for (int k = 0; k <= 50000; ++k) {
    const double t = 1.0 + k * 1e-4;
    est.update({T(t), S(1.5 * std::sin(2.1 * t * t * t))});
  }
  const auto& e = est.estimate();
  const double err = std::abs(double(e.A) - 1.5) / 1.5 + std::abs(double(e.omega0) - 2.1) / 2.1;
  std::printf("chirp without exceptions/RTTI: error %.2e\n", err);
  return err < tol ? 0 : 1;
}

int main() {
  return run<double, double>(1e-9) + run<float, double>(1e-3);
}

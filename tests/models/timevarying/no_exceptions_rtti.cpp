// The timevarying model compiles with -fno-exceptions -fno-rtti and runs: a few hundred samples
// of y' = a(t) y + b u with a linear in t, checked against the truth.
#include <cmath>
#include <cstdio>

#include "drem/models/timevarying/estimator.hpp"

int main() {
  namespace tv = dremlib::timevarying;
  tv::Config<float> cfg;
  cfg.add(tv::Parameter<float>::polynomial(1)).add(tv::Parameter<float>::polynomial(0));
  tv::Estimator<float> est(cfg);
  if (!est.valid()) return 1;
  // y' = (-1 - 0.2 t) y + 2 u, u = 1 + sin(3 t), Euler-free: RK4 with 20 sub-steps per sample.
  auto rhs = [](double t, double y) {
    return (-1.0 - 0.2 * t) * y + 2.0 * (1.0 + std::sin(3 * t));
  };
  double y = 0.5, t = 0.0;
  const double h = 1e-2;
  float err = 0.0f;
  for (int k = 0; k <= 600; ++k) {
    const auto& e = est.update({t, float(y), {float(y), float(1.0 + std::sin(3 * t))}});
    if (t > 4.0) err = std::fmax(err, std::fabs(e.value(1) - 2.0f));
    for (int j = 0; j < 20; ++j) {
      const double d = h / 20;
      const double k1 = rhs(t, y), k2 = rhs(t + d / 2, y + d / 2 * k1),
                   k3 = rhs(t + d / 2, y + d / 2 * k2), k4 = rhs(t + d, y + d * k3);
      y += d / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += d;
    }
  }
  std::printf("max |b_hat - b| for t > 4: %g\n", double(err));
  return err < 1e-2f ? 0 : 1;
}

// The baselines compile and run without exceptions or RTTI, like the rest of the core.
#include <cmath>

#include "drem/baselines/baselines.hpp"

int main() {
  using namespace dremlib;
  using namespace dremlib::baselines;
  Rls<float, 3> rls(RlsConfig<float, 3>{});
  Kalman<double, 3> kf(KalmanConfig<double, 3>(3));
  Generator<double, 3> gen;
  gen.add_polynomial(1).add_polynomial(0);
  GradientConfig<double, 3> gc(gen);
  gc.gain = 10;
  Gradient<double, 3> grad(gc);
  Gradient<double, 3> plain(GradientConfig<double, 3>(3));
  for (int k = 0; k < 100; ++k) {
    const double t = 1e-2 * k;
    const Eigen::Matrix<double, 2, 3> phi{{std::sin(t), 1.0, 0.5}, {0.2, std::cos(3 * t), 1.0}};
    const Eigen::Vector2d y = phi * Eigen::Vector3d(1, 2, 3);
    rls.update(y.cast<float>(), phi.cast<float>());
    kf.update(y, phi, 1e-2);
    grad.update(y, phi, 1e-2);
    plain.update(y, phi, 1e-2);
  }
  return rls.theta().allFinite() && kf.theta().allFinite() && grad.theta().allFinite() &&
                 plain.theta().allFinite()
             ? 0
             : 1;
}

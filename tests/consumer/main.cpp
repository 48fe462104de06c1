// A project outside the tree that uses an installed drem through find_package(drem).
#include <drem/drem.hpp>

int main() {
  Eigen::Matrix3d m;
  m << 2, 0, 0, 0, 3, 0, 0, 0, 4;
  const auto mixed = dremlib::mix(m, Eigen::Vector3d(2, 6, 12));
  return (mixed.delta == 24.0 && mixed.z.isApprox(Eigen::Vector3d(24, 48, 72))) ? 0 : 1;
}

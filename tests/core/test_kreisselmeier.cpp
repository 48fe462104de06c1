// Kreisselmeier extension and normal equations: exact square regressions from sampled data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drem/regression/kreisselmeier.hpp"
#include "drem/regression/mixing.hpp"
#include "drem/regression/regression.hpp"

namespace {

TEST(Kreisselmeier, psi_theta_equals_n_at_every_sample_when_the_regression_holds_at_samples) {
  const Eigen::Vector3d theta(1.0, 2.0, 3.0);
  dremlib::Kreisselmeier<double, 3> ext(1.0, dremlib::Hold::first_order);
  auto phi_at = [](double t) { return Eigen::RowVector3d(std::sin(t), std::cos(2 * t), 1.0); };
  ext.reset(phi_at(0.0), Eigen::Matrix<double, 1, 1>(phi_at(0.0) * theta));
  double t = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double h = 1e-3 * (1 + k % 3);
    t += h;
    const auto phi = phi_at(t);
    const auto& sq = ext.step(phi, Eigen::Matrix<double, 1, 1>(phi * theta), h);
    EXPECT_LT((sq.m * theta - sq.n).norm(), 1e-12 * std::max(1.0, sq.n.norm()));
  }
  const auto& sq = ext.extended();
  const auto mixed = dremlib::mix(sq.m, sq.n);
  EXPECT_GT(std::abs(mixed.delta), 1e-3);
  EXPECT_LT((mixed.z - mixed.delta * theta).norm(), 1e-10 * std::abs(mixed.delta));
}

TEST(Kreisselmeier, zero_order_step_of_a_constant_regressor_matches_closed_form) {
  // Phi = (1, 2) constant: Psi(t) = (1 - e^{-a t}) / a * Phi^T Phi exactly.
  const double a = 2.0;
  dremlib::Kreisselmeier<double, 2> ext(a, dremlib::Hold::zero_order);
  const Eigen::RowVector2d phi(1.0, 2.0);
  const Eigen::Matrix<double, 1, 1> y(5.0);
  ext.reset(phi, y);
  double t = 0.0;
  for (int k = 0; k < 100; ++k) {
    t += 0.013;
    ext.step(phi, y, 0.013);
  }
  const Eigen::Matrix2d want = (1 - std::exp(-a * t)) / a * (phi.transpose() * phi);
  EXPECT_LT((ext.extended().m - want).cwiseAbs().maxCoeff(), 1e-14);
  ext.rescale(0.5);
  EXPECT_LT((ext.extended().m - 0.5 * want).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(NormalEquations, tall_stack_scaled_by_mu_gives_mu_squared_products) {
  Eigen::Matrix<double, 4, 3> phi;
  phi << 1, 2, 0, 0, 1, 1, 3, 0, 1, 1, 1, 1;
  const Eigen::Vector3d theta(0.5, -1.0, 2.0);
  const Eigen::Vector4d y = phi * theta;
  const auto sq = dremlib::normal_equations(phi, y, 3.0);
  EXPECT_LT((sq.m - 9.0 * phi.transpose() * phi).norm(), 1e-12);
  EXPECT_LT((sq.m * theta - sq.n).norm(), 1e-12);
}

// normal_equations_into() takes a stack with a run-time row count bounded by 8 through the
// fixed-size product of its actual row count, and a longer one through the run-time-length product:
// every count, on both sides of that bound, against the sums written out in long double, in double
// and float, into a block of a wider matrix as Kreisselmeier does.
template <typename S, int MaxRows>
void check_every_row_count() {
  using Stack = Eigen::Matrix<S, Eigen::Dynamic, 3, 0, MaxRows, 3>;
  using Column = Eigen::Matrix<S, Eigen::Dynamic, 1, 0, MaxRows, 1>;
  for (int rows = 1; rows <= MaxRows; ++rows) {
    Stack phi(rows, 3);
    Column y(rows);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < 3; ++j) phi(i, j) = S(std::sin(1.3 * i + 0.7 * j + 0.1));
      y(i) = S(std::cos(0.9 * i + 0.2));
    }
    Eigen::Matrix<S, 3, 4> out = Eigen::Matrix<S, 3, 4>::Constant(S(7));
    dremlib::normal_equations_into(phi, y, out.leftCols(3), out.col(3));
    const long double eps = std::numeric_limits<S>::epsilon();
    for (int j = 0; j < 3; ++j) {
      for (int c = 0; c < 4; ++c) {
        long double want = 0, size = 0;
        for (int i = 0; i < rows; ++i) {
          const long double b = c < 3 ? phi(i, c) : y(i);
          want += static_cast<long double>(phi(i, j)) * b;
          size += std::abs(static_cast<long double>(phi(i, j)) * b);
        }
        EXPECT_LE(std::abs(out(j, c) - want), 2 * rows * eps * size)
            << "rows " << rows << " entry (" << j << ", " << c << ")";
      }
    }
    EXPECT_EQ(out.leftCols(3), out.leftCols(3).transpose()) << "rows " << rows;
  }
}

TEST(NormalEquations, every_run_time_row_count_matches_the_written_out_sums) {
  check_every_row_count<double, 8>();
  check_every_row_count<float, 8>();
  check_every_row_count<double, 12>();  // 9..12 rows: beyond the fixed-size dispatch
}

}  // namespace

// Kreisselmeier extension and normal equations: exact square regressions from sampled data.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include "drem/regression/kreisselmeier.hpp"
#include "drem/regression/mixing.hpp"

#include "drem/estimator/generator.hpp"
#include "drem/regression/regression.hpp"
#include "drem/regression/square_root_kreisselmeier.hpp"
#include "reference.hpp"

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

// The square-root extension along a generator: R^T R = M, R^T zeta = N and rss = the least-squares
// residual, against the same recursion M_k = e^(-a h) F^T M F + h Phi^T Phi (N, and Y^T Y alike)
// summed in long double. The generator mixes a polynomial, a sinusoid with offset (whose block
// puts F below the diagonal: the carry's rotations) and an exponential; the steps vary, so F is
// formed anew; a stack of 12 rows is folded in blocks of the row capacity.
template <typename S>
class SquareRootExtension : public ::testing::Test {};
using ExtensionScalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(SquareRootExtension, ExtensionScalars);

TYPED_TEST(SquareRootExtension, r_and_zeta_are_the_square_root_of_the_accumulated_equations) {
  using S = TypeParam;
  using dremlib::test::LMat;
  using dremlib::test::LVec;
  constexpr int Max = 9;
  dremlib::Generator<S, Eigen::Dynamic, Max> gen;
  gen.add_polynomial(1).add_sinusoid(S(3)).add_exponential(S(-0.7));
  const int u = gen.dim();  // 2 + 3 + 2
  const S forgetting = S(0.5);
  dremlib::SquareRootKreisselmeier<S, Eigen::Dynamic, Max> ext(u, forgetting);
  LMat m = LMat::Zero(u, u);
  LVec n = LVec::Zero(u);
  long double yy = 0.0L;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> x(-1.0, 1.0);
  const int rows = 12;
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, 16, Max> phi(rows, u);
  Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 16, 1> y(rows);
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, Max, Max> f(u, u);
  double worst_m = 0, worst_n = 0, worst_rss = 0;
  for (int k = 0; k < 400; ++k) {
    const S h = S(k % 100 < 50 ? 1e-2 : 2.5e-2);
    for (int i = 0; i < rows; ++i) {
      y(i) = S(x(rng));
      for (int j = 0; j < u; ++j) phi(i, j) = S(x(rng) * (j + 1));
    }
    ext.step(gen, phi, y, h);
    gen.transition(-h, f);
    const LMat fl = f.template cast<long double>();
    const long double c = std::exp(-static_cast<long double>(forgetting) * h);
    const LMat pl = phi.template cast<long double>();
    const LVec yl = y.template cast<long double>();
    m = c * fl.transpose() * m * fl + static_cast<long double>(h) * pl.transpose() * pl;
    n = c * fl.transpose() * n + static_cast<long double>(h) * pl.transpose() * yl;
    yy = c * yy + static_cast<long double>(h) * yl.squaredNorm();
    const LMat r = ext.r().template cast<long double>();
    for (int i = 0; i < u; ++i)
      for (int j = 0; j < i; ++j) ASSERT_EQ(ext.r()(i, j), S(0)) << "R is upper triangular";
    const LVec zeta = ext.zeta().template cast<long double>();
    worst_m = std::max(worst_m, static_cast<double>((r.transpose() * r - m).norm() / m.norm()));
    worst_n = std::max(worst_n, static_cast<double>((r.transpose() * zeta - n).norm() / n.norm()));
    const long double rss = yy - n.dot(m.ldlt().solve(n));
    worst_rss = std::max(worst_rss, static_cast<double>(std::abs(ext.rss() - rss) / yy));
  }
  // Rounding accumulates over the 400 steps: measured 1.4e-5 (float), 1.9e-14 (double).
  const double tol = 1000.0 * std::numeric_limits<S>::epsilon();
  EXPECT_LT(worst_m, tol);
  EXPECT_LT(worst_n, tol);
  EXPECT_LT(worst_rss, tol);
}

}  // namespace

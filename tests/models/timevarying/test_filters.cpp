// The filters of the timevarying model: the generator-coupled banks against independent lag
// chains, float against double, and the exactness of the regression they give ([Dang2021] eq. 6) on
// simulated data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cases.hpp"
#include "drem/models/timevarying/filter_bank.hpp"
#include "drem/signal/lag_chain.hpp"

namespace {

namespace tv = dremlib::timevarying;
using dremlib::Hold;

TEST(TimeVaryingFilters, polynomial_bank_states_are_signed_repeated_lags_of_the_regressor) {
  // For a polynomial generator q_i = (-1)^(i-1) (p+l)^(-i) f (the paper's eq. (6)), and
  // z = l/(p+l) y started at y(0). The reference is the core's LagChain, which knows nothing of
  // generators.
  const double l = 2.5;
  tv::Config<double> c;
  c.add(tv::Parameter<double>::polynomial(2));
  c.estimator.initial_error = false;
  c.estimator.set_lambdas({1.0, l, 4.0});
  tv::FilterBank<double> bank(c);
  dremlib::LagChain<double, 3, 1> fchain(l, Hold::first_order);
  dremlib::LagChain<double, 1, 1> ychain(l, Hold::first_order);
  auto f = [](double t) { return std::sin(3 * t) + 0.5 * t; };
  auto y = [](double t) { return 1.0 + std::cos(t); };
  std::array<double, tv::max_parameters> fv{f(0.0)};
  bank.reset(y(0.0), fv);
  fchain.reset(Eigen::Matrix<double, 1, 1>(f(0.0)));
  // z(0) = y(0) is x_1(0) = y(0)/l for the chain of 1/(p+l).
  ychain.reset(Eigen::Matrix<double, 1, 1>(y(0.0) / l), Eigen::Matrix<double, 1, 1>(y(0.0)));
  double worst = 0.0;
  double t = 0.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(0.5e-3, 2e-3);  // variable sampling
  for (int k = 0; k < 3000; ++k) {
    const double h = step(rng);
    t += h;
    fv[0] = f(t);
    bank.step(y(t), fv, h);
    fchain.step(Eigen::Matrix<double, 1, 1>(f(t)), h);
    ychain.step(Eigen::Matrix<double, 1, 1>(y(t)), h);
    const double z = l * ychain.state(1)(0);
    worst = std::max(worst, std::abs(bank.y()(1) - (y(t) - z)));
    for (int i = 0; i < 3; ++i) {
      const double ref = (i % 2 == 0 ? 1.0 : -1.0) * fchain.state(i + 1)(0);
      worst = std::max(worst, std::abs(bank.phi()(1, i) - ref));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(TimeVaryingFilters, float_bank_tracks_the_double_bank_on_the_nomoto_data) {
  // 10^4 steps of filters with l h = 1e-3: the float bank's Y and Phi stay within a few float
  // epsilons (relative to their size) of the double bank, instead of drifting as eps / (l h).
  auto c = dremlib::test::nomoto();
  const auto data = dremlib::test::simulate(c);
  tv::FilterBank<double> bd(c.model);
  tv::FilterBank<float> bf(dremlib::test::convert<float>(c.model));
  double dy = 0, dphi = 0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    const std::array<double, 4> fd{s.y * std::abs(s.y), s.u};
    const float yf = float(s.y);
    const std::array<float, 4> ff{yf * std::abs(yf), float(s.u)};
    if (k == 0) {
      bd.reset(s.y, fd);
      bf.reset(yf, ff);
      continue;
    }
    const double h = s.t - data[k - 1].t;
    bd.step(s.y, fd, h);
    bf.step(yf, ff, float(h));
    dy = std::max(dy, (bd.y() - bf.y().cast<double>()).cwiseAbs().maxCoeff());
    dphi = std::max(dphi, (bd.phi() - bf.phi().cast<double>()).cwiseAbs().maxCoeff());
  }
  // Measured: 3.8e-7 and 1.7e-6 (|y| <= 2.45, |Phi| <= 6); a plain x <- e^{A h} x + ... step in
  // float drifts to 1.8e-4 and 1.8e-3 on the same data.
  EXPECT_LT(dy, 8e-7);
  EXPECT_LT(dphi, 3.5e-6);
}

/// max |Y - Phi theta| over a run, theta the true generator state.
double regression_residual(const dremlib::test::Case& c) {
  const auto data = dremlib::test::simulate(c);
  tv::FilterBank<double> bank(c.model);
  double worst = 0.0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    const std::array<double, 4> f{c.run.plant.f(s.y), s.u};
    if (k == 0) {
      bank.reset(s.y, f);
      continue;
    }
    bank.step(s.y, f, s.t - data[k - 1].t);
    const Eigen::Vector4d theta(s.a[0], s.a[1], s.b[0], s.b[1]);
    worst = std::max(worst, (bank.y() - bank.phi() * theta).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(TimeVaryingFilters, regression_is_exact_up_to_a_sampling_error_of_order_h_squared) {
  // z(0) = y(0) makes e = 0 (the proof of [Dang2021]'s Statement 1): the only residual is the
  // first-order hold's, O(h^2).
  const double r1000 = regression_residual(dremlib::test::nomoto(1000.0));
  const double r500 = regression_residual(dremlib::test::nomoto(500.0));
  // Measured: 1.96e-7 at 1 kHz, ratio 4.0.
  EXPECT_LT(r1000, 3e-7);
  EXPECT_NEAR(r500 / r1000, 4.0, 0.2);
  auto shifted = dremlib::test::nomoto(1000.0);
  shifted.run.y0 = 1.0;  // any y(0): the regression stays exact
  EXPECT_LT(regression_residual(shifted), 3e-7);
}

TEST(TimeVaryingFilters, initial_error_column_is_the_banks_free_response) {
  // Starting the banks from y(0) + eps adds eps c_l(t) = -eps e^(-l t) to Y_l (filter_bank.hpp):
  // Y - Phi (theta, eps) is then left with the first sampling interval's share of eps.
  auto c = dremlib::test::nomoto();
  c.model.estimator.initial_error = true;
  c.model.estimator.set_lambdas({1.0, 2.0, 3.0, 4.0, 5.0});
  const auto data = dremlib::test::simulate(c);
  tv::FilterBank<double> bank(c.model);
  const double eps = 0.05;
  double with_column = 0, without = 0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    const std::array<double, 4> f{s.y * std::abs(s.y), s.u};
    if (k == 0) {
      bank.reset(s.y + eps, f);
      continue;
    }
    bank.step(s.y, f, s.t - data[k - 1].t);
    Eigen::Matrix<double, 5, 1> theta;
    theta << s.a[0], s.a[1], s.b[0], s.b[1], eps;
    with_column = std::max(with_column, (bank.y() - bank.phi() * theta).cwiseAbs().maxCoeff());
    theta(4) = 0.0;
    without = std::max(without, (bank.y() - bank.phi() * theta).cwiseAbs().maxCoeff());
  }
  // What the column leaves is the first interval's share: the first sample's error also enters
  // the first-order hold of y over [0, h], adding l h eps / 2 (1.25e-4 for l = 5) to z at t = h,
  // which then decays as e^(-l t). Measured: 1.246e-4.
  EXPECT_LT(with_column, 5.0 * 1e-3 * eps / 2 * 1.02);
  EXPECT_GT(without, 0.9 * eps);  // the error the column accounts for: eps e^(-l t) at t = h
}

}  // namespace

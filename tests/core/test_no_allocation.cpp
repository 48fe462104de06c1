// The real-time path allocates nothing: operator new is counted over 1e5 updates of each piece.
#include <gtest/gtest.h>

#include <cmath>

#include "count_allocations.hpp"
#include "drem/drem.hpp"

namespace {

using dremlib::test::allocations_during;
void* volatile sink = nullptr;

template <typename S>
void run_pipeline_without_allocating() {
  constexpr int Dyn = Eigen::Dynamic;
  // As in [Dang2021]'s model: generator-coupled bank, variable h, runtime-sized 4 x 4 mixing.
  dremlib::Generator<S, Dyn, 8> gen;
  gen.add_polynomial(1).add_polynomial(1);
  typename dremlib::FiniteTime<S, Dyn, 8>::Config cfg(gen, S(1000));
  cfg.scaling.normalized = true;
  dremlib::FiniteTime<S, Dyn, 8> ft(cfg);
  dremlib::Gradient<S, 3> grad(typename dremlib::Gradient<S, 3>::Config(3, S(3.5)));
  dremlib::Kreisselmeier<S, 3> ext(S(0.5));
  dremlib::LagChain<S, 2, 2> chain(S(50), dremlib::Hold::first_order);
  Eigen::Matrix<S, 2, 2> a;
  a << S(-1), S(-1), S(0), S(-1);
  dremlib::StateSpaceFilter<S, 2, 1> ss(a, Eigen::Matrix<S, 2, 1>(S(0), S(1)),
                                        dremlib::Hold::first_order);
  dremlib::ElementwiseLag<S, 3, 4> post(S(50), S(50), dremlib::Hold::first_order);
  Eigen::Matrix<S, Dyn, Dyn, 0, 8, 8> m(4, 4);
  Eigen::Matrix<S, Dyn, 1, 0, 8, 1> n(4);
  Eigen::Matrix<S, 6, 6> big = Eigen::Matrix<S, 6, 6>::Identity();
  Eigen::Matrix<S, 6, 1> big_n = Eigen::Matrix<S, 6, 1>::Ones();

  const long count = allocations_during([&] {
    S t = S(0);
    for (int k = 0; k < 100000; ++k) {
      const S h = k % 1000 == 999 ? S(2e-4) : S(1e-4);  // variable h recomputes exponentials
      t += h;
      const S s = std::sin(S(40) * t);
      chain.step(Eigen::Matrix<S, 2, 1>(s, std::cos(t)), h);
      ss.step(Eigen::Matrix<S, 1, 1>(s), h);
      post.step(Eigen::Matrix<S, 3, 4>::Constant(s), h);
      const Eigen::Matrix<S, 1, 3> phi(std::sin(t), std::cos(S(2) * t), S(1));
      const auto& sq =
          ext.step(phi, Eigen::Matrix<S, 1, 1>(phi * Eigen::Matrix<S, 3, 1>(1, 2, 3)), h);
      const auto mixed = dremlib::mix(sq.m, sq.n);
      grad.update(mixed.delta, mixed.z, h);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          m(i, j) = chain.output(i % 2, 1 + j % 2)(0) + (i == j ? S(1) : S(0));
      n.setConstant(s);
      const auto mixed4 = dremlib::mix(m, n);
      ft.update(mixed4.delta, mixed4.z, h);
      if (k % 100 == 0) {
        big(0, 1) = s;
        const auto mixed6 = dremlib::mix(big, big_n);  // the pivoted LU
        (void)mixed6;
      }
    }
  });
  EXPECT_EQ(count, 0) << "allocations in 1e5 updates";
  EXPECT_TRUE(grad.theta().allFinite());
}

TEST(NoAllocation, every_update_in_the_core_allocates_nothing_double) {
  run_pipeline_without_allocating<double>();
}
TEST(NoAllocation, every_update_in_the_core_allocates_nothing_float) {
  run_pipeline_without_allocating<float>();
}
TEST(NoAllocation, the_counter_sees_an_allocation) {
  const long count = allocations_during([] {
    sink = ::operator new(16);  // stored in a volatile global so it cannot be elided
    ::operator delete(sink);
  });
  EXPECT_EQ(count, 1);
}

}  // namespace

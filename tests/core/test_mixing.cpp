// Mixing: det and adj by closed forms (q <= 4) and by the pivoted LU (q > 4), the mixing of an
// upper-triangular R, against brute force and against long-double cofactors of ill-conditioned M.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

#include <Eigen/QR>

#include "drem/regression/mixing.hpp"
#include "reference.hpp"

namespace {

template <typename S>
class Mixing : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Mixing, Scalars);

template <typename S>
using Dyn = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8>;

// Tolerance: a multiple of epsilon times the size of the quantity, |M|_F^k for a k x k minor.
template <typename S>
double tol(const Dyn<S>& m, int power) {
  return 64.0 * m.rows() * dremlib::test::eps<S>() * std::pow(static_cast<double>(m.norm()), power);
}

template <typename S>
void expect_matches_brute_force(const Dyn<S>& m) {
  const auto ref = m.template cast<long double>().eval();
  const long double det_ref = dremlib::test::brute_det(ref);
  const auto adj_ref = dremlib::test::brute_adj(ref);
  const int q = static_cast<int>(m.rows());
  EXPECT_NEAR(static_cast<double>(dremlib::determinant(m)), static_cast<double>(det_ref),
              tol<S>(m, q))
      << "q=" << q;
  const Dyn<S> adj = dremlib::adjugate(m);
  for (int i = 0; i < q; ++i) {
    for (int j = 0; j < q; ++j) {
      EXPECT_NEAR(static_cast<double>(adj(i, j)), static_cast<double>(adj_ref(i, j)),
                  tol<S>(m, q - 1))
          << "q=" << q << " (" << i << "," << j << ")";
    }
  }
}

TYPED_TEST(Mixing, det_and_adj_match_brute_force_for_q_1_to_6_random_and_scaled) {
  using S = TypeParam;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 1; q <= 6; ++q) {
    for (int rep = 0; rep < 20; ++rep) {
      Dyn<S> m(q, q);
      for (int i = 0; i < q; ++i)
        for (int j = 0; j < q; ++j) m(i, j) = S(u(rng));
      const S scale = S(rep % 3 == 0 ? 1e-6 : rep % 3 == 1 ? 1.0 : 1e5);
      m *= scale;
      expect_matches_brute_force<S>(m);
    }
  }
}

TYPED_TEST(Mixing, fixed_size_closed_forms_agree_with_dynamic_path) {
  using S = TypeParam;
  Eigen::Matrix<S, 4, 4> m;
  m << 4, 1, 0, 2, 1, 3, 1, 0, 0, 1, 5, 1, 2, 0, 1, 6;
  const Eigen::Matrix<S, 4, 4> adj = dremlib::adjugate(m);
  const Eigen::Matrix<S, 4, 4> id = adj * m / dremlib::determinant(m);
  EXPECT_TRUE(id.isIdentity(S(100) * Eigen::NumTraits<S>::epsilon()));
  expect_matches_brute_force<S>(Dyn<S>(m));
}

// A runtime-sized q x q with q <= 4 is mixed by the fixed-size closed forms on a copy
// (mix_into): the same Delta and Z as the compile-time-sized mix, and as brute force.
template <typename S, int K>
void expect_runtime_size_mixes_as_fixed(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<S, K, K> fixed;
  Eigen::Matrix<S, K, 1> nf;
  for (int i = 0; i < K; ++i) {
    nf(i) = S(u(rng));
    for (int j = 0; j < K; ++j) fixed(i, j) = S(u(rng));
  }
  const Dyn<S> m = fixed;
  const Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> n = nf;
  Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> z;
  const S delta = dremlib::mix_into(m, n, z);
  const auto want = dremlib::mix(fixed, nf);
  ASSERT_EQ(z.size(), K);
  const double e = 4.0 * dremlib::test::eps<S>();
  EXPECT_NEAR(static_cast<double>(delta), static_cast<double>(want.delta),
              e * std::max(1.0, std::abs(static_cast<double>(want.delta))));
  const auto ref = m.template cast<long double>().eval();
  const long double det_ref = dremlib::test::brute_det(ref);
  const dremlib::test::LVec z_ref = dremlib::test::brute_adj(ref) * n.template cast<long double>();
  EXPECT_NEAR(static_cast<double>(delta), static_cast<double>(det_ref), tol<S>(m, K));
  for (int i = 0; i < K; ++i) {
    EXPECT_NEAR(static_cast<double>(z(i)), static_cast<double>(want.z(i)),
                e * std::max(1.0, std::abs(static_cast<double>(want.z(i)))));
    EXPECT_NEAR(static_cast<double>(z(i)), static_cast<double>(z_ref(i)), 4 * tol<S>(m, K));
  }
}

TYPED_TEST(Mixing, runtime_sized_q_up_to_4_mixes_as_the_fixed_size_closed_forms) {
  using S = TypeParam;
  std::mt19937_64 rng(21);
  for (int rep = 0; rep < 10; ++rep) {
    expect_runtime_size_mixes_as_fixed<S, 1>(rng);
    expect_runtime_size_mixes_as_fixed<S, 2>(rng);
    expect_runtime_size_mixes_as_fixed<S, 3>(rng);
    expect_runtime_size_mixes_as_fixed<S, 4>(rng);
  }
}

// Singular M: rank q-1 gives the nonzero rank-one adjugate, rank q-2 gives zero; both finite
// and equal to the brute-force cofactors, and Z = adj(M) N stays finite.
TYPED_TEST(Mixing, singular_matrices_give_finite_correct_adjugates_for_q_2_to_6) {
  using S = TypeParam;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 2; q <= 6; ++q) {
    for (int drop = 1; drop <= 2 && drop < q; ++drop) {
      Dyn<S> m = Dyn<S>::Zero(q, q);
      for (int r = 0; r < q - drop; ++r) {  // sum of q - drop rank-one terms
        Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> a(q), b(q);
        for (int i = 0; i < q; ++i) {
          a(i) = S(u(rng));
          b(i) = S(u(rng));
        }
        m += a * b.transpose();
      }
      expect_matches_brute_force<S>(m);
      Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> n =
          Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1>::Ones(q);
      const auto mixed = dremlib::mix(m, n);
      EXPECT_TRUE(mixed.z.allFinite());
      EXPECT_TRUE(std::isfinite(mixed.delta));
      const Dyn<S> adj = dremlib::adjugate(m);
      if (drop == 2) {
        EXPECT_LT(static_cast<double>(adj.norm()), tol<S>(m, q - 1));
      }
    }
  }
}

TYPED_TEST(Mixing, mix_gives_z_equal_delta_times_theta) {
  using S = TypeParam;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 1; q <= 6; ++q) {
    Dyn<S> m(q, q);
    Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> theta(q);
    for (int i = 0; i < q; ++i) {
      theta(i) = S(u(rng));
      for (int j = 0; j < q; ++j) m(i, j) = S(u(rng));
    }
    const Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> n = m * theta;
    const auto mixed = dremlib::mix(m, n);
    for (int i = 0; i < q; ++i) {
      EXPECT_NEAR(static_cast<double>(mixed.z(i)), static_cast<double>(mixed.delta * theta(i)),
                  4 * tol<S>(m, q));
    }
  }
}

// q = 5..8 are mixed by the pivoted LU (fixed and runtime size alike): Delta and Z = adj(M) N as
// long-double cofactors give them (test::pivoted_adj: the cofactor expansion of an 8 x 8 takes
// seconds under the sanitizers), for regular, scaled and singular (rank q-1 and q-2) M.
template <typename S, int Q>
void expect_lu_mixing_matches_cofactors(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int rep = 0; rep < 12; ++rep) {
    const int rank = rep % 3 == 0 ? Q : rep % 3 == 1 ? Q - 1 : Q - 2;
    Dyn<S> m = Dyn<S>::Zero(Q, Q);
    for (int r = 0; r < rank; ++r) {
      Eigen::Matrix<S, Q, 1> a, b;
      for (int i = 0; i < Q; ++i) {
        a(i) = S(u(rng));
        b(i) = S(u(rng));
      }
      m += a * b.transpose();
    }
    m *= S(rep % 4 == 0 ? 1e-3 : rep % 4 == 1 ? 1.0 : 30.0);
    Eigen::Matrix<S, Q, 1> n;
    for (int i = 0; i < Q; ++i) n(i) = S(u(rng));
    const auto ref = m.template cast<long double>().eval();
    const long double det_ref = dremlib::test::pivoted_det(ref);
    const auto z_ref = (dremlib::test::pivoted_adj(ref) * n.template cast<long double>()).eval();
    const Eigen::Matrix<S, Q, Q> fixed = m;
    const auto a = dremlib::mix(fixed, n);
    const auto b = dremlib::mix(m, Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1>(n));
    const double scale_z = tol<S>(m, Q - 1) * (1 + static_cast<double>(n.norm()));
    for (const auto* mixed : {&a.delta, &b.delta}) {
      EXPECT_NEAR(static_cast<double>(*mixed), static_cast<double>(det_ref), tol<S>(m, Q))
          << "q " << Q << " rank " << rank;
    }
    for (int i = 0; i < Q; ++i) {
      EXPECT_NEAR(static_cast<double>(a.z(i)), static_cast<double>(z_ref(i)), scale_z) << i;
      EXPECT_NEAR(static_cast<double>(b.z(i)), static_cast<double>(z_ref(i)), scale_z) << i;
    }
  }
}

TYPED_TEST(Mixing, q_5_to_8_mix_by_lu_as_long_double_cofactors_including_singular_matrices) {
  using S = TypeParam;
  std::mt19937_64 rng(23);
  expect_lu_mixing_matches_cofactors<S, 5>(rng);
  expect_lu_mixing_matches_cofactors<S, 6>(rng);
  expect_lu_mixing_matches_cofactors<S, 7>(rng);
  expect_lu_mixing_matches_cofactors<S, 8>(rng);
}

// Ill-conditioned M = U diag(s) V^T (U, V random orthogonal; s in [0.5, 2] but the last, 1/cond,
// or spread geometrically down to 1/cond): Delta and Z from the pivoted LU against cofactors in
// long double (test::pivoted_adj), up to condition 1e12 in double (1e4 in float, whose rounding
// of M alone moves a smaller singular value). A backward-stable factorisation gives Delta to
// about q eps cond relative (the perturbation bound of det), Z no worse.
TYPED_TEST(Mixing, lu_mixing_is_accurate_against_long_double_cofactors_up_to_condition_1e12) {
  using S = TypeParam;
  const double eps = dremlib::test::eps<S>();
  const double wide = std::numeric_limits<double>::epsilon();  // the factorisation's arithmetic
  const double top = std::is_same_v<S, float> ? 1e4 : 1e12;
  std::mt19937_64 rng(31);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> spread(0.5, 2.0);
  for (int q = 5; q <= 8; ++q) {
    for (double cond = 1.0; cond <= top; cond *= 1e3) {
      for (int rep = 0; rep < 6; ++rep) {
        Eigen::MatrixXd x(q, q), y(q, q);
        for (Eigen::Index i = 0; i < x.size(); ++i) {
          x.data()[i] = g(rng);
          y.data()[i] = g(rng);
        }
        const Eigen::MatrixXd uq = x.householderQr().householderQ();
        const Eigen::MatrixXd vq = y.householderQr().householderQ();
        Eigen::VectorXd s(q);
        for (int i = 0; i < q; ++i) {
          s(i) = rep % 2 == 0 ? spread(rng) : std::pow(cond, -0.5 * i / (q - 1));
        }
        s(q - 1) = 1.0 / cond;
        const Dyn<S> m = (uq * s.asDiagonal() * vq.transpose()).cast<S>();
        Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> n(q);
        for (int i = 0; i < q; ++i) n(i) = S(g(rng));
        const auto ref = m.template cast<long double>().eval();
        const long double det_ref = dremlib::test::pivoted_det(ref);
        const dremlib::test::LVec z_ref =
            dremlib::test::pivoted_adj(ref) * n.template cast<long double>();
        const auto mixed = dremlib::mix(m, n);
        const double bound = 4.0 * q * (eps + wide * cond);
        const double det_err =
            std::abs(static_cast<double>(mixed.delta - det_ref) / static_cast<double>(det_ref));
        EXPECT_LT(det_err, bound) << "q " << q << " cond " << cond << " rep " << rep;
        const double z_err = static_cast<double>(
            (mixed.z.template cast<long double>() - z_ref).norm() / z_ref.norm());
        EXPECT_LT(z_err, bound) << "q " << q << " cond " << cond << " rep " << rep;
      }
    }
  }
}

// An upper-triangular R (the square-root extension's form) is mixed without a factorisation:
// Delta = prod R_ii and Z = adj(R) zeta as long-double cofactors give them, with zero pivots
// (rank q-1, q-2) and entries of different sizes; the strict lower part is not read.
TYPED_TEST(Mixing, upper_triangular_mixing_matches_cofactors_including_zero_pivots) {
  using S = TypeParam;
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int q = 1; q <= 8; ++q) {
    for (int rep = 0; rep < 8; ++rep) {
      Dyn<S> r = Dyn<S>::Zero(q, q);
      for (int i = 0; i < q; ++i)
        for (int j = i; j < q; ++j) r(i, j) = S(u(rng) * (rep % 2 == 0 ? 1.0 : std::pow(10.0, i)));
      if (rep % 4 == 2) r(rep % q, rep % q) = S(0);
      if (rep % 4 == 3 && q > 1) r(0, 0) = r(q - 1, q - 1) = S(0);
      Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> zeta(q);
      for (int i = 0; i < q; ++i) zeta(i) = S(u(rng));
      Dyn<S> noisy = r;  // the lower part filled with junk that must not be read
      for (int i = 0; i < q; ++i)
        for (int j = 0; j < i; ++j) noisy(i, j) = S(1e30);
      Eigen::Matrix<S, Eigen::Dynamic, 1, 0, 8, 1> z;
      const S delta = dremlib::mix_upper_triangular(noisy, zeta, z);
      const auto ref = r.template cast<long double>().eval();
      const long double det_ref = dremlib::test::pivoted_det(ref);
      const dremlib::test::LVec z_ref =
          dremlib::test::pivoted_adj(ref) * zeta.template cast<long double>();
      ASSERT_EQ(z.size(), q);
      EXPECT_NEAR(static_cast<double>(delta), static_cast<double>(det_ref), tol<S>(r, q) + 1e-300)
          << "q " << q << " rep " << rep;
      const double scale_z = tol<S>(r, q - 1) * (1 + static_cast<double>(zeta.norm()));
      for (int i = 0; i < q; ++i) {
        EXPECT_NEAR(static_cast<double>(z(i)), static_cast<double>(z_ref(i)), scale_z)
            << "q " << q << " rep " << rep << " i " << i;
      }
      const auto dense = dremlib::mix(r, zeta);  // the same numbers as the general mixing
      EXPECT_NEAR(static_cast<double>(delta), static_cast<double>(dense.delta),
                  tol<S>(r, q) + 1e-300);
    }
  }
}

}  // namespace

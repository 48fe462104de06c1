// drem/baselines/gradient.hpp: the plain gradient estimator on the original regression Y = Phi
// theta (r rows per sample, n unknowns): no extension, no mixing. A baseline for DREM.
//
//   theta' = G theta - g Phi^T (Phi theta - Y),   g > 0        (G = 0: constant parameters)
//
// Phi and Y held over each step at the newest sample's values (as the DREM estimators hold Delta
// and Z), the step is the exact solution of this linear equation, not an Euler step (g |Phi|^2 h
// may be huge). With M = Phi^T Phi = V diag(m_i) V^T and N = Phi^T Y:
//   G = 0:   theta <- theta + W (N - M theta),   W = V diag(g h phi_1(-g m_i h)) V^T,
//            phi_1(z) = expm1(z) / z, so 1 - exp(-g m_i h) = g m_i h phi_1(-g m_i h) is never
//            formed by cancellation and m_i = 0 (no excitation along v_i) leaves that direction
//            alone; one row (r = 1) is the rank-one case W = g h phi_1(-g |phi|^2 h) I on phi^T.
//   G != 0:  [theta; 1] <- exp(X) [theta; 1] with X = [[(G - g M) h, g h N], [0, 0]], by the
//            core's accurate expm1 of the augmented matrix (signal/discretization.hpp), in double.
// Without noise and with constant theta, the error obeys e <- exp(-g M h) e: it never grows, and
// decays along every excited direction. Fixed-size storage; update() neither allocates nor throws;
// a non-finite sample or h <= 0 leaves the state as it was (Estimate::accepted false).
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>

#include "drem/baselines/estimate.hpp"
#include "drem/common.hpp"
#include "drem/estimator/generator.hpp"
#include "drem/signal/discretization.hpp"
#include "drem/signal/phi_functions.hpp"

namespace dremlib::baselines {

template <Real S, int N, int MaxN = N>
struct GradientConfig {
  using Vec = Vector<S, N, MaxN>;
  Generator<S, N, MaxN> generator;  ///< theta' = G theta; constant(n) for constant parameters
  S gain = S(1);                    ///< g > 0
  Vec theta0;                       ///< initial estimate

  GradientConfig() = default;
  explicit GradientConfig(int n) : generator(Generator<S, N, MaxN>::constant(n)) {
    theta0.setZero(n);
  }
  explicit GradientConfig(const Generator<S, N, MaxN>& g) : generator(g) {
    theta0.setZero(g.dim());
  }

  int unknowns() const { return generator.dim(); }

  Problems validate() const {
    Problems p = generator.validate();
    p.check(!(gain > S(0) && std::isfinite(gain)), "gain", "must be finite and > 0");
    p.check(theta0.size() != generator.dim() || !theta0.allFinite(), "theta0",
            "needs one finite entry per generator state");
    return p;
  }
};

template <Real S, int N, int MaxN = N>
class Gradient {
 public:
  using Config = GradientConfig<S, N, MaxN>;
  using Vec = Vector<S, N, MaxN>;
  using Square = Matrix<S, N, N, MaxN, MaxN>;
  using Estimate = baselines::Estimate<S, N, MaxN>;
  static constexpr int Aug = add_sizes(N, 1);
  using AugMatrix = Matrix<double, Aug, Aug, MaxN + 1, MaxN + 1>;

  Gradient() = default;
  explicit Gradient(const Config& cfg)
      : cfg_(cfg), problems_(cfg.validate()), eig_(problems_.ok() ? cfg.unknowns() : 1) {
    reset();
  }

  void reset() {
    if (!problems_.ok()) return;
    const int n = cfg_.unknowns();
    est_.samples = 0;
    est_.accepted = false;
    est_.theta = cfg_.theta0;
    m_.setZero(n, n);
    nv_.setZero(n);
    r_.setZero(n);
    if (!cfg_.generator.is_constant()) g_ = cfg_.generator.matrix().template cast<double>();
  }

  /// One sample: y (r), phi (r x n), held over the step of length h that ends at it.
  template <typename DY, typename DP>
  const Estimate& update(const Eigen::MatrixBase<DY>& y, const Eigen::MatrixBase<DP>& phi, S h) {
    est_.accepted = false;
    if (!problems_.ok() || !y.allFinite() || !phi.allFinite()) return est_;
    if (!(h > S(0) && std::isfinite(h))) return est_;
    Vec& theta = est_.theta;
    const S gh = cfg_.gain * h;
    if (!cfg_.generator.is_constant()) {
      step_with_generator(y, phi, h);
    } else if (phi.rows() == 1) {
      const S e = y(0) - phi.row(0).dot(theta);
      const S norm2 = phi.row(0).squaredNorm();
      theta += (gh * phi1(-gh * norm2) * e) * phi.row(0).transpose();
    } else {
      m_.noalias() = phi.transpose() * phi;
      nv_.noalias() = phi.transpose() * y;
      r_ = nv_;
      r_.noalias() -= m_ * theta;
      eig_.compute(m_);
      const auto& v = eig_.eigenvectors();
      const auto& lam = eig_.eigenvalues();
      nv_.noalias() = v.transpose() * r_;
      for (Eigen::Index i = 0; i < nv_.size(); ++i) {
        nv_(i) *= gh * phi1(-gh * std::max(lam(i), S(0)));
      }
      theta.noalias() += v * nv_;
    }
    ++est_.samples;
    est_.accepted = true;
    return est_;
  }

  const Estimate& estimate() const { return est_; }
  const Vec& theta() const { return est_.theta; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }

 private:
  template <typename DY, typename DP>
  void step_with_generator(const Eigen::MatrixBase<DY>& y, const Eigen::MatrixBase<DP>& phi, S h) {
    const Eigen::Index n = est_.theta.size();
    const double hd = static_cast<double>(h), g = static_cast<double>(cfg_.gain);
    AugMatrix x = AugMatrix::Zero(n + 1, n + 1), e(n + 1, n + 1), t(n + 1, n + 1);
    x.topLeftCorner(n, n).noalias() = -g * hd * (phi.transpose() * phi).template cast<double>();
    x.topLeftCorner(n, n) += g_ * hd;
    x.topRightCorner(n, 1).noalias() = g * hd * (phi.transpose() * y).template cast<double>();
    detail::expm1_matrix(x, e, t);
    const Vector<double, N, MaxN> th = est_.theta.template cast<double>();
    est_.theta = (th + e.topLeftCorner(n, n) * th + e.topRightCorner(n, 1)).template cast<S>();
  }

  Config cfg_;
  Problems problems_;
  Estimate est_;
  Square m_;
  Vec nv_, r_;
  Eigen::SelfAdjointEigenSolver<Square> eig_;
  Matrix<double, N, N, MaxN, MaxN> g_;
};

}  // namespace dremlib::baselines

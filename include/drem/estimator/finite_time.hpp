// drem/estimator/finite_time.hpp: finite-time DREM estimators, for constant theta ([Pyrkin2023]
// eqs. 9-10) and for theta from a known generator theta' = G theta ([Dang2021] Statement 2).
// Tags: docs/references.md.
//
// Both are one algorithm, in a form that needs no division until the end (the xi-form):
//   xi' = (G - k I) xi + k Z / Delta,  xi(0) = 0,      w' = -k w,  w(0) = 1,
//   k = gamma Delta^2 (or the normalised gamma (Delta/s)^2; any k >= 0 keeps what follows).
// Then xi(t) = (1 - w(t)) theta(t) for all t, with no excitation assumption (e = xi - (1 - w) theta
// obeys e' = (G - k I) e, e(0) = 0), and with the prior
// p(t) = exp(G t) theta0 the estimate is the clipped blend
//   theta_hat = (xi + (w - wc) p) / (1 - wc),   wc = min(w, rho),
// which equals theta exactly once w < rho, and for G = 0 is the paper's
//   (l - l(0) wc) / (1 - wc) with the gradient l = xi + w l(0).
// rho in (0, 1]; rho = 1 divides by 1 - w from the first excited sample (the paper's Statement 2,
// exact without noise; with noise a small 1 - w amplifies it).
//
// Exact sampled step to the newest sample (Delta, Z held over the step, E = exp(G h)):
//   xi <- c E xi + b Z,   w <- c w,   p <- E p,   c = exp(-k h), b = (1 - c) / Delta,
// which keeps xi_k = (1 - w_k) theta(t_k) at every sample by induction. Elements joined by G must
// share a gain (validate() checks), so that c commutes with E.
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/estimator/exact_step.hpp"
#include "drem/estimator/generator.hpp"
#include "drem/signal/compensated.hpp"

namespace dremlib {

template <Real S, int Q, int MaxQ = Q>
struct FiniteTimeConfig {
  using Vec = Vector<S, Q, MaxQ>;
  Generator<S, Q, MaxQ> generator;  ///< default: q constants
  Vec gamma;                        ///< gain per element, > 0, equal within a generator block
  Vec theta0;                       ///< prior theta(t0) (the paper: 0)
  S rho = S(0.9);                   ///< clip threshold in (0, 1]
  GainScaling<S> scaling;

  FiniteTimeConfig() = default;
  /// q constant parameters with one gain.
  explicit FiniteTimeConfig(int q, S g = S(1))
      : FiniteTimeConfig(Generator<S, Q, MaxQ>::constant(q), g) {}
  /// Parameters from a generator, one gain.
  explicit FiniteTimeConfig(const Generator<S, Q, MaxQ>& gen, S g = S(1)) : generator(gen) {
    gamma.setConstant(gen.dim(), g);
    theta0.setZero(gen.dim());
  }

  Problems validate() const {
    Problems p = generator.validate();
    const Eigen::Index q = generator.dim();
    p.check(gamma.size() != q, "gamma", "needs one gain per generator state");
    if (!p.ok()) return p;
    check_gains(p, gamma, theta0, scaling);
    p.check(!(rho > S(0) && rho <= S(1)), "rho", "must lie in (0, 1]");
    if (!p.ok()) return p;
    bool shared = true;
    for (int k = 0; k < generator.blocks(); ++k) {
      const auto& b = generator.block(k);
      for (int i = 1; i < b.dim; ++i) shared = shared && gamma(b.offset + i) == gamma(b.offset);
    }
    p.check(!shared, "gamma", "elements of one generator block must share a gain");
    return p;
  }
};

template <Real S, int Q, int MaxQ = Q>
class FiniteTime {
 public:
  using Config = FiniteTimeConfig<S, Q, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  static constexpr int max_block = MaxQ;  // the largest generator block

  FiniteTime() = default;
  explicit FiniteTime(const Config& cfg) : cfg_(cfg), problems_(cfg.validate()) {
    const Eigen::Index q = cfg_.generator.dim();
    e_.setIdentity(q, q);
    reset();
  }

  void reset() {
    const Eigen::Index q = cfg_.generator.dim();
    meter_ = ExcitationMeter<S>(cfg_.scaling);
    xi_.set(Vec::Zero(q));
    w_.setOnes(q);
    one_minus_w_.setZero(q);
    prior_ = cfg_.theta0;
    theta_ = cfg_.theta0;
  }

  /// One step of length h to the newest (Delta, Z). A non-finite input or h <= 0 leaves the state
  /// as it was and returns false (so does an estimator whose configuration is invalid).
  template <typename DZ>
  bool update(S delta, const Eigen::MatrixBase<DZ>& z, S h) {
    if (!problems_.ok() || !admissible(delta, z, h)) return false;
    const S scale = meter_.observe(delta, h);
    const bool moving = !cfg_.generator.is_constant();
    if (moving) {
      if (h != h_) {
        h_ = h;
        cfg_.generator.transition(h, e_);
      }
      // xi <- e^{G h} xi (the compensated sum enters the generator whole), prior <-
      // e^{G h} prior. e^{G h} is block diagonal, one block per generator block: the products
      // are taken block by block.
      const auto& gen = cfg_.generator;
      for (int k = 0; k < gen.blocks(); ++k) {
        const int o = gen.block(k).offset, d = gen.block(k).dim;
        S x[max_block], p[max_block];
        for (int j = 0; j < d; ++j) {
          x[j] = xi_.sum_at(o + j);
          p[j] = prior_(o + j);
        }
        for (int i = 0; i < d; ++i) {
          S sx = S(0), sp = S(0);
          for (int j = 0; j < d; ++j) {
            sx += e_(o + i, o + j) * x[j];
            sp += e_(o + i, o + j) * p[j];
          }
          xi_.set_at(o + i, sx);
          prior_(o + i) = sp;
        }
      }
    }
    ScalarStep<S> st;
    const Vec& xi = xi_.value();
    for (Eigen::Index i = 0; i < xi.size(); ++i) {
      if (i == 0 || cfg_.gamma(i) != cfg_.gamma(i - 1))
        st = exact_step(cfg_.gamma(i), delta, scale, h);
      // xi <- c xi + b Z as the increment b Z - (1 - c) xi added to the compensated xi: a slow
      // gain (k h ~ 1e-3) would otherwise stall xi within eps / (k h) of its value.
      xi_.add_at(i, st.b * z(i) - st.one_minus_c * xi(i));
      // 1 - w is carried by the same recursion as xi / theta, m <- c m + (1 - c) with 1 - c
      // accurate, so that xi / (1 - w) stays exact in float even when each step moves w by
      // less than its rounding (1 - w formed from the product of rounded c's does not).
      one_minus_w_(i) = st.c * one_minus_w_(i) + st.one_minus_c;
      w_(i) *= st.c;
    }
    for (Eigen::Index i = 0; i < xi.size(); ++i) {
      if (w_(i) < cfg_.rho) {
        theta_(i) = xi(i) / one_minus_w_(i);
      } else if (cfg_.rho < S(1)) {
        theta_(i) = (xi(i) + (w_(i) - cfg_.rho) * prior_(i)) / (S(1) - cfg_.rho);
      } else {
        theta_(i) = prior_(i);  // rho = 1 and nothing learned yet (w = 1)
      }
    }
    return true;
  }

  /// The estimate (exact once converged(), a blend from the prior before).
  const Vec& theta() const { return theta_; }
  /// xi = (1 - w) theta, the state the exactness rests on.
  const Vec& xi() const { return xi_.value(); }
  const Vec& w() const { return w_; }
  /// 1 - w, accumulated by xi's own recursion (no cancellation).
  const Vec& one_minus_w() const { return one_minus_w_; }
  /// The prior carried along the generator, exp(G t) theta0.
  const Vec& prior() const { return prior_; }
  /// Element i is exact (w_i < rho, or w_i < 1 when rho = 1).
  bool converged(Eigen::Index i) const { return cfg_.rho < S(1) ? w_(i) < cfg_.rho : w_(i) < S(1); }
  bool converged() const {
    for (Eigen::Index i = 0; i < w_.size(); ++i) {
      if (!converged(i)) return false;
    }
    return w_.size() > 0;
  }
  S max_w() const { return w_.size() ? w_.maxCoeff() : S(1); }
  const ExcitationMeter<S>& excitation() const { return meter_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  Problems problems_;
  ExcitationMeter<S> meter_;
  S h_ = S(-1);
  Square e_;
  Compensated<Vec> xi_;
  Vec w_, one_minus_w_, prior_, theta_;
};

}  // namespace dremlib

// drem/estimator/gradient.hpp: the DREM gradient estimator on Z_i = Delta theta_i.
//
//   th_i' = gamma_i Delta (Z_i - Delta th_i)          ([Korotina2020] eq. 15; constant theta)
//
// stepped exactly for Delta, Z held over each step (exact_step.hpp) from the newest sample:
//   th_i <- c_i th_i + b_i Z_i,  c_i = exp(-gamma_i Delta^2 h).
// Without noise the error of each element is its initial error times exp(-gamma_i int Delta^2):
// monotone, element by element, at every sample. With `scaling.normalized`, Delta is measured
// against its running peak and the gain no longer depends on the scale of Delta.
#pragma once

#include "drem/common.hpp"
#include "drem/estimator/exact_step.hpp"

namespace dremlib {

template <Real S, int Q, int MaxQ = Q>
struct GradientConfig {
  using Vec = Vector<S, Q, MaxQ>;
  Vec gamma;   ///< gain per element, > 0
  Vec theta0;  ///< initial estimate
  GainScaling<S> scaling;

  GradientConfig() = default;
  explicit GradientConfig(Eigen::Index q, S g = S(1)) {
    gamma.setConstant(q, g);
    theta0.setZero(q);
  }

  Problems validate() const {
    Problems p;
    check_gains(p, gamma, theta0, scaling);
    return p;
  }
};

template <Real S, int Q, int MaxQ = Q>
class Gradient {
 public:
  using Config = GradientConfig<S, Q, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;

  Gradient() = default;
  explicit Gradient(const Config& cfg) : cfg_(cfg), problems_(cfg.validate()) { reset(); }

  void reset() {
    meter_ = ExcitationMeter<S>(cfg_.scaling);
    theta_ = cfg_.theta0;
    w_.setOnes(cfg_.gamma.size());
  }

  /// One step of length h to the newest (Delta, Z). A non-finite input or h <= 0 leaves the state
  /// as it was and returns false (so does an estimator whose configuration is invalid).
  template <typename DZ>
  bool update(S delta, const Eigen::MatrixBase<DZ>& z, S h) {
    if (!problems_.ok() || !admissible(delta, z, h)) return false;
    const S scale = meter_.observe(delta, h);
    ScalarStep<S> st;
    for (Eigen::Index i = 0; i < theta_.size(); ++i) {
      if (i == 0 || cfg_.gamma(i) != cfg_.gamma(i - 1))
        st = exact_step(cfg_.gamma(i), delta, scale, h);
      theta_(i) = st.c * theta_(i) + st.b * z(i);
      w_(i) *= st.c;
    }
    return true;
  }

  const Vec& theta() const { return theta_; }
  /// w_i = exp(-gamma_i int (Delta/s)^2): the share of the initial error still left.
  const Vec& w() const { return w_; }
  const ExcitationMeter<S>& excitation() const { return meter_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }

 private:
  Config cfg_;
  Problems problems_;
  ExcitationMeter<S> meter_;
  Vec theta_, w_;
};

}  // namespace dremlib

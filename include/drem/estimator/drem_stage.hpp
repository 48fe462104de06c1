// drem/estimator/drem_stage.hpp: a DREM stage, everything after the filter bank: from a stacked
// regression, sample by sample, to finite-time estimates of Q constant unknowns (Q = 3 by
// default). Both stages of the PMSM model ([Pyrkin2023]) are one, and so is the mechanical model.
//
// Input at every sample t_k: a stacked regression Y_k = Phi_k eta, Phi_k r x Q (r rows from the
// filter bank, already multiplied by the paper's mu(t)), Y_k r x 1 ([Pyrkin2023] eqs. 6 and 13, in
// drem's column convention: the paper's Phi is our Phi^T).
//
// Extension (estimator/extension.hpp; eq. 7, or a least-squares-like accumulation,
// [Korotina2020] eq. 13; Extension::none, the stack mixed as it is, is the timevarying model's):
//   normal_equations:  M = Phi^T Phi,  N = Phi^T Y                       (the paper, eq. 7)
//   kreisselmeier:     M' = -a M + Phi^T Phi,  N' = -a N + Phi^T Y,  M(0) = N(0) = 0
//                      (products held first-order between samples, so M eta = N stays exact
//                      at every sample; a = 0 integrates: M / t is the least-squares matrix)
// Mixing (eq. 8):       Delta = det M,  Z = adj(M) N = Delta eta        (closed-form cofactors)
// or, `equilibrated`, the mixing of D M D, D N with D = diag(M_ii^{-1/2}), mapped back
// (regression/mixing.hpp, mix_equilibrated): Delta = det M / prod M_ii in [0, 1] measures how far
// the regressors are from collinear, and float keeps the weakly excited unknowns
// (1/(p+beta)^2[1] is 1e-4 where p^2/(p+beta)^2[theta] is 1e-2).
// Finite-time estimator (eqs. 9-10) in the xi-form of estimator/finite_time.hpp with
// gain k = gamma Delta^2, or gamma (Delta / s)^2 with s the running peak of |Delta| (normalised),
// and the clip rho; exact as soon as w < rho when the regression is exact. With the accumulated
// extension and a large normalised gain the estimate follows the least-squares solution
// M^-1 N of all the data so far within a few 1/gamma.
//
// The interface a stage offers its model is the concept StackedRegressionEstimator below.
#pragma once

#include <cmath>
#include <concepts>
#include <optional>

#include <Eigen/Cholesky>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/estimator/extension.hpp"
#include "drem/estimator/finite_time.hpp"
#include "drem/estimator/refine.hpp"
#include "drem/regression/kreisselmeier.hpp"
#include "drem/regression/mixing.hpp"
#include "drem/regression/regression.hpp"

namespace dremlib {

/// Settings of one stage after its filter bank: data gate, extension, mixing, estimator. The
/// defaults are the ones that work without tuning (docs/pmsm.md): the accumulated extension,
/// equilibrated mixing, a normalised gain of 500; the paper's settings are in each model's paper().
template <Real S, int Q = 3>
struct DremSettings {
  using Theta = Vector<S, Q>;

  /// mu(t) = 0 before the start, mu after ([Pyrkin2023]: mu_1 = 2000, mu_2 = 5000). With a
  /// normalised gain or equilibrated mixing the value of mu does not matter.
  S mu = S(1);
  /// Start [s after the stage's first sample]: data enter the estimator from then on (mu = 0
  /// before). nullopt: automatic, settle_time_constants time constants of the slowest filter.
  std::optional<S> start;
  /// Filter time constants the automatic start waits (the initial-condition transient of a lag
  /// 1/(p+l) decays as e^{-l t}: 15 constants leave 3e-7 of it; of (p+l)^-2, (1 + l t) e^{-l t},
  /// 5e-6).
  S settle_time_constants = S(15);
  Extension extension = Extension::kreisselmeier;
  S forgetting = S(0);       ///< Kreisselmeier rate a [1/s], >= 0 (0: no forgetting)
  bool equilibrated = true;  ///< mix D M D, D N with D = diag(M_ii^-1/2) (the paper: false)
  S gamma = S(500);          ///< gain of the finite-time estimator, > 0 (the paper: 5)
  S rho = S(0.9);            ///< clip in (0, 1]
  GainScaling<S> scaling{true, S(0)};  ///< normalised by the peak |Delta| (the paper: not)
  Theta prior = Theta::Zero();         ///< the estimate before the data decide it (the paper: 0)
  /// Once converged, report the extension's least-squares solution Z / Delta = M^-1 N (rls,
  /// estimator/refine.hpp; needs the accumulated extension) or the finite-time estimate (none,
  /// the default: on the noise-free PMSM drives rls leaves stage 1 3.8e-5 off in float against
  /// 9e-6, and 3.7e-5 against 3e-5 on the 10 Ohm motor in double; docs/pmsm.md).
  Refine refine = Refine::none;

  /// Problems named by field: "mu", "start", "settle_time_constants", "extension", "forgetting",
  /// "gamma", "rho", "peak_decay", "prior".
  Problems validate() const {
    Problems p;
    p.check(!(std::isfinite(mu) && mu > S(0)), "mu", "must be finite and > 0");
    p.check(start.has_value() && !(std::isfinite(*start) && *start >= S(0)), "start",
            "must be finite and >= 0 [s] (leave unset for the automatic start)");
    p.check(!(std::isfinite(settle_time_constants) && settle_time_constants >= S(0)),
            "settle_time_constants", "must be finite and >= 0");
    p.check(extension != Extension::normal_equations && extension != Extension::kreisselmeier,
            "extension", "must be normal_equations or kreisselmeier");
    p.check(!(std::isfinite(forgetting) && forgetting >= S(0)), "forgetting",
            "must be finite and >= 0 [1/s]");
    p.check(!(std::isfinite(gamma) && gamma > S(0)), "gamma", "must be finite and > 0");
    p.check(!(rho > S(0) && rho <= S(1)), "rho", "must lie in (0, 1]");
    p.check(!(std::isfinite(scaling.peak_decay) && scaling.peak_decay >= S(0)), "peak_decay",
            "must be finite and >= 0 [1/s]");
    p.check(!prior.allFinite(), "prior", "the prior must be finite");
    if (!p.check(refine != Refine::none && refine != Refine::rls, "refine",
                 "must be none or rls")) {
      p.check(refine == Refine::rls && extension != Extension::kreisselmeier, "refine",
              "rls is the least squares of the accumulated extension: it needs extension = "
              "kreisselmeier (or refine = none)");
    }
    return p;
  }

  /// The same settings for a regression of Q2 unknowns with the prior `prior2` (a model whose
  /// richer variant estimates more unknowns from the same keys).
  template <int Q2>
  DremSettings<S, Q2> with_prior(const Vector<S, Q2>& prior2) const {
    DremSettings<S, Q2> s;
    s.mu = mu;
    s.start = start;
    s.settle_time_constants = settle_time_constants;
    s.extension = extension;
    s.forgetting = forgetting;
    s.equilibrated = equilibrated;
    s.gamma = gamma;
    s.rho = rho;
    s.scaling = scaling;
    s.prior = prior2;
    s.refine = refine;
    return s;
  }

  /// The start time for a bank whose slowest pole is `slowest` [rad/s].
  S start_time(S slowest) const {
    if (start) return *start;
    return slowest > S(0) ? settle_time_constants / slowest : S(0);
  }

  FiniteTimeConfig<S, Q> finite_time() const {
    FiniteTimeConfig<S, Q> c(Q, gamma);
    c.theta0 = prior;
    c.rho = rho;
    c.scaling = scaling;
    return c;
  }
};

/// The equilibrated inverse of a stage's square regression M (in double): D = diag(M_ii^-1/2)
/// (0 where M_ii = 0) and (D M D)^-1, whose diagonal is each regressor's variance inflation:
/// 1 for orthogonal regressors, 1 / (1 - R_i^2) in general, R_i the multiple correlation of
/// regressor i with the others. The models' identified() flags are built on it.
template <int Q>
struct Inflation {
  Vector<double, Q> d;
  Matrix<double, Q, Q> inverse;  ///< (D M D)^-1
  /// Regressor i carries data (M_ii > 0) and is not collinear with the others (its inflation
  /// finite, positive and below `max`).
  bool below(int i, double max) const {
    const double vif = inverse(i, i);
    return d(i) > 0.0 && std::isfinite(vif) && vif > 0.0 && vif < max;
  }
};

template <Real S, int Q>
Inflation<Q> inflation(const Matrix<S, Q, Q>& m) {
  const Matrix<double, Q, Q> c = m.template cast<double>();
  Inflation<Q> out;
  for (int i = 0; i < Q; ++i) out.d(i) = c(i, i) > 0.0 ? 1.0 / std::sqrt(c(i, i)) : 0.0;
  const Matrix<double, Q, Q> e = out.d.asDiagonal() * c * out.d.asDiagonal();
  out.inverse = Eigen::LDLT<Matrix<double, Q, Q>>(e).solve(Matrix<double, Q, Q>::Identity());
  return out;
}

/// The interface of a stage to its model: the stacked regression phi theta = y of the first
/// sample (first) and of each later one with the step h from the one before (step, false when the
/// estimator refused the step and kept its state), the estimate theta with the largest w of the
/// finite-time estimator, Delta of the newest sample, whether every unknown has converged, and how
/// many steps were refused.
template <typename T>
concept StackedRegressionEstimator = requires(T& stage, const T& c, const typename T::Rows& phi,
                                              const typename T::Column& y, typename T::Scalar h) {
  stage.reset();
  stage.first(phi, y);
  { stage.step(phi, y, h) } -> std::same_as<bool>;
  { c.theta() } -> std::convertible_to<const typename T::Theta&>;
  { c.w() } -> std::convertible_to<typename T::Scalar>;
  { c.delta() } -> std::convertible_to<typename T::Scalar>;
  { c.converged() } -> std::convertible_to<bool>;
  { c.skipped() } -> std::convertible_to<long>;
};

/// Extension, mixing and the finite-time estimator on a stacked regression of up to MaxRows rows
/// and Q unknowns.
template <Real S, int MaxRows, int Q = 3>
class DremStage {
 public:
  using Scalar = S;
  using Theta = Vector<S, Q>;
  using Square = Matrix<S, Q, Q>;
  /// The stacked regression of one sample: Phi (r x Q) and Y (r x 1), r <= MaxRows.
  using Rows = Matrix<S, Eigen::Dynamic, Q, MaxRows, Q>;
  using Column = Vector<S, Eigen::Dynamic, MaxRows>;

  DremStage() = default;
  /// Settings that validate() accepts (the model that builds the stage has checked them).
  explicit DremStage(const DremSettings<S, Q>& s)
      : extension_(s.extension),
        equilibrated_(s.equilibrated),
        kreisselmeier_(s.forgetting, Hold::first_order),
        ft_(s.finite_time()),
        refine_(s.refine == Refine::rls && s.extension == Extension::kreisselmeier) {
    DREM_ASSERT(s.validate().ok());
    reset();
  }

  void reset() {
    ft_.reset();
    m_.setZero();
    n_.setZero();
    delta_ = S(0);
    z_.setZero();
    skipped_ = 0;
    refined_ = false;
  }

  /// The regression of the first sample (the extension starts from zero).
  template <typename DP, typename DY>
  void first(const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y) {
    if (extension_ == Extension::kreisselmeier) {
      kreisselmeier_.reset(phi, y);
    } else {
      form(phi, y);
    }
    mix_now();
  }

  /// Advances by h to the regression (phi, y) of the new sample. Returns false when the
  /// estimator refused the step (a non-finite Delta or Z, e.g. an overflow): its state is kept.
  template <typename DP, typename DY>
  bool step(const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y, S h) {
    if (extension_ == Extension::kreisselmeier) {
      const auto& sq = kreisselmeier_.step(phi, y, h);
      m_ = sq.m;
      n_ = sq.n;
    } else {
      form(phi, y);
    }
    mix_now();
    const bool ok = ft_.update(delta_, z_, h);
    if (!ok) ++skipped_;
    refined_ = false;
    if (refine_ && ft_.converged() && delta_ != S(0)) {
      ls_ = z_ / delta_;  // M^-1 N, the least squares of every sample so far
      refined_ = ls_.allFinite();
    }
    return ok;
  }

  /// The estimate: the least-squares solution once refined, the finite-time estimate before.
  const Theta& theta() const { return refined_ ? ls_ : ft_.theta(); }
  /// theta() is the extension's least-squares solution (refine = rls, converged, Delta != 0).
  bool refined() const { return refined_; }
  S w() const { return ft_.max_w(); }
  const Theta& w_all() const { return ft_.w(); }
  bool converged() const { return ft_.converged(); }
  S delta() const { return delta_; }
  const Theta& z() const { return z_; }
  /// The square regression M eta = N of the newest sample (before any equilibration).
  const Square& m() const { return m_; }
  const Theta& n() const { return n_; }
  /// Steps the finite-time estimator refused (non-finite Delta or Z).
  long skipped() const { return skipped_; }
  const FiniteTime<S, Q>& estimator() const { return ft_; }

 private:
  template <typename DP, typename DY>
  void form(const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y) {
    const auto sq = normal_equations(phi, y);
    m_ = sq.m;
    n_ = sq.n;
  }
  void mix_now() {
    const auto mixed = equilibrated_ ? mix_equilibrated(m_, n_) : mix(m_, n_);
    delta_ = mixed.delta;
    z_ = mixed.z;
  }

  Extension extension_ = Extension::normal_equations;
  bool equilibrated_ = false;
  Kreisselmeier<S, Q> kreisselmeier_;
  FiniteTime<S, Q> ft_;
  Square m_ = Square::Zero();
  Theta n_ = Theta::Zero();
  S delta_ = S(0);
  Theta z_ = Theta::Zero();
  long skipped_ = 0;
  // Last, so that the members above keep their offsets (Eigen's reductions over the dynamic-row
  // stacks start at the data's alignment, and the tests hold float results to their rounding).
  Theta ls_ = Theta::Zero();
  bool refine_ = false, refined_ = false;
};

static_assert(StackedRegressionEstimator<DremStage<double, 4>>);
static_assert(StackedRegressionEstimator<DremStage<float, 8>>);

}  // namespace dremlib

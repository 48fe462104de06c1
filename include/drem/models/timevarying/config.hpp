// drem/models/timevarying/config.hpp: configuration of the time-varying-parameter model
// ([Dang2021]; tags: docs/references.md).
//
// The model ([Dang2021] eqs. (1), (2) and the Corollary of Statement 1):
//
//   y' = sum_k a_k(t) f_k(t),   k = 1..K,
//
// y measured, each regressor f_k a known function of measured signals (the paper: a(t) f(y) +
// b(t) u), each a_k(t) the output of a known generator a_k = e_1^T theta_k, theta_k' = G_k theta_k:
//   polynomial of degree d (dim d + 1), theta_k = (a, a', ..., a^(d)): the paper's eq. (7);
//   sinusoid of known omega, a = c0 + c1 sin(omega t) + c2 cos(omega t): theta_k = (a, a', a'')
//     (without offset (a, a'));
//   exponential of known rate, a = c0 + c1 e^(rate t): theta_k = (a, a') (without offset (a)).
// theta = (theta_1, ..., theta_K) has q = sum_k dim_k entries. With `initial_error` one more
// constant unknown is appended, the error e(0) of the filters' initial state (the paper's
// Remark 2): the unknowns are then q + 1.
//
// Settings: the filter constants, how the stack is made square
// (the paper's instantaneous mixing, or the Kreisselmeier extension along the generator), the
// gain and its normalisation, and the clip threshold rho. The defaults were chosen by measurement
// (docs/timevarying.md); Settings::paper() is the paper's: lambdas 1..q, instantaneous
// mixing, gamma = 1000 on the raw Delta, rho = 1 (divide by 1 - w as soon as w < 1:
// w only falls to 0.956 in the Nomoto example).
//
// validate() names every problem by field: key "lambdas" in the scope "estimator" (the member
// Config::estimator), key "omega" in the scope "parameter.1" (Config::parameter[1]), "parameter"
// for the list itself.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>

#include "drem/common.hpp"
#include "drem/estimator/extension.hpp"
#include "drem/estimator/generator.hpp"
#include "drem/estimator/refine.hpp"
#include "drem/signal/hold.hpp"

namespace dremlib::timevarying {

/// Compile-time capacities: storage is fixed, sizes are chosen at run time up to these.
inline constexpr int max_parameters = 4;             ///< K: time-varying parameters a_k
inline constexpr int max_states = 8;                 ///< q: generator states in all
inline constexpr int max_unknowns = max_states + 1;  ///< q, and e(0) with initial_error
inline constexpr int max_banks = max_unknowns;       ///< filter constants (stacked rows)

/// One time-varying parameter a_k(t): its generator and the hold of its regressor f_k.
template <Real S>
struct Parameter {
  GeneratorKind generator = GeneratorKind::polynomial;
  int degree = 0;                                 ///< polynomial: degree d >= 0
  S omega = std::numeric_limits<S>::quiet_NaN();  ///< sinusoid: frequency [rad/s], required
  S rate = std::numeric_limits<S>::quiet_NaN();   ///< exponential: rate [1/s], required
  bool with_offset = true;                        ///< sinusoid, exponential: add a constant
  Hold hold = Hold::first_order;                  ///< how f_k is taken between samples

  static Parameter polynomial(int degree, Hold hold = Hold::first_order) {
    Parameter p;
    p.generator = GeneratorKind::polynomial;
    p.degree = degree;
    p.hold = hold;
    return p;
  }
  static Parameter sinusoid(S omega, bool with_offset = true, Hold hold = Hold::first_order) {
    Parameter p;
    p.generator = GeneratorKind::sinusoid;
    p.omega = omega;
    p.with_offset = with_offset;
    p.hold = hold;
    return p;
  }
  static Parameter exponential(S rate, bool with_offset = true, Hold hold = Hold::first_order) {
    Parameter p;
    p.generator = GeneratorKind::exponential;
    p.rate = rate;
    p.with_offset = with_offset;
    p.hold = hold;
    return p;
  }

  /// Number of generator states (the parameter and the derivatives estimated with it).
  int dim() const {
    switch (generator) {
      case GeneratorKind::polynomial:
        return degree + 1;
      case GeneratorKind::sinusoid:
        return with_offset ? 3 : 2;
      case GeneratorKind::exponential:
        return with_offset ? 2 : 1;
    }
    return 0;
  }
};

/// How the gain is made independent of the scale of Delta (when Settings::normalized):
/// - energy: k = gamma Delta^2 / E, E = int_0^t Delta^2 up to and including this sample. With
///   gamma = 1 the estimate is the Delta^2-weighted mean of the instantaneous solutions carried
///   along the generator, as the paper's small raw gain gives, but whatever the scale of Delta;
///   gamma > 1 forgets old data as (E(s) / E(t))^(gamma - 1). The first, poorly excited samples
///   weigh Delta^2 / E: nothing once Delta has grown.
/// - peak: k = gamma (Delta / peak|Delta|)^2 (the core's GainScaling). While |Delta| still grows
///   it is its own peak, so the first samples, whose Z / Delta is least accurate, get the full
///   gain gamma (measured in docs/timevarying.md: it fails unless gamma is large).
enum class Normalization { energy, peak };

/// How the stacked regression Y = Phi theta (r x q) is made square before mixing: the core's
/// Extension (estimator/extension.hpp), every value of it, in this model:
/// - none: the paper's; with r = q, Phi itself (Cramer's rule), with r > q, Phi^T Phi;
/// - normal_equations: Phi^T Phi, Phi^T Y of the sample, also with r = q;
/// - kreisselmeier: the equations of all past samples carried along the generator,
///     M_k = e^(-alpha h) F^T M_(k-1) F + h Phi_k^T Phi_k,
///     N_k = e^(-alpha h) F^T N_(k-1)   + h Phi_k^T Y_k,       F = exp(-G h).
///   Each term is an exact equation in theta(t_k), because theta(t_j) = exp(G (t_j - t_k))
///   theta(t_k); so M_k theta(t_k) = N_k holds exactly at every sample, and Z / Delta is the
///   least-squares solution over all samples so far (forgotten at rate alpha). The estimator
///   keeps it in square-root form, R theta(t_k) = zeta with R^T R = M_k
///   (regression/square_root_kreisselmeier.hpp), so that float carries cond(R), not cond(M) =
///   cond(R)^2.
using dremlib::Extension;
using dremlib::Refine;

/// The estimator's settings: the [estimator] table of the drem command.
template <Real S>
struct Settings {
  /// Filter constants l_i > 0, distinct, at least as many as unknowns; lambda_count = 0 means
  /// 1, 2, ..., (number of unknowns). Without extension, exactly that many constants give a square
  /// stack mixed directly (Cramer's rule, the paper); more go through Phi^T Phi.
  std::array<S, max_banks> lambdas{};
  int lambda_count = 0;
  Extension extension = Extension::kreisselmeier;
  S forgetting = S(0);        ///< alpha [1/s] of the Kreisselmeier extension, >= 0
  bool initial_error = true;  ///< estimate e(0), the filters' initial error (paper's Remark 2)
  S gamma = S(1);             ///< gain (> 0); energy-normalised, the weight of new data
  S rho = S(0.5);             ///< clip threshold in (0, 1]: exact once w < rho (rho = 1: w < 1)
  bool normalized = true;     ///< a scale-free gain (see Normalization) instead of gamma Delta^2
  Normalization normalization = Normalization::energy;
  S peak_decay = S(0);  ///< peak normalisation: rate [1/s] at which the peak is forgotten
  /// Prior of the parameters' states theta(t0) (the estimate before the data decide it);
  /// prior_count = 0 means zeros, otherwise it must equal q.
  std::array<S, max_states> prior{};
  int prior_count = 0;
  /// What is reported once the estimate is certified (estimator/refine.hpp): rls, the
  /// least-squares solution of the Kreisselmeier extension (needs it), or none.
  Refine refine = Refine::rls;
  /// Length of the blocks the error bars cut the record into [s] (estimator/block_covariance.hpp);
  /// 0: automatic, sd_block_time_constants / (the smallest filter constant), an eighth of the
  /// slowest filter's time constant, with sd_lags = 8 earlier blocks: the residuals' correlation
  /// over one time constant is taken in (measured in docs/timevarying.md).
  S sd_block = S(0);
  S sd_block_time_constants = S(0.125);
  int sd_lags = 8;  ///< earlier blocks whose scores enter with Bartlett weights (0 .. 8)

  /// The paper's settings ([Dang2021], the Nomoto example): lambdas 1..q, instantaneous
  /// mixing by Cramer's rule, z(0) = y(0) taken as exact, gamma = 1000 on the raw Delta, rho = 1.
  static Settings paper() {
    Settings s;
    s.extension = Extension::none;
    s.initial_error = false;
    s.gamma = S(1000);
    s.rho = S(1);
    s.normalized = false;
    s.refine = Refine::none;
    return s;
  }

  Settings& set_lambdas(std::initializer_list<S> ls) {
    lambda_count = static_cast<int>(ls.size());
    int i = 0;
    for (S l : ls) {
      if (i < max_banks) lambdas[static_cast<std::size_t>(i)] = l;
      ++i;
    }
    return *this;
  }
  Settings& set_prior(std::initializer_list<S> th) {
    prior_count = static_cast<int>(th.size());
    int i = 0;
    for (S v : th) {
      if (i < max_states) prior[static_cast<std::size_t>(i)] = v;
      ++i;
    }
    return *this;
  }
  [[deprecated("use set_prior")]] Settings& set_theta0(std::initializer_list<S> th) {
    return set_prior(th);
  }
};

namespace detail {
// Static scope strings for the problems of parameter k (Config::parameter[k]).
inline constexpr const char* parameter_scope[max_parameters] = {"parameter.0", "parameter.1",
                                                                "parameter.2", "parameter.3"};
}  // namespace detail

template <Real S>
struct Config {
  /// The parameters a_1 .. a_K, in the order of the Sample's regressors f_k.
  std::array<Parameter<S>, max_parameters> parameter{};
  int parameters = 0;  ///< K
  /// How y is taken between samples (first order: y is smooth).
  Hold output_hold = Hold::first_order;
  Settings<S> estimator{};

  /// Appends a parameter (more than max_parameters is reported by validate()).
  Config& add(const Parameter<S>& p) {
    if (parameters >= 0 && parameters < max_parameters) {
      parameter[static_cast<std::size_t>(parameters)] = p;
    }
    ++parameters;
    return *this;
  }

  /// The paper's example: y' = a(t) y|y| + b(t) u with a, b linear in t (Sample f = {y|y|, u}),
  /// with the paper's settings.
  static Config paper() {
    Config c;
    c.add(Parameter<S>::polynomial(1)).add(Parameter<S>::polynomial(1));
    c.estimator = Settings<S>::paper();
    return c;
  }

  /// q, the parameters' generator states; 0 when the parameters are invalid.
  int states() const {
    if (parameters < 1 || parameters > max_parameters) return 0;
    int q = 0;
    for (int k = 0; k < parameters; ++k) {
      const int d = parameter[static_cast<std::size_t>(k)].dim();
      if (d < 1) return 0;
      q += d;
    }
    return q;
  }

  /// The unknowns: q, plus e(0) with initial_error.
  int unknowns() const {
    const int q = states();
    return q > 0 && estimator.initial_error ? q + 1 : q;
  }

  /// The number of filter banks (rows): lambda_count, or one per unknown by default.
  int banks() const { return estimator.lambda_count > 0 ? estimator.lambda_count : unknowns(); }

  /// The filter constant of bank i.
  S lambda(int i) const {
    return estimator.lambda_count > 0 ? estimator.lambdas[static_cast<std::size_t>(i)] : S(i + 1);
  }

  /// The generator of all unknowns: the parameters' blocks, then a constant for e(0) with
  /// initial_error (meaningful when validate() is ok).
  template <int Q = Eigen::Dynamic, int MaxQ = max_unknowns>
  Generator<S, Q, MaxQ> generator() const {
    Generator<S, Q, MaxQ> g;
    for (int k = 0; k < parameters && k < max_parameters; ++k) {
      const auto& p = parameter[static_cast<std::size_t>(k)];
      switch (p.generator) {
        case GeneratorKind::polynomial:
          g.add_polynomial(p.degree);
          break;
        case GeneratorKind::sinusoid:
          g.add_sinusoid(p.omega, p.with_offset);
          break;
        case GeneratorKind::exponential:
          g.add_exponential(p.rate, p.with_offset);
          break;
      }
    }
    if (estimator.initial_error) g.add_polynomial(0);
    return g;
  }

  Problems validate() const {
    Problems p;
    if (p.check(parameters < 1, "parameter", "at least one time-varying parameter is needed") ||
        p.check(parameters > max_parameters, "parameter",
                "more parameters than the model is built for (max_parameters = 4)")) {
      return p;
    }
    bool generators_ok = true;
    for (int k = 0; k < parameters; ++k) {
      const auto& a = parameter[static_cast<std::size_t>(k)];
      const char* const scope = detail::parameter_scope[k];
      switch (a.generator) {
        case GeneratorKind::polynomial:
          generators_ok &=
              !p.check(a.degree < 0, "degree", "a polynomial's degree must be 0 or more", scope);
          break;
        case GeneratorKind::sinusoid:
          generators_ok &= !p.check(std::isnan(a.omega), "omega",
                                    "a sinusoid needs its known frequency omega [rad/s]", scope);
          generators_ok &=
              !p.check(!std::isnan(a.omega) && !(std::isfinite(a.omega) && a.omega > S(0)), "omega",
                       "omega must be finite and > 0 [rad/s]", scope);
          break;
        case GeneratorKind::exponential:
          generators_ok &= !p.check(std::isnan(a.rate), "rate",
                                    "an exponential needs its known rate [1/s]", scope);
          generators_ok &= !p.check(std::isinf(a.rate), "rate", "rate must be finite", scope);
          break;
        default:
          generators_ok &=
              !p.check(true, "generator", "must be polynomial, sinusoid or exponential", scope);
          break;
      }
    }
    if (!generators_ok) return p;
    if (p.check(states() > max_states, "parameter",
                "the generators have more states in all than the model is built for "
                "(max_states = 8)")) {
      return p;
    }
    const int q = states(), unknown = unknowns();
    const Settings<S>& e = estimator;
    Problems s;  // the estimator settings', named in the scope of the member estimator
    if (e.lambda_count > 0) {
      const int n = e.lambda_count;
      if (!s.check(n > max_banks, "lambdas",
                   "more filter constants than the model is built for (max_banks = 9)")) {
        bool positive = true, distinct = true;
        for (int i = 0; i < n; ++i) {
          const S l = e.lambdas[static_cast<std::size_t>(i)];
          positive = positive && std::isfinite(l) && l > S(0);
          for (int j = 0; j < i; ++j) {
            distinct = distinct && e.lambdas[static_cast<std::size_t>(j)] != l;
          }
        }
        s.check(!positive, "lambdas", "every filter constant must be finite and > 0");
        s.check(!distinct, "lambdas",
                "filter constants must be distinct (equal ones give equal rows: Delta = 0)");
        s.check(n < unknown, "lambdas",
                e.initial_error ? "fewer filter constants than unknowns (the parameters' "
                                  "generator states, and e(0) with initial_error)"
                                : "fewer filter constants than unknowns (the parameters' "
                                  "generator states)");
      }
    }
    s.check(e.extension != Extension::none && e.extension != Extension::normal_equations &&
                e.extension != Extension::kreisselmeier,
            "extension", "must be none, normal_equations or kreisselmeier");
    s.check(!(std::isfinite(e.forgetting) && e.forgetting >= S(0)), "forgetting",
            "must be finite and >= 0");
    if (!s.check(e.refine != Refine::none && e.refine != Refine::rls, "refine",
                 "must be none or rls")) {
      s.check(e.refine == Refine::rls && e.extension != Extension::kreisselmeier, "refine",
              "rls is the least squares of the accumulated extension: it needs extension = "
              "kreisselmeier (or refine = none)");
    }
    s.check(!(std::isfinite(e.sd_block) && e.sd_block >= S(0)), "sd_block",
            "must be finite and >= 0 [s] (0: automatic)");
    s.check(!(std::isfinite(e.sd_block_time_constants) && e.sd_block_time_constants > S(0)),
            "sd_block_time_constants", "must be finite and > 0");
    s.check(e.sd_lags < 0 || e.sd_lags > 8, "sd_lags", "must lie in 0 .. 8");
    s.check(!(std::isfinite(e.gamma) && e.gamma > S(0)), "gamma", "must be finite and > 0");
    s.check(!(e.rho > S(0) && e.rho <= S(1)), "rho", "must lie in (0, 1]");
    s.check(e.normalization != Normalization::energy && e.normalization != Normalization::peak,
            "normalization", "must be energy or peak");
    s.check(!(std::isfinite(e.peak_decay) && e.peak_decay >= S(0)), "peak_decay",
            "must be finite and >= 0");
    if (e.prior_count != 0) {
      if (!s.check(e.prior_count != q, "prior",
                   "needs one value per generator state of the parameters, or none for zeros")) {
        bool finite = true;
        for (int i = 0; i < q; ++i) {
          finite = finite && std::isfinite(e.prior[static_cast<std::size_t>(i)]);
        }
        s.check(!finite, "prior", "every prior value must be finite");
      }
    }
    p.append(s, "estimator");
    return p;
  }
};

}  // namespace dremlib::timevarying

// drem/models/chirp/regressor.hpp: the regressor of [Korotina2020] from samples of y, by exact
// integration of a local interpolant in the variable tau = t^n.
//
// Signal y = A sin(w0 t^n + phi), n > 1 ([Korotina2020] eq. 1). In tau = t^n it is a plain
// sinusoid, d^2y/dtau^2 = -w0^2 y, which is the paper's eq. (4)-(5) written in tau. From an anchor
// t_a (the paper's t0, eq. 6) the fundamental matrix of eq. (8) has closed-form entries
//   Phi12 = (tau - tau_a) / (n t_a^(n-1)),  Phi22 = (t/t_a)^(n-1),
//   Phi23 = -n^2 t^(n-1) int_ta^t s^(n-1) y ds = -n t^(n-1) I1,   Phi13 = int Phi23 dt = -I2,
// with the two running integrals of the data, in tau,
//   I1(tau) = int_{tau_a}^{tau} y dtau',   I2(tau) = int_{tau_a}^{tau} I1 dtau'
//           = int_{tau_a}^{tau} (tau - tau') y dtau'.
// So the regression y = m^T theta of eq. (9) is m = (1, Phi12, -I2), theta = x(t_a) (eq. 6).
//
// Scaled coordinates. This header works with kappa = n t0^(n-1), t0 the configured start, fixed
// for the whole record, and the scaled state x' = (y, kappa dy/dtau, w0^2) = (y, y' (t0/t)^(n-1),
// w0^2), for which the regressor and the transition from the anchor are
//   mu = (1, (tau - tau_a) / kappa, -I2),
//   Phi' = [[1, (tau - tau_a)/kappa, -I2], [0, 1, -kappa I1], [0, 0, 1]]      (det Phi' = 1),
// y = mu^T x'(t_a) and x'(t) = Phi' x'(t_a). With t_a = t0 these are exactly the paper's m and
// theta. reanchor() moves t_a to the current sample and restarts I1, I2 from zero (the estimator
// takes Phi' first, estimator.hpp), so that the integrals never grow large.
//
// Quadrature. Each step [tau_{k-1}, tau_k] (D = tau_k - tau_{k-1}) adds
//   I1 += int y,   I2 += D I1_{k-1} + int (tau_k - s) y(s) ds,
// both integrals taken exactly on the polynomial through the last `nodes` samples (causal, in
// tau, unequal spacing allowed). The polynomial is kept in Newton form, updated with O(nodes)
// operations per sample (the reciprocals of the spans first, so the recurrence has no division
// in its chain), and integrated by Gauss-Radau sums with the fixed node at tau_k (where P = y_k
// exactly: one evaluation of P less) that are exact for its degree; no heap. A rule on p nodes
// has a local error O(D^(p+1) w0^p A); summed over an oscillating record the integrals carry a
// relative error of order (w0 D)^p = (omega h)^p, omega = n w0 t^(n-1) the instantaneous frequency:
// p = 2 is the trapezoid (error ~ (omega h)^2), p = 8 (the default) stays near 1e-10 at omega h =
// 0.1 and 1e-6 at 0.3 (docs/chirp.md). The first p-1 steps after the first sample use the samples
// there are; once p samples exist, the whole start-up [tau_a, tau_{p-1}] is integrated again on the
// polynomial through all of them.
//
// Precision. Times are of type Time (may be wider than S: a float t cannot resolve 10 kHz steps
// near t = 8 s). Each gap D is formed in Time as tau_{k-1} expm1(n log1p(h / t_{k-1})), accurate
// to rounding however large tau is; for an integer n (<= max_integer_n: the paper's n = 3) by
// the exact factorisation D = h sum_{i<n} t_k^i t_{k-1}^(n-1-i) (positive terms: no cancellation,
// no transcendental, a few roundings) and tau = t^n by multiplication. tau - tau_a is a
// compensated sum of the gaps in Time, and I1, I2 are compensated (Neumaier) sums in S.
#pragma once

#include <cmath>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/signal/compensated.hpp"

namespace dremlib::chirp {

template <Real S, Real Time = S>
class Regressor {
 public:
  static constexpr int max_nodes = 8;  // a power of two (ring-buffer index by mask)
  /// Integer exponents up to this take the multiplication path of push() (see the header).
  static constexpr int max_integer_n = 16;
  using Vec3 = Vector<S, 3>;
  using Mat3 = Matrix<S, 3, 3>;

  Regressor() = default;
  /// n > 1, t0 > 0, both finite (defines kappa = n t0^(n-1)), 2 <= nodes <= max_nodes (checked
  /// by Config::validate(); DREM_ASSERT in debug builds).
  Regressor(Time n, Time t0, int nodes)
      : n_(n),
        int_n_(n == std::floor(n) && n <= Time(max_integer_n) ? int(n) : 0),
        nodes_(nodes),
        kappa_(S(n * std::pow(t0, n - Time(1)))) {
    DREM_ASSERT(std::isfinite(n) && n > Time(1) && std::isfinite(t0) && t0 > Time(0) &&
                nodes >= 2 && nodes <= max_nodes);
    reset();
  }

  void reset() {
    count_ = since_anchor_ = 0;
    startup_ = true;
    t_ = ta_ = tau_ = tau_a_ = last_gap_ = Time(0);
    y_ = mu1_ = S(0);
    sigma_.reset();
    i1_.reset();
    i2_.reset();
    head_ = 0;
    for (int j = 0; j < max_nodes; ++j) gap_[j] = gap_[j + max_nodes] = dd_[j] = S(0);
  }

  /// Takes the sample (t, y). The first sample becomes the anchor. A later sample must have
  /// t > the previous t (the caller checks; otherwise nothing changes and false is returned).
  bool push(Time t, S y) {
    if (count_ == 0) {
      t_ = ta_ = t;
      tau_ = tau_a_ = tau_of(t);
      y_ = y;
      dd_[0] = y;
      count_ = since_anchor_ = 1;
      startup_ = nodes_ > 2;
      return true;
    }
    const Time h = t - t_;
    if (!(h > Time(0))) return false;
    Time tau, gap;  // tau_k and tau_k - tau_{k-1}
    if (int_n_ > 0) {
      // t^n by multiplication, and t^n - s^n = (t - s) sum_{i<n} t^i s^(n-1-i): positive terms,
      // no cancellation, accurate to a few roundings as the expm1 form below.
      Time pt = t, ps = t_, q = t + t_;  // t^m, s^m and sum_{i<=m} t^i s^(m-i), m = 1
      for (int m = 2; m < int_n_; ++m) {
        pt *= t;
        ps *= t_;
        q = t * q + ps;
      }
      tau = pt * t;
      gap = h * q;
    } else {
      tau = std::pow(t, n_);
      gap = tau_ * std::expm1(n_ * std::log1p(h / t_));
    }
    store(gap);
    if (count_ < max_nodes) ++count_;
    if (since_anchor_ <= max_nodes) ++since_anchor_;
    integrate_last_step(y);
    sigma_.add(gap);
    mu1_ = S(sigma_.value()) / kappa_;
    t_ = t;
    tau_ = tau;
    y_ = y;
    return true;
  }

  /// Makes the current sample the anchor: I1 = I2 = 0, tau_a = tau. The stored samples stay, so
  /// the quadrature keeps its full order across the move.
  void reanchor() {
    ta_ = t_;
    tau_a_ = tau_;
    since_anchor_ = 1;
    startup_ = false;
    sigma_.reset();
    mu1_ = S(0);
    i1_.reset();
    i2_.reset();
  }

  /// mu = (1, (tau - tau_a)/kappa, -I2) at the current sample (scaled coordinates, see above).
  Vec3 mu() const { return Vec3(S(1), mu1_, -i2_.value()); }

  /// Phi'(t, t_a) in scaled coordinates: x'(t) = Phi' x'(t_a), unit upper triangular.
  Mat3 transition() const {
    Mat3 p = Mat3::Identity();
    p(0, 1) = mu1_;
    p(0, 2) = -i2_.value();
    p(1, 2) = -kappa_ * i1_.value();
    return p;
  }
  /// Phi' x, without forming Phi'.
  Vec3 transition_times(const Vec3& x) const {
    return Vec3(x(0) + mu1_ * x(1) - i2_.value() * x(2), x(1) - kappa_ * i1_.value() * x(2), x(2));
  }

  Time t() const { return t_; }
  S y() const { return y_; }
  /// The anchor t_a and tau_a = t_a^n.
  Time anchor() const { return ta_; }
  Time anchor_tau() const { return tau_a_; }
  /// tau - tau_a, I1 and I2 at the current sample.
  Time tau_since_anchor() const { return sigma_.value(); }
  S i1() const { return i1_.value(); }
  S i2() const { return i2_.value(); }
  /// tau_k - tau_{k-1} of the newest step (0 before the second sample).
  Time last_gap() const { return count_ > 1 ? last_gap_ : Time(0); }
  S kappa() const { return kappa_; }
  int nodes() const { return nodes_; }
  /// True when n is an integer (<= max_integer_n) and push() forms tau and the gaps by
  /// multiplication instead of pow and expm1.
  bool integer_exponent() const { return int_n_ > 0; }

 private:
  Time tau_of(Time t) const {
    if (int_n_ == 0) return std::pow(t, n_);
    Time p = t;
    for (int m = 1; m < int_n_; ++m) p *= t;
    return p;
  }

  // The gaps in a ring buffer written twice (at head and head + max_nodes), so that the newest
  // max_nodes of them are always contiguous, newest first, from gap_ + head_.
  void store(Time gap) {
    last_gap_ = gap;
    head_ = (head_ + max_nodes - 1) & (max_nodes - 1);
    gap_[head_] = gap_[head_ + max_nodes] = S(gap);
  }

  void integrate_last_step(S y) {
    const int q = count_ < nodes_ ? count_ : nodes_;
    switch (q) {
      case 2:
        return integrate<2>(y);
      case 3:
        return integrate<3>(y);
      case 4:
        return integrate<4>(y);
      case 5:
        return integrate<5>(y);
      case 6:
        return integrate<6>(y);
      case 7:
        return integrate<7>(y);
      default:
        return integrate<8>(y);
    }
  }

  // Integrates the newest step exactly on the polynomial through the last Q samples, or, when
  // the record has just reached `nodes` samples since its first one (the start-up), the whole
  // record [tau_a, tau_k] on the polynomial through all of them.
  //
  // Newton form on the nodes newest first, in v = tau - tau_{k-1}: P = sum_j dd_j w_j,
  // dd_j = y[tau_k, ..., tau_{k-j}], w_j = prod_{i<j} (v - x_i), x_0 = D, x_1 = 0, x_i < 0. A new
  // sample updates the diagonal dd from the previous one by
  //   y[x_k..x_{k-j}] = (y[x_k..x_{k-j+1}] - y[x_{k-1}..x_{k-j}]) / (x_k - x_{k-j}),
  // with the reciprocals of the spans x_k - x_{k-j} formed first (off the recurrence's chain).
  template <int Q>
  void integrate(S y) {
    const bool whole = startup_ && Q == nodes_ && since_anchor_ == nodes_;
    const S* g = gap_ + head_;  // g[j]: tau_{k-j} - tau_{k-j-1}
    const S d = g[0];
    S inv[Q];  // 1 / (tau_k - tau_{k-j}), j >= 1
    {
      S span = S(0);
      for (int j = 1; j < Q; ++j) {
        span += g[j - 1];
        inv[j] = S(1) / span;
      }
    }
    // Nodes in v: x_0 = D (tau_k), x_1 = 0 (tau_{k-1}), x_i = -(tau_{k-1} - tau_{k-i}).
    S x[Q];
    x[0] = d;
    x[1] = S(0);
    {
      S back = S(0);
      for (int i = 2; i < Q; ++i) {
        back += g[i - 1];
        x[i] = -back;
      }
    }
    // Gauss-Radau on [lo, D] (lo = 0 for one step) with the fixed node at v = D, where P = y
    // exactly and (D - v) = 0: R = (Q + 3) / 2 points, exact for degree 2R - 2 >= Q, so for P
    // (degree Q - 1) and for (D - v) P (degree Q). Only the R - 1 interior points need P.
    constexpr int R = (Q + 3) / 2;
    constexpr int M = R - 1;
    const RadauRule& rule = radau(R);
    const S lo = whole ? x[Q - 1] : S(0);
    const S width = d - lo;
    using Points = Eigen::Array<S, M, 1>;
    using Consts = Eigen::Map<const Points>;
    const Points v = lo + width * Consts(rule.x);
    // P(v) = sum_j dd_j N_j(v), N_j(v) = prod_{i<j} (v - x_i), summed as each dd_j is formed: the
    // basis needs only the nodes, so P is complete one multiply-add after the last divided
    // difference (Horner's rule would start only then).
    Points p = Points::Constant(y);  // dd_0 N_0
    Points basis = Points::Ones();
    S prev = y;      // y[tau_k .. tau_{k-j+1}]
    S old = dd_[0];  // y[tau_{k-1} .. tau_{k-j}]
    dd_[0] = y;
    for (int j = 1; j < Q; ++j) {
      const S next_old = dd_[j];
      prev = (prev - old) * inv[j];
      dd_[j] = prev;
      old = next_old;
      basis *= v - x[j - 1];
      p += prev * basis;
    }
    const Points wp = Consts(rule.w) * p;
    S s1 = rule.w[M] * y + wp.sum();
    S s2 = (Consts(rule.one_minus_x) * wp).sum();
    s1 *= width;          // int P over [lo, D]
    s2 *= width * width;  // int (D - v) P over [lo, D]
    if (whole) {          // int_{tau_a}^{tau_k} y and int (tau_k - s) y(s) ds
      i1_.reset(s1);
      i2_.reset(s2);
      startup_ = false;
      return;
    }
    const S i1_prev = i1_.value();
    i1_.add(s1);
    i2_.add(d * i1_prev + s2);
  }

  // Gauss-Radau rules on [0, 1] with the fixed node at 1 (R = 2..5 points): the R - 1 interior
  // nodes x, 1 - x, and the R weights (the last one for the node at 1).
  struct RadauRule {
    S x[4];
    S one_minus_x[4];
    S w[5];
  };
  static const RadauRule& radau(int r) {
    static constexpr RadauRule rules[4] = {
        {{S(0.3333333333333333333333)}, {S(0.6666666666666666666667)}, {S(0.75), S(0.25)}},
        {{S(0.1550510257216821901803), S(0.6449489742783178098197)},
         {S(0.8449489742783178098197), S(0.3550510257216821901803)},
         {S(0.3764030627004672750501), S(0.5124858261884216138388), S(0.1111111111111111111111)}},
        {{S(0.08858795951270394739555), S(0.4094668644407347108649), S(0.7876594617608470560252)},
         {S(0.9114120404872960526045), S(0.5905331355592652891351), S(0.2123405382391529439748)},
         {S(0.2204622111767683752755), S(0.3881934688431718807802), S(0.3288443199800597439443),
          S(0.0625)}},
        {{S(0.05710419611451768219312), S(0.27684301363812382768), S(0.5835904323689168200567),
          S(0.8602401356562194478479)},
         {S(0.9428958038854823178069), S(0.72315698636187617232), S(0.4164095676310831799433),
          S(0.1397598643437805521521)},
         {S(0.1437135607912259413234), S(0.2813560151494620601922), S(0.3118265229757412540819),
          S(0.2231039010835707444026), S(0.04)}}};
    return rules[r - 2];
  }

  Time n_ = Time(3);
  int int_n_ = 3;  // n when it is an integer <= max_integer_n, else 0
  int nodes_ = 8;
  S kappa_ = S(3);
  int count_ = 0;         // samples stored, saturating at max_nodes
  int since_anchor_ = 0;  // samples since the anchor, saturating at max_nodes + 1
  bool startup_ = true;   // the anchor is the first sample and the start-up is not done
  Time t_ = Time(0), ta_ = Time(0), tau_ = Time(0), tau_a_ = Time(0), last_gap_ = Time(0);
  S y_ = S(0);
  S mu1_ = S(0);  // (tau - tau_a) / kappa
  NeumaierSum<Time> sigma_;
  NeumaierSum<S> i1_, i2_;
  int head_ = 0;
  S gap_[2 * max_nodes]{};  // tau_j - tau_{j-1}, ring buffer written twice (store())
  S dd_[max_nodes]{};       // Newton diagonal y[tau_k, ..., tau_{k-j}]
};

}  // namespace dremlib::chirp

// drem/models/chirp/regressor.hpp: the regressor of seed 001 from samples of y, by exact
// integration of a local interpolant in the variable tau = t^n.
//
// Signal y = A sin(w0 t^n + phi), n > 1 (seed 001, eq. 1). In tau = t^n it is a plain sinusoid,
// d^2y/dtau^2 = -w0^2 y, which is the paper's eq. (4)-(5) written in tau. From an anchor t_a
// (the paper's t0, eq. 6) the fundamental matrix of eq. (8) has closed-form entries (SPEC 3)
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
// divisions per sample, and integrated by Gauss-Legendre sums that are exact for its degree; no
// heap. A rule on p nodes has a local error O(D^(p+1) w0^p A); summed over an oscillating record
// the integrals carry a relative error of order (w0 D)^p = (omega h)^p, omega = n w0 t^(n-1) the
// instantaneous frequency: p = 2 is the trapezoid (error ~ (omega h)^2), p = 8 (the default)
// stays near 1e-10 at omega h = 0.1 and 1e-6 at 0.3 (docs/chirp.md). The first p-1 steps after
// the first sample use the samples there are; once p samples exist, the whole start-up
// [tau_a, tau_{p-1}] is integrated again on the polynomial through all of them.
//
// Precision. Times are of type Time (may be wider than S: a float t cannot resolve 10 kHz steps
// near t = 8 s). Each gap D is formed in Time as tau_{k-1} expm1(n log1p(h / t_{k-1})), accurate
// to rounding however large tau is; tau - tau_a is a compensated sum of the gaps in Time, and
// I1, I2 are compensated (Neumaier) sums in S.
#pragma once

#include <cmath>

#include "drem/common.hpp"

namespace dremlib::chirp {

/// A running sum with Neumaier's compensation: value() is accurate to a few ulps of the sum.
template <Real S>
class CompensatedSum {
 public:
  void reset(S v = S(0)) {
    sum_ = v;
    c_ = S(0);
  }
  void add(S x) {
    const S t = sum_ + x;
    if (std::abs(sum_) >= std::abs(x)) {
      c_ += (sum_ - t) + x;
    } else {
      c_ += (x - t) + sum_;
    }
    sum_ = t;
  }
  S value() const { return sum_ + c_; }

 private:
  S sum_ = S(0);
  S c_ = S(0);
};

template <Real S, Real Time = S>
class Regressor {
 public:
  static constexpr int max_nodes = 8;  // a power of two (ring-buffer index by mask)
  using Vec3 = Vector<S, 3>;
  using Mat3 = Matrix<S, 3, 3>;

  Regressor() = default;
  /// n > 1, t0 > 0 (defines kappa = n t0^(n-1)), 2 <= nodes <= max_nodes (checked by Config).
  Regressor(Time n, Time t0, int nodes)
      : n_(n), nodes_(nodes), kappa_(S(n * std::pow(t0, n - Time(1)))) {
    reset();
  }

  void reset() {
    count_ = since_anchor_ = 0;
    startup_ = true;
    head_ = 0;
    t_ = ta_ = tau_ = tau_a_ = Time(0);
    y_ = S(0);
    sigma_.reset();
    i1_.reset();
    i2_.reset();
  }

  /// Takes the sample (t, y). The first sample becomes the anchor. A later sample must have
  /// t > the previous t (the caller checks; otherwise nothing changes and false is returned).
  bool push(Time t, S y) {
    if (count_ == 0) {
      t_ = ta_ = t;
      tau_ = tau_a_ = std::pow(t, n_);
      y_ = y;
      store(Time(0));
      dd_[0] = y;
      count_ = since_anchor_ = 1;
      startup_ = nodes_ > 2;
      return true;
    }
    const Time h = t - t_;
    if (!(h > Time(0))) return false;
    const Time gap = tau_ * std::expm1(n_ * std::log1p(h / t_));  // tau_k - tau_{k-1}
    store(gap);
    if (count_ < max_nodes) ++count_;
    if (since_anchor_ <= max_nodes) ++since_anchor_;
    integrate_last_step(y);
    sigma_.add(gap);
    t_ = t;
    tau_ = std::pow(t, n_);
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
    i1_.reset();
    i2_.reset();
  }

  /// mu = (1, (tau - tau_a)/kappa, -I2) at the current sample (scaled coordinates, see above).
  Vec3 mu() const { return Vec3(S(1), S(sigma_.value()) / kappa_, -i2_.value()); }

  /// Phi'(t, t_a) in scaled coordinates: x'(t) = Phi' x'(t_a), unit upper triangular.
  Mat3 transition() const {
    Mat3 p = Mat3::Identity();
    p(0, 1) = S(sigma_.value()) / kappa_;
    p(0, 2) = -i2_.value();
    p(1, 2) = -kappa_ * i1_.value();
    return p;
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
  Time last_gap() const { return count_ > 1 ? gap_[slot(0)] : Time(0); }
  S kappa() const { return kappa_; }
  int nodes() const { return nodes_; }

 private:
  void store(Time gap) {
    head_ = (head_ + 1) & (max_nodes - 1);
    gap_[head_] = gap;
  }
  /// Ring-buffer slot of the sample j steps back from the newest (j = 0: newest).
  int slot(int j) const { return (head_ - j + max_nodes) & (max_nodes - 1); }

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
  // Newton form on the nodes newest first: P = sum_j dd_j w_j, dd_j = y[tau_k, ..., tau_{k-j}],
  // w_j = prod_{i<j} (tau - tau_{k-i}). A new sample updates the diagonal dd from the previous
  // one by y[x_k..x_{k-j}] = (y[x_k..x_{k-j+1}] - y[x_{k-1}..x_{k-j}]) / (x_k - x_{k-j}).
  template <int Q>
  void integrate(S y) {
    const bool whole = startup_ && Q == nodes_ && since_anchor_ == nodes_;
    const S d = S(gap_[slot(0)]);
    const S inv_d = S(1) / d;
    S span = S(0);  // tau_k - tau_{k-j}, a sum of gaps
    S prev = y;     // y[tau_k .. tau_{k-j+1}]
    S fresh[Q];
    fresh[0] = y;
    for (int j = 1; j < Q; ++j) {
      span += S(gap_[slot(j - 1)]);
      prev = (prev - dd_[j - 1]) / span;
      fresh[j] = prev;
    }
    for (int j = 0; j < Q; ++j) dd_[j] = fresh[j];
    // Nodes in u = (tau - tau_{k-1}) / D: z_0 = 1 (tau_k), z_1 = 0 (tau_{k-1}), z_2 < 0, ...
    S z[Q];
    z[0] = S(1);
    z[1] = S(0);
    S back = S(0);
    for (int i = 2; i < Q; ++i) {
      back += S(gap_[slot(i - 1)]);
      z[i] = -back * inv_d;
    }
    // P(u) = sum_j c_j prod_{i<j} (u - z_i) with c_j = dd_j D^j, nested, at the G = Q/2 + 1
    // Gauss-Legendre points of [lo, 1] (lo = 0 for one step), which integrate P (degree Q-1)
    // and (1 - u) P (degree Q) exactly.
    S c[Q];
    S dj = S(1);
    for (int j = 0; j < Q; ++j) {
      c[j] = dd_[j] * dj;
      dj *= d;
    }
    const S lo = whole ? z[Q - 1] : S(0);
    const S width = S(1) - lo;
    constexpr int G = Q / 2 + 1;
    const double* gx = gauss_points(G);
    const double* gw = gauss_weights(G);
    S s1 = S(0), s2 = S(0);
    for (int k = 0; k < G; ++k) {
      const S u = lo + width * S(gx[k]);
      S p = c[Q - 1];
      for (int j = Q - 2; j >= 0; --j) p = c[j] + (u - z[j]) * p;
      const S wp = width * S(gw[k]) * p;
      s1 += wp;
      s2 += (S(1) - u) * wp;
    }
    if (whole) {  // int_{tau_a}^{tau_k} y and int (tau_k - s) y(s) ds
      i1_.reset(d * s1);
      i2_.reset(d * d * s2);
      startup_ = false;
      return;
    }
    const S i1_prev = i1_.value();
    i1_.add(d * s1);
    i2_.add(d * i1_prev);
    i2_.add(d * d * s2);
  }

  // Gauss-Legendre points and weights on [0, 1] for G = 2..5.
  static const double* gauss_points(int g) {
    static constexpr double x[4][5] = {{0.21132486540518711775, 0.78867513459481288225},
                                       {0.11270166537925831148, 0.5, 0.88729833462074168852},
                                       {0.06943184420297371239, 0.33000947820757186760,
                                        0.66999052179242813240, 0.93056815579702628761},
                                       {0.04691007703066800360, 0.23076534494715845448, 0.5,
                                        0.76923465505284154552, 0.95308992296933199640}};
    return x[g - 2];
  }
  static const double* gauss_weights(int g) {
    static constexpr double w[4][5] = {
        {0.5, 0.5},
        {0.27777777777777777778, 0.44444444444444444444, 0.27777777777777777778},
        {0.17392742256872692869, 0.32607257743127307131, 0.32607257743127307131,
         0.17392742256872692869},
        {0.11846344252809454376, 0.23931433524968323402, 0.28444444444444444444,
         0.23931433524968323402, 0.11846344252809454376}};
    return w[g - 2];
  }

  Time n_ = Time(3);
  int nodes_ = 8;
  S kappa_ = S(3);
  int count_ = 0;         // samples stored, saturating at max_nodes
  int since_anchor_ = 0;  // samples since the anchor, saturating at max_nodes + 1
  bool startup_ = true;   // the anchor is the first sample and the start-up is not done
  int head_ = 0;
  Time t_ = Time(0), ta_ = Time(0), tau_ = Time(0), tau_a_ = Time(0);
  S y_ = S(0);
  CompensatedSum<Time> sigma_;
  CompensatedSum<S> i1_, i2_;
  Time gap_[max_nodes]{};  // tau_j - tau_{j-1}, ring buffer
  S dd_[max_nodes]{};      // Newton diagonal y[tau_k, ..., tau_{k-j}]
};

}  // namespace dremlib::chirp

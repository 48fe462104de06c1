// drem/models/pmsm/estimator.hpp: online identification of a PMSM in two DREM stages
// ([Pyrkin2023]): R, L, lambda_m from currents, voltages and angle (stage 1, stage1.hpp; a
// salient motor's R, L_d, L_q, lambda_m with Config::salient), then j, f, tau_L from the angle and
// the torque (stage 2, the mechanical model).
//
//   dremlib::pmsm::Config<double> cfg;   // only cfg.pole_pairs is required
//   cfg.pole_pairs = 4;
//   dremlib::pmsm::Estimator<double> est(cfg);   // all memory taken here; check est.valid()
//   const auto& e = est.update({t, theta, i_alpha, i_beta, u_alpha, u_beta});
//   e.R, e.L, e.lambda_m, e.j, e.f, e.tau_L, e.stage1.converged, e.stage2.w, ...
//
// Sample at t_k: theta the MECHANICAL angle (wrapped to [0, 2 pi) or continuous), i the
// alpha-beta currents at t_k, u the alpha-beta voltage applied over [t_k, t_{k+1}) (as an
// inverter holds it). Units: s, rad, A, V; estimates in Ohm, H, Wb, kg m^2, N m s, N m. Time
// stamps are of type Time, double by default for every model (float for a target that must).
//
// Stage 2's torque (config.hpp, Stage2Torque): by default the torque per unit flux
// n_p i^T J C(theta) (= T / lambda_m), whose estimates (j, f, tau_L) / lambda_m are multiplied by
// stage 1's lambda_m-hat; or the paper's T-hat = n_p i^T J lambda-hat with lambda-hat = L-hat i +
// lambda_m-hat C(theta) (eq. 13). (n_p i^T J lambda = n_p lambda_m i^T J C since i^T J i = 0.)
// With Config::clarke = amplitude (a three-phase motor's amplitude-invariant log) the torque is
// 3/2 of these. A salient motor's torque is n_p (lambda_m i_q + (L_d - L_q) i_d i_q): per unit flux
// n_p i_q (1 + (L_d-hat - L_q-hat) / lambda_m-hat i_d), which carries stage 1's estimates, so with
// the automatic start stage 2 counts its settling time from stage 1's convergence, as with the
// paper's torque.
//
// A sample with a non-finite value or a t not after the previous one is rejected: reported in
// Estimate::status, counted in Estimate::rejected, the state kept. A step either stage's estimator
// refused (Delta or Z not finite) is SampleStatus::out_of_range (StageReport::skipped counts them).
// update() allocates nothing and throws nothing; an estimator built from an invalid configuration
// estimates nothing and reports SampleStatus::invalid_config (problems() lists what is wrong).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>

#include "drem/common.hpp"
#include "drem/estimator/latest.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/mechanical/sample_status.hpp"
#include "drem/models/pmsm/config.hpp"
#include "drem/models/pmsm/dead_time.hpp"
#include "drem/models/pmsm/stage1.hpp"
#include "drem/signal/step_clock.hpp"

namespace dremlib::pmsm {

using dremlib::SampleStatus;
using dremlib::taken;
using dremlib::to_string;

template <Real S, Real Time = double>
struct Sample {
  Time t = Time(0);  ///< [s]
  S theta = S(0);    ///< mechanical rotor angle [rad]
  S i_alpha = S(0);  ///< stator currents [A]
  S i_beta = S(0);
  S u_alpha = S(0);  ///< stator voltage held over [t, t_next) [V]
  S u_beta = S(0);
};

/// Diagnostics of one stage.
template <Real S>
struct StageReport {
  S w = S(1);              ///< the largest w_i of the finite-time estimator
  S delta = S(0);          ///< Delta of the newest sample
  bool active = false;     ///< data enter this stage (past its start)
  bool converged = false;  ///< w_i < rho for all i (stage 2: and stage 1 converged)
  long skipped = 0;        ///< estimator steps refused for a non-finite Delta or Z (overflow)
};

template <Real S, Real Time = double>
struct Estimate {
  Time t = Time(0);
  S R = S(0);         ///< [Ohm]
  S L = S(0);         ///< [H] (salient: (L_d + L_q) / 2)
  S L_d = S(0);       ///< [H] (surface: L)
  S L_q = S(0);       ///< [H] (surface: L)
  S lambda_m = S(0);  ///< [Wb]
  S j = S(0);         ///< [kg m^2]
  S f = S(0);         ///< [N m s] (stage2.friction asymmetric: the mean of f_pos and f_neg)
  S f_pos = S(0);     ///< [N m s] while the rotor turns forward (f unless asymmetric)
  S f_neg = S(0);     ///< [N m s] backward (f unless asymmetric)
  S f_c = S(0);       ///< Coulomb friction [N m] (0 for the viscous model)
  S tau_L = S(0);     ///< [N m]
  /// Winding temperature [deg C] from R (Config::R_ref, T_ref; NaN without R_ref).
  S T_winding = std::numeric_limits<S>::quiet_NaN();
  StageReport<S> stage1, stage2;
  SampleStatus status = SampleStatus::first;
  long rejected = 0;  ///< samples rejected so far
};

template <Real S, int MaxAlphas = 4, int MaxBetas = 4, Real Time = double>
class Estimator {
 public:
  using Config = pmsm::Config<S, MaxAlphas, MaxBetas>;
  using Sample = pmsm::Sample<S, Time>;
  using Estimate = pmsm::Estimate<S, Time>;
  using Mechanical = mechanical::Estimator<S, MaxBetas, Time>;
  using Surface = Stage1<S, MaxAlphas, false>;
  using Salient = Stage1<S, MaxAlphas, true>;
  using Two = Vector<S, 2>;
  /// Whether the data determine each of stage 1's unknowns: (R, L, lambda_m), salient
  /// (R, L_d, L_q, lambda_m) in the first 3 or 4 entries.
  using Identified1 = std::array<bool, 4>;

  explicit Estimator(const Config& cfg) : cfg_(cfg), problems_(cfg.validate()) {
    if (!problems_.ok()) {
      est_.status = SampleStatus::invalid_config;
      return;
    }
    if (cfg_.salient) {
      stage1_.template emplace<Salient>(cfg_.stage1);
    } else {
      stage1_.template emplace<Surface>(cfg_.stage1);
    }
    start_after1_ = on_stage1([](const auto& st) { return st.start_after(); });
    start_after1_time_ = Time(start_after1_);
    typename Mechanical::Config m = cfg_.stage2;
    m.drem.error_bars = false;  // the PMSM model reports no error bars (docs/pmsm.md)
    if (per_unit()) {
      const S lm0 = cfg_.stage1.drem.prior(2);
      m.drem.prior = lm0 > S(0) ? Vector<S, 3>(cfg_.stage2.drem.prior / lm0) : Vector<S, 3>::Zero();
    }
    stage2_ = Mechanical(m);
    reset();
  }

  void reset() {
    if (!problems_.ok()) return;
    started_ = false;
    commands_ = 0;
    clock_.reset();
    stage1_converged_at_ = std::numeric_limits<Time>::quiet_NaN();
    on_stage1([](auto& st) { st.reset(); });
    stage2_.reset();
    // A torque that carries stage 1's estimate: with the automatic start, stage 2 counts its
    // settling time from the moment stage 1 has converged.
    if (waits_for_stage1() && !cfg_.stage2.drem.start) stage2_.defer_start();
    est_ = Estimate{};
    publish(Time(0), SampleStatus::first);
    handover_.reset();
    feedback_.reset();
    handed_ = taken_ = 0;
    split_rejected_ = 0;
    t_taken_ = Time(0);
    stage2_est_ = stage2_.estimate();
    Feedback& fb = feedback_.back();
    on_stage1([&fb](const auto& st) { fb.eta1.head(st.Q) = st.theta(); });
    feedback_.publish();
  }

  const Estimate& update(const Sample& s);

  // update() in two halves, for a drive that runs the estimator beside its current loop (opt-in;
  // update() is unchanged): update_filters() in the interrupt at every sample, update_estimate()
  // whenever the background loop gets to it. The first runs what must see every sample: the
  // checks, both stages' filter banks and stacks, the direction and the extensions; it hands the
  // extensions' M, N over through a triple buffer (estimator/latest.hpp) and returns the sample's
  // status. The second takes the newest of them and runs the mixing and the finite-time steps of
  // both stages; estimate() is its result. Neither waits for the other or sees a half-written
  // state, whichever interrupts the other; neither allocates. The background half reads what the
  // interrupt half wrote only through the buffer (and the reverse: below), so estimate(),
  // stage1(), stage2() and the like belong to the background side; reset() needs both stopped.
  // A caller uses either update() or the halves from one reset() to the next.
  //
  // Run every sample in turn, the halves give update()'s estimate exactly (tests/models/pmsm/
  // test_split.cpp), where stage 2's torque does not carry stage 1's estimates (the default:
  // the torque per unit flux of a surface motor). Where it does (Config::salient, or
  // stage2_torque = estimated_flux), the interrupt half forms the torque, and gates stage 2 on
  // stage 1's convergence, with the estimate of the last update_estimate(), one sample older than
  // update() uses when both run every sample. Run every N-th sample, update_estimate() steps the
  // finite-time estimators over the N samples' time at once, with the newest Delta and Z held
  // over it (DremStage::advance): the extension has seen every sample, so M eta = N stays exact,
  // and the certificate (w < rho) holds as for update(); the transient of w takes as long in
  // seconds and settles on a sampled Delta.
  SampleStatus update_filters(const Sample& s);
  /// The same with the cosine and sine of the electrical angle pole_pairs * theta given (a drive's
  /// FOC has them for its Park transform): they replace the estimator's own std::cos and std::sin
  /// (on a Cortex-M4F newlib's cosf and sinf cost about 200 instructions).
  SampleStatus update_filters(const Sample& s, S cos_e, S sin_e);
  /// The background half: true when update_filters() handed over a sample since the last call
  /// (estimate() then is the newest one's), false when not (estimate() unchanged).
  bool update_estimate();

  const Estimate& estimate() const { return est_; }
  const Problems& problems() const { return problems_; }
  bool valid() const { return problems_.ok(); }
  const Config& config() const { return cfg_; }
  bool salient() const { return cfg_.salient; }
  /// The surface motor's stage 1 (Config::salient false).
  const Surface& stage1() const {
    DREM_ASSERT(!cfg_.salient);
    return *std::get_if<Surface>(&stage1_);
  }
  /// The salient motor's stage 1 (Config::salient true).
  const Salient& salient_stage1() const {
    DREM_ASSERT(cfg_.salient);
    return *std::get_if<Salient>(&stage1_);
  }
  const Mechanical& stage2() const { return stage2_; }
  /// Which of stage 1's unknowns the data so far determine (Stage1::identified()).
  Identified1 stage1_identified() const {
    Identified1 out{};
    if (!problems_.ok()) return out;
    on_stage1([&out](const auto& st) {
      const auto id = st.identified();
      for (std::size_t i = 0; i < id.size(); ++i) out[i] = id[i];
    });
    return out;
  }

 private:
  // The torque per unit flux, unless stage 1 tracks a drifting lambda_m (then stage 2 is given the
  // torque with its current estimate, whose j, f, tau_L stay constant).
  bool per_unit() const {
    return cfg_.stage2_torque == Stage2Torque::per_unit_flux && !cfg_.stage1.track_drift;
  }
  bool waits_for_stage1() const { return !per_unit() || cfg_.salient; }
  // update_filters() with C(theta) = (cos, sin) of the electrical angle.
  DREM_HOT SampleStatus filters(const Sample& s, const Two& c);

  // accepted, or why the sample is rejected: a non-finite value, or a t not after the last one's
  // (both finite: s.t > t_prev_ is s.t - t_prev_ > 0, without the subtraction).
  SampleStatus admit(const Sample& s) const {
    if (!(std::isfinite(s.t) && std::isfinite(s.theta) && std::isfinite(s.i_alpha) &&
          std::isfinite(s.i_beta) && std::isfinite(s.u_alpha) && std::isfinite(s.u_beta))) {
      return SampleStatus::rejected_non_finite;
    }
    if (started_ && !(s.t > t_prev_)) return SampleStatus::rejected_time;
    return SampleStatus::accepted;
  }

  // Stage 2 counts its start from stage 1's convergence where its torque carries stage 1's
  // estimates (converged1: stage 1's at this sample t).
  void gate_stage2(Time t, bool converged1) {
    if (waits_for_stage1() && std::isnan(stage1_converged_at_) && converged1) {
      stage1_converged_at_ = t;
      if (!cfg_.stage2.drem.start) stage2_.set_origin(t);
    }
  }

  template <typename Fn>
  decltype(auto) on_stage1(Fn&& fn) {
    if (auto* s = std::get_if<Salient>(&stage1_)) return fn(*s);
    return fn(*std::get_if<Surface>(&stage1_));
  }
  template <typename Fn>
  decltype(auto) on_stage1(Fn&& fn) const {
    if (const auto* s = std::get_if<Salient>(&stage1_)) return fn(*s);
    return fn(*std::get_if<Surface>(&stage1_));
  }

  S mu1(Time t) const { return t - t_first_ >= start_after1_time_ ? cfg_.stage1.drem.mu : S(0); }

  // Stage 2's torque signal at this sample (i^T J x = -i_alpha x_beta + i_beta x_alpha).
  S torque(const Two& i, const Two& c) const {
    if (const auto* st = std::get_if<Salient>(&stage1_)) return torque(i, c, st->theta());
    return torque(i, c, std::get_if<Surface>(&stage1_)->theta());
  }
  // The same with stage 1's estimate eta: (R, L, lambda_m) or a longer vector that begins with
  // it; salient, (R, L_d, L_q, lambda_m).
  template <typename Eta>
  S torque(const Two& i, const Two& c, const Eta& eta) const {
    const S np = S(cfg_.pole_pairs) * torque_factor<S>(cfg_.clarke);
    if (cfg_.salient) {
      const S i_q = -i(0) * c(1) + i(1) * c(0), i_d = i(0) * c(0) + i(1) * c(1);
      const S dl = eta(1) - eta(2), lm = eta(eta.size() - 1);  // the last of four: lambda_m
      if (!per_unit()) return np * (lm * i_q + dl * i_d * i_q);
      const S r = lm != S(0) && std::isfinite(dl / lm) ? dl / lm : S(0);
      return np * i_q * (S(1) + r * i_d);
    }
    if (per_unit()) return np * (-i(0) * c(1) + i(1) * c(0));
    const Two lam = eta(1) * i + eta(2) * c;
    return np * (-i(0) * lam(1) + i(1) * lam(0));
  }

  // The voltage applied over [t_k, t_{k+1}) from the logged command u (Compensation): the
  // command of delay_periods samples ago, plus the dead time's error for the currents' signs with
  // T_pwm = h (h <= 0: none).
  Two compensated(const Two& u, const Two& i, S h) {
    const auto& comp = cfg_.compensation;
    Two out = u;
    if (comp.delay_periods > 0) {
      const long n = long(history_.size());
      history_[std::size_t(commands_ % n)] = u;
      const long d = comp.delay_periods;
      out = commands_ < d ? Two::Zero() : history_[std::size_t((commands_ - d) % n)];
      ++commands_;
    }
    if (comp.dead_time_on() && h > S(0)) {
      const auto e = dead_time_error(i(0), i(1), comp.vdc * comp.dead_time / h);
      out(0) += e[0];
      out(1) += e[1];
    }
    return out;
  }

  const Estimate& reject(SampleStatus why) {
    ++est_.rejected;
    est_.status = why;
    return est_;
  }

  void publish(Time t, SampleStatus status) {
    publish(t, status, started_ && mu1(t) > S(0), stage2_.estimate());
  }
  // active1: stage 1's data gate open at t; m: stage 2's estimate.
  void publish(Time t, SampleStatus status, bool active1, const typename Mechanical::Estimate& m) {
    est_.t = t;
    est_.status = status;
    on_stage1([this, active1](const auto& st) {
      const auto& d1 = st.drem();
      const auto& eta1 = d1.theta();
      est_.R = eta1(0);
      if constexpr (std::decay_t<decltype(st)>::Q == 4) {
        est_.L_d = eta1(1);
        est_.L_q = eta1(2);
        est_.L = (eta1(1) + eta1(2)) / S(2);
      } else {
        est_.L = est_.L_d = est_.L_q = eta1(1);
      }
      est_.lambda_m = eta1(st.Q - 1);
      est_.stage1.w = d1.w();
      est_.stage1.delta = d1.delta();
      est_.stage1.active = active1;
      est_.stage1.converged = d1.converged();
      est_.stage1.skipped = d1.skipped();
    });
    if (cfg_.R_ref > S(0)) {
      est_.T_winding = cfg_.T_ref + (est_.R / cfg_.R_ref - S(1)) / S(Config::alpha_copper);
    }
    const S scale = per_unit() ? est_.lambda_m : S(1);
    est_.j = scale * m.j;
    est_.f = scale * m.f;
    est_.f_pos = scale * m.f_pos;
    est_.f_neg = scale * m.f_neg;
    est_.f_c = scale * m.f_c;
    est_.tau_L = scale * m.tau_L;
    est_.stage2.w = m.w;
    est_.stage2.delta = m.delta;
    est_.stage2.active = m.active;
    est_.stage2.skipped = m.skipped;
    est_.stage2.converged = m.converged && (per_unit() ? est_.stage1.converged : true);
  }

  Config cfg_;
  Problems problems_;
  std::variant<Surface, Salient> stage1_;
  Mechanical stage2_;
  Estimate est_;
  StepClock<S, Time> clock_;  // the steps of both stages (stage 2 takes them from here)
  S start_after1_ = S(0);     // seconds after the first sample at which stage 1's data enter
  Time t_first_ = Time(0);
  Time t_prev_ = Time(0);
  Time stage1_converged_at_ = Time(0);
  bool started_ = false;
  std::array<Two, Compensation<S>::max_delay + 1> history_{};  // the logged commands (delay)
  long commands_ = 0;

  // The split (update_filters, update_estimate). What the interrupt half hands over per sample:
  struct Handover {
    std::uint32_t seq = 0;  // the sample's number among those handed over (1, 2, ...)
    Time t = Time(0), t_first = Time(0);
    S h = S(0);  // the step from the sample before
    long rejected = 0;
    bool first = false, active1 = false;
    Matrix<S, 4, 4> m1 = Matrix<S, 4, 4>::Zero();  // stage 1's extension (leading Q x Q)
    Vector<S, 4> n1 = Vector<S, 4>::Zero();
    typename Mechanical::Handover stage2;
  };
  // ... and what the background half hands back: stage 1's estimate and convergence (the torque
  // and stage 2's start, where they carry them).
  struct Feedback {
    Vector<S, 4> eta1 = Vector<S, 4>::Zero();
    bool converged1 = false;
  };
  Latest<Handover> handover_;
  Latest<Feedback> feedback_;
  std::uint32_t handed_ = 0;  // interrupt side: samples handed over since reset()
  long split_rejected_ = 0;   // interrupt side: samples rejected since reset()
  std::uint32_t taken_ = 0;   // background side: seq of the last sample taken
  Time t_taken_ = Time(0);
  typename Mechanical::Estimate stage2_est_;  // background side: stage 2's estimate
  Time start_after1_time_ = Time(0);          // start_after1_ as a time (mu1)
};

template <Real S, int MaxAlphas, int MaxBetas, Real Time>
auto Estimator<S, MaxAlphas, MaxBetas, Time>::update(const Sample& s) -> const Estimate& {
  if (!problems_.ok()) {
    est_.status = SampleStatus::invalid_config;
    return est_;
  }
  if (const SampleStatus why = admit(s); why != SampleStatus::accepted) return reject(why);

  const S e = S(cfg_.pole_pairs) * s.theta;
  const Two c(std::cos(e), std::sin(e));
  const Two i(s.i_alpha, s.i_beta);
  Two u(s.u_alpha, s.u_beta);
  SampleStatus status = SampleStatus::accepted;
  S h = S(-1);
  S mu = S(0);
  if (!started_) {
    started_ = true;
    t_first_ = s.t;
    if (cfg_.compensation.on()) u = compensated(u, i, S(0));
    mu = mu1(s.t);
    on_stage1([&](auto& st) { st.first(i, u, c, mu); });
    status = SampleStatus::first;
  } else {
    h = clock_.step(t_prev_, s.t);
    if (cfg_.compensation.on()) u = compensated(u, i, h);
    mu = mu1(s.t);
    if (!on_stage1([&](auto& st) { return st.step(i, u, c, mu, h); })) {
      status = SampleStatus::out_of_range;
    }
  }
  t_prev_ = s.t;
  gate_stage2(s.t, on_stage1([](const auto& st) { return st.drem().converged(); }));
  // The same stamps: the same step.
  const SampleStatus m = stage2_.update({s.t, s.theta, torque(i, c)}, h).status;
  if (m == SampleStatus::out_of_range) status = m;
  publish(s.t, status, mu > S(0), stage2_.estimate());
  return est_;
}

template <Real S, int MaxAlphas, int MaxBetas, Real Time>
SampleStatus Estimator<S, MaxAlphas, MaxBetas, Time>::update_filters(const Sample& s) {
  const S e = S(cfg_.pole_pairs) * s.theta;
  return filters(s, Two(std::cos(e), std::sin(e)));
}

template <Real S, int MaxAlphas, int MaxBetas, Real Time>
SampleStatus Estimator<S, MaxAlphas, MaxBetas, Time>::update_filters(const Sample& s, S cos_e,
                                                                     S sin_e) {
  if (!(std::isfinite(cos_e) && std::isfinite(sin_e))) {
    ++split_rejected_;
    return SampleStatus::rejected_non_finite;
  }
  return filters(s, Two(cos_e, sin_e));
}

template <Real S, int MaxAlphas, int MaxBetas, Real Time>
SampleStatus Estimator<S, MaxAlphas, MaxBetas, Time>::filters(const Sample& s, const Two& c) {
  if (!problems_.ok()) return SampleStatus::invalid_config;
  if (const SampleStatus why = admit(s); why != SampleStatus::accepted) {
    ++split_rejected_;
    return why;
  }
  feedback_.take();
  const Feedback& fb = feedback_.front();
  Handover& out = handover_.back();

  const Two i(s.i_alpha, s.i_beta);
  Two u(s.u_alpha, s.u_beta);
  S h = S(-1);  // none at the first sample (so no dead-time term either: compensated())
  out.first = !started_;
  if (!started_) {
    started_ = true;
    t_first_ = s.t;
  } else {
    h = clock_.step(t_prev_, s.t);
  }
  if (cfg_.compensation.on()) u = compensated(u, i, h);
  const S mu = mu1(s.t);
  on_stage1([&](auto& st) {
    const auto& x = out.first ? st.filter_first(i, u, c, mu) : st.filter(i, u, c, mu, h);
    out.m1.topLeftCorner(st.Q, st.Q) = x.m;
    out.n1.head(st.Q) = x.n;
  });
  t_prev_ = s.t;
  gate_stage2(s.t, fb.converged1);
  const S tq = torque(i, c, fb.eta1);
  stage2_.filter({s.t, s.theta, tq}, h, out.stage2);
  out.seq = ++handed_;
  out.t = s.t;
  out.t_first = t_first_;
  out.h = h;
  out.rejected = split_rejected_;
  out.active1 = mu > S(0);
  handover_.publish();
  return out.first ? SampleStatus::first : SampleStatus::accepted;
}

template <Real S, int MaxAlphas, int MaxBetas, Real Time>
bool Estimator<S, MaxAlphas, MaxBetas, Time>::update_estimate() {
  if (!problems_.ok() || !handover_.take()) return false;
  const Handover& in = handover_.front();
  // Samples the background half did not take: one step over their time.
  S h = in.h;
  if (in.seq != taken_ + 1) h = S(in.t - (taken_ == 0 ? in.t_first : t_taken_));
  const bool first = in.first;
  SampleStatus status = in.first ? SampleStatus::first : SampleStatus::accepted;
  bool ok = true;
  on_stage1([&](auto& st) {
    using Ext = typename std::decay_t<decltype(st)>::Extended;
    constexpr int q = std::decay_t<decltype(st)>::Q;
    const Ext x{in.m1.template topLeftCorner<q, q>(), in.n1.template head<q>()};
    if (first) {
      st.advance_first(x);
    } else {
      ok = st.advance(x, h);
    }
  });
  if (!ok) status = SampleStatus::out_of_range;
  if (in.stage2.extended) {
    const bool ok2 = stage2_.advance(in.stage2, h, stage2_est_);
    if (!ok2 && !first) status = SampleStatus::out_of_range;
  }
  publish(in.t, status, in.active1, stage2_est_);
  est_.rejected = in.rejected;
  taken_ = in.seq;
  t_taken_ = in.t;
  Feedback& fb = feedback_.back();
  on_stage1([&fb](const auto& st) {
    fb.eta1.head(st.Q) = st.theta();
    fb.converged1 = st.drem().converged();
  });
  feedback_.publish();
  return true;
}

// The project's own build compiles the common instances once (src/instances/pmsm.cpp), as it does
// the friction models' (drem/models/mechanical/estimator.hpp): what update() runs, stage 1's
// first() and step() and the estimator's update(). The interrupt split's halves (update_filters,
// update_estimate, stage 1's filter_first, filter and advance) compile where they are called,
// which few units do, rather than in every build.
#if defined(DREM_PREBUILT_INSTANCES) && defined(__cpp_exceptions)
extern template void Stage1<double, 4, false>::first(const Two&, const Two&, const Two&, double);
extern template bool Stage1<double, 4, false>::step(const Two&, const Two&, const Two&, double,
                                                    double);
extern template void Stage1<double, 4, true>::first(const Two&, const Two&, const Two&, double);
extern template bool Stage1<double, 4, true>::step(const Two&, const Two&, const Two&, double,
                                                   double);
extern template void Stage1<float, 4, false>::first(const Two&, const Two&, const Two&, float);
extern template bool Stage1<float, 4, false>::step(const Two&, const Two&, const Two&, float,
                                                   float);
extern template void Stage1<float, 4, true>::first(const Two&, const Two&, const Two&, float);
extern template bool Stage1<float, 4, true>::step(const Two&, const Two&, const Two&, float, float);
extern template auto Estimator<double, 4, 4, double>::update(const Sample&) -> const Estimate&;
extern template auto Estimator<float, 4, 4, double>::update(const Sample&) -> const Estimate&;
#endif

}  // namespace dremlib::pmsm

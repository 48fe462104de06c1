// Adaptive integration of a plant over one sampling interval, on Boost.Odeint.
//
// A digital controller changes its output only at the control instants t_k; between them the
// plant sees a held (constant) input, so the right-hand side is smooth on [t_k, t_{k+1}) and
// jumps at t_k. AdaptiveIntegrator integrates x' = F(x, t) from t_k to exactly t_{k+1} with the
// embedded Dormand-Prince 5(4) pair (odeint's runge_kutta_dopri5) under step-size control
//
//     err_i <= abs_tol + rel_tol * |x_i|      (odeint's default error checker)
//
// and restarts the stepper at every interval: dopri5 is FSAL (first same as last), and the cached
// last derivative belongs to the previous interval's input, so it must not be reused across the
// jump. The step size is carried over from one interval to the next.
//
// State: any fixed-size container odeint understands (std::array<double, N> here); no heap.
// System: a callable sys(const State& x, State& dxdt, double t), as in odeint's System concept.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

namespace dremlib::sim {

/// Tolerances and limits of the adaptive integrator.
struct IntegratorConfig {
  double abs_tol = 1e-10;                                     ///< absolute error tolerance per step
  double rel_tol = 1e-10;                                     ///< relative error tolerance per step
  double max_step = std::numeric_limits<double>::infinity();  ///< largest step [s]
  std::size_t max_steps_per_interval = 1'000'000;  ///< attempts (accepted + rejected) allowed

  /// Problems with the tolerances, one line each, naming the field ("abs_tol must ..."); empty
  /// when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    if (!(std::isfinite(abs_tol) && abs_tol > 0.0)) {
      problems.push_back("abs_tol must be finite and > 0");
    }
    if (!(std::isfinite(rel_tol) && rel_tol >= 0.0)) {
      problems.push_back("rel_tol must be finite and >= 0");
    }
    if (!(max_step > 0.0)) problems.push_back("max_step must be > 0");
    if (max_steps_per_interval == 0) {
      problems.push_back("max_steps_per_interval must be > 0");
    }
    return problems;
  }
};

template <class State>
class AdaptiveIntegrator {
 public:
  explicit AdaptiveIntegrator(const IntegratorConfig& cfg = {})
      : cfg_(cfg),
        stepper_(boost::numeric::odeint::make_controlled(cfg.abs_tol, cfg.rel_tol, Dopri5{})) {}

  /// Integrates x from t0 to t1 (t1 > t0) in place; ends exactly at t1.
  /// Throws std::runtime_error if the step size collapses (max_steps_per_interval exceeded).
  template <class System>
  void integrate(System&& sys, State& x, double t0, double t1) {
    namespace odeint = boost::numeric::odeint;
    if (!(t1 > t0)) return;
    stepper_.reset();  // discard the FSAL derivative of the previous interval
    if (!(dt_ > 0.0)) dt_ = std::min(t1 - t0, cfg_.max_step);
    const auto rhs = [&sys](const State& xs, State& dxdt, double ts) { sys(xs, dxdt, ts); };
    double t = t0;
    std::size_t attempts = 0;
    while (t < t1) {
      const double remaining = t1 - t;
      const bool clipped = dt_ > remaining;
      double dt = std::min({dt_, remaining, cfg_.max_step});
      const bool last = dt >= remaining;
      if (++attempts > cfg_.max_steps_per_interval) {
        throw std::runtime_error("dremlib::sim::AdaptiveIntegrator: step size collapsed at t = " +
                                 std::to_string(t));
      }
      if (stepper_.try_step(rhs, x, t, dt) == odeint::success) {
        ++accepted_;
        if (last) t = t1;  // land exactly on t1 (t0 + (t1 - t0) may round)
        // A step shortened to land on t1 says nothing about the step the error allows.
        if (!clipped) dt_ = dt;
      } else {
        ++rejected_;
        dt_ = dt;  // reduced by the controller
      }
    }
  }

  std::size_t accepted_steps() const { return accepted_; }
  std::size_t rejected_steps() const { return rejected_; }
  const IntegratorConfig& config() const { return cfg_; }

 private:
  using Dopri5 = boost::numeric::odeint::runge_kutta_dopri5<State>;
  using Controlled = typename boost::numeric::odeint::result_of::make_controlled<Dopri5>::type;

  IntegratorConfig cfg_;
  Controlled stepper_;
  double dt_ = 0.0;
  std::size_t accepted_ = 0;
  std::size_t rejected_ = 0;
};

}  // namespace dremlib::sim

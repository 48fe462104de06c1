// Nomoto ship steering with time-varying coefficients, the example of [Dang2021]
// (docs/references.md).
//
// The paper (Dang, Pyrkin, Bobtsov, Vedyakov 2021, the Nomoto example after Statement 2) writes
// the course dynamics as phi' = omega, omega' = -a omega|omega| + b r and simulates the rate
// equation in the form of its problem statement,
//
//     y' = a(t) f(y) + b(t) u(t),     f(y) = y |y|,
//
// with y the yaw rate [rad/s], u the rudder angle [rad], a(t) = -0.5 t, b(t) = -0.2 t, u = 15 and
// y(0) = 0 (not given in the paper). NomotoPlant is that right-hand side with any
// known trajectories a, b, u (polynomials, sinusoids or exponentials in t, with their derivatives
// for the truth columns) and any f. simulate_nomoto() integrates it with Boost.Odeint's adaptive
// Dormand-Prince 5(4) (AdaptiveIntegrator, which lands exactly on every sample instant) and samples
// at a fixed rate; white Gaussian noise of a given standard deviation can be added to the measured
// y.
//
// An input marked `held` is piecewise constant between samples (u(t) = u(t_k) on [t_k, t_{k+1}),
// a value held by a DAC): the integrator is restarted at every sample, so the jumps are resolved
// exactly. Host only (std::function, std::vector, exceptions).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "drem/sim/adaptive_integrator.hpp"
#include "drem/sim/noise.hpp"

namespace dremlib::sim {

/// A known function of time and its derivatives: value(t, j) = d^j/dt^j of it at t.
class Trajectory {
 public:
  Trajectory() : Trajectory(constant(0.0)) {}
  explicit Trajectory(std::function<double(double, int)> f) : f_(std::move(f)) {}

  /// c0 + c1 t + c2 t^2 + ... (coefficients in rising powers).
  static Trajectory polynomial(std::vector<double> c) {
    return Trajectory([c = std::move(c)](double t, int j) {
      // d^j/dt^j sum_i c_i t^i = sum_{i >= j} c_i i!/(i-j)! t^(i-j), by Horner's rule.
      double sum = 0.0;
      for (int i = static_cast<int>(c.size()) - 1; i >= j; --i) {
        double falling = 1.0;
        for (int m = 0; m < j; ++m) falling *= static_cast<double>(i - m);
        sum = sum * t + c[static_cast<std::size_t>(i)] * falling;
      }
      return sum;
    });
  }
  static Trajectory constant(double c) { return polynomial({c}); }
  /// offset + s sin(omega t) + c cos(omega t).
  static Trajectory sinusoid(double offset, double s, double c, double omega) {
    return Trajectory([=](double t, int j) {
      // The j-th derivative of sin is sin(x + j pi/2), of cos is cos(x + j pi/2).
      const double phase = omega * t + j * 1.5707963267948966;
      const double scale = std::pow(omega, j);
      return (j == 0 ? offset : 0.0) + scale * (s * std::sin(phase) + c * std::cos(phase));
    });
  }
  /// offset + c exp(rate t).
  static Trajectory exponential(double offset, double c, double rate) {
    return Trajectory([=](double t, int j) {
      return (j == 0 ? offset : 0.0) + c * std::pow(rate, j) * std::exp(rate * t);
    });
  }

  double operator()(double t, int derivative = 0) const { return f_(t, derivative); }

 private:
  std::function<double(double, int)> f_;
};

/// The paper's example: a(t) = -0.5 t, b(t) = -0.2 t (coefficients in rising powers), u = 15.
struct NomotoPaper {
  static constexpr std::array<double, 2> a{0.0, -0.5};
  static constexpr std::array<double, 2> b{0.0, -0.2};
  static constexpr double u = 15.0;
};

/// The plant y' = a(t) f(y) + b(t) u(t). Defaults: the paper's example, f(y) = y|y|.
struct NomotoParams {
  /// a(t) [1/rad]
  Trajectory a = Trajectory::polynomial({NomotoPaper::a.begin(), NomotoPaper::a.end()});
  /// b(t) [1/s]
  Trajectory b = Trajectory::polynomial({NomotoPaper::b.begin(), NomotoPaper::b.end()});
  Trajectory u = Trajectory::constant(NomotoPaper::u);  ///< rudder u(t) [rad]
  bool u_held = false;  ///< u piecewise constant between samples (zero-order hold)
  std::function<double(double)> f = [](double y) { return y * std::abs(y); };  ///< f(y)
};

class NomotoPlant {
 public:
  using State = std::array<double, 1>;

  explicit NomotoPlant(NomotoParams p) : p_(std::move(p)) {}

  double f(double y) const { return p_.f(y); }

  /// dy/dt at y and t, with the rudder value u.
  double derivative(double y, double t, double u) const { return p_.a(t) * p_.f(y) + p_.b(t) * u; }

  const NomotoParams& params() const { return p_; }

 private:
  NomotoParams p_;
};

/// What simulate_nomoto() runs.
struct NomotoRun {
  NomotoParams plant{};
  double y0 = 0.0;         ///< y(0) [rad/s]
  double duration = 10.0;  ///< [s]
  double rate = 1000.0;    ///< samples per second
  double noise_std = 0.0;  ///< standard deviation of the white noise on the measured y
  std::uint64_t seed = 1;  ///< noise seed
  IntegratorConfig integrator{1e-12, 1e-12};

  /// Problems, one line each, naming the field (the integrator's as "integrator.abs_tol ...");
  /// empty when usable.
  std::vector<std::string> validate() const {
    std::vector<std::string> problems;
    for (const auto& p : integrator.validate()) problems.push_back("integrator." + p);
    if (!(std::isfinite(y0))) problems.push_back("y0 must be finite");
    if (!(std::isfinite(duration) && duration > 0.0)) {
      problems.push_back("duration must be finite and > 0");
    }
    if (!(std::isfinite(rate) && rate > 0.0)) problems.push_back("rate must be finite and > 0");
    if (!(std::isfinite(noise_std) && noise_std >= 0.0)) {
      problems.push_back("noise_std must be finite and >= 0");
    }
    return problems;
  }
};

/// One sample: what is measured and the truth.
struct NomotoSample {
  double t = 0.0;
  double y = 0.0;             ///< true yaw rate
  double y_measured = 0.0;    ///< y plus noise
  double u = 0.0;             ///< rudder (exact: the input is known)
  std::array<double, 3> a{};  ///< a, a', a'' at t
  std::array<double, 3> b{};  ///< b, b', b'' at t
};

/// Integrates the plant from y0 and hands out the samples t_k = k / rate one at a time,
/// k = 0 .. samples() - 1, samples() = round(duration rate) + 1. Memory does not grow with the run.
class NomotoSimulator {
 public:
  /// Throws std::invalid_argument for a bad run.
  explicit NomotoSimulator(NomotoRun run)
      : run_(std::move(run)), plant_(run_.plant), integrator_(run_.integrator), noise_(run_.seed) {
    if (const auto problems = run_.validate(); !problems.empty()) {
      std::string all = "NomotoSimulator:";
      for (const auto& p : problems) all += " " + p + ";";
      throw std::invalid_argument(all);
    }
    n_ = static_cast<long>(std::llround(run_.duration * run_.rate)) + 1;
    x_[0] = run_.y0;
  }

  long samples() const { return n_; }
  bool done() const { return k_ >= n_; }

  /// The next sample (integrating from the previous one); throws std::runtime_error if the
  /// integrator fails, std::out_of_range past the end.
  NomotoSample next() {
    if (done()) throw std::out_of_range("NomotoSimulator: no more samples");
    const NomotoParams& p = plant_.params();
    const double t = static_cast<double>(k_) / run_.rate;
    if (k_ > 0) {
      const double u_held = p.u(t_prev_);
      const auto rhs = [&](const NomotoPlant::State& xs, NomotoPlant::State& dxdt, double ts) {
        dxdt[0] = plant_.derivative(xs[0], ts, p.u_held ? u_held : p.u(ts));
      };
      integrator_.integrate(rhs, x_, t_prev_, t);
    }
    NomotoSample s;
    s.t = t;
    s.y = x_[0];
    s.y_measured = x_[0] + (run_.noise_std > 0.0 ? noise_(run_.noise_std) : 0.0);
    s.u = p.u(t);
    for (int j = 0; j < 3; ++j) {
      s.a[static_cast<std::size_t>(j)] = p.a(t, j);
      s.b[static_cast<std::size_t>(j)] = p.b(t, j);
    }
    t_prev_ = t;
    ++k_;
    return s;
  }

  const NomotoRun& run() const { return run_; }
  const NomotoPlant& plant() const { return plant_; }

 private:
  NomotoRun run_;
  NomotoPlant plant_;
  AdaptiveIntegrator<NomotoPlant::State> integrator_;
  GaussianNoise noise_;
  NomotoPlant::State x_{};
  long n_ = 0, k_ = 0;
  double t_prev_ = 0.0;
};

/// All samples of a run (NomotoSimulator collected into a vector).
inline std::vector<NomotoSample> simulate_nomoto(const NomotoRun& run) {
  NomotoSimulator sim(run);
  std::vector<NomotoSample> out;
  out.reserve(static_cast<std::size_t>(sim.samples()));
  while (!sim.done()) out.push_back(sim.next());
  return out;
}

}  // namespace dremlib::sim

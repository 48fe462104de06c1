// tests/models/timevarying/cases.hpp: simulated experiments for the timevarying model's tests.
//
// Each case is a plant y' = a(t) f(y) + b(t) u(t) integrated by Boost.Odeint (sim/nomoto.hpp,
// adaptive Dormand-Prince at tolerance 1e-12) and sampled at a fixed rate; the estimator sees the
// samples and its estimates are compared with the closed-form a, b and their derivatives.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "drem/models/timevarying/estimator.hpp"
#include "drem/sim/nomoto.hpp"

namespace dremlib::test {

namespace tv = dremlib::timevarying;

/// An experiment: the plant run and the parameters the model is configured with.
struct Case {
  sim::NomotoRun run;
  tv::Config<double> model;  ///< parameters and settings (converted to float when needed)
};

/// The paper's example ([Dang2021], figures 1-3): a = -0.5 t, b = -0.2 t, u = 15, f = y|y|.
inline Case nomoto(double rate = 1000.0, double noise = 0.0, unsigned seed = 1) {
  Case c;
  c.run.rate = rate;
  c.run.noise_std = noise;
  c.run.seed = seed;
  c.model = tv::Config<double>::paper();
  return c;
}

/// Not in the paper: quadratic a(t), linear b(t), a varying input, y(0) != 0.
inline Case quadratic_a_linear_b() {
  Case c;
  c.run.plant.a = sim::Trajectory::polynomial({-1.0, -0.3, -0.02});
  c.run.plant.b = sim::Trajectory::polynomial({0.5, 0.1});
  c.run.plant.u = sim::Trajectory([](double t, int j) {
    return j == 0 ? 2.0 * std::sin(1.3 * t) + std::sin(0.4 * t) : 0.0;  // only u itself is used
  });
  c.run.y0 = 0.3;
  c.model.add(tv::Parameter<double>::polynomial(2)).add(tv::Parameter<double>::polynomial(1));
  return c;
}

/// Not in the paper: a(t) = -1.5 + 0.5 sin(2 t) + 0.3 cos(2 t) (known omega = 2), constant b.
inline Case sinusoidal_a_constant_b() {
  Case c;
  c.run.plant.a = sim::Trajectory::sinusoid(-1.5, 0.5, 0.3, 2.0);
  c.run.plant.b = sim::Trajectory::constant(0.8);
  c.run.plant.u = sim::Trajectory::constant(1.0);
  c.model.add(tv::Parameter<double>::sinusoid(2.0)).add(tv::Parameter<double>::polynomial(0));
  return c;
}

/// The paper's Corollary, which it does not implement: a(t) = -1 - 0.5 e^(-0.3 t), linear b.
inline Case exponential_a_linear_b() {
  Case c;
  c.run.plant.a = sim::Trajectory::exponential(-1.0, -0.5, -0.3);
  c.run.plant.b = sim::Trajectory::polynomial({0.5, 0.1});
  c.run.plant.u =
      sim::Trajectory([](double t, int j) { return j == 0 ? 1.0 + std::sin(0.9 * t) : 0.0; });
  c.model.add(tv::Parameter<double>::exponential(-0.3)).add(tv::Parameter<double>::polynomial(1));
  return c;
}

/// A case with the library's default settings (every estimator key left out).
inline Case with_defaults(Case c) {
  c.model.estimator = tv::Settings<double>{};
  return c;
}

/// The noisy records the error bars and the refinement are measured on (docs/timevarying.md):
/// defaults, white noise of the given sd on y, the regressor y|y| formed from the noisy y.
struct NamedCase {
  const char* name;
  Case c;
};
inline std::vector<NamedCase> noisy_records() {
  auto noisy = [](Case c, double sd, double duration, double rate) {
    c = with_defaults(c);
    c.run.noise_std = sd;
    c.run.duration = duration;
    c.run.rate = rate;
    return c;
  };
  std::vector<NamedCase> cases = {
      {"nomoto 1 kHz, 1e-3", noisy(nomoto(), 1e-3, 10, 1000)},
      {"nomoto 10 kHz, 1e-2", noisy(nomoto(), 1e-2, 10, 10000)},
      {"quadratic a, 1 kHz, 1e-3, 20 s", noisy(quadratic_a_linear_b(), 1e-3, 20, 1000)},
      {"sinusoidal a, 2 kHz, 1e-2, 20 s", noisy(sinusoidal_a_constant_b(), 1e-2, 20, 2000)},
      {"exponential a, 1 kHz, 1e-3, 20 s", noisy(exponential_a_linear_b(), 1e-3, 20, 1000)},
  };
  auto c = noisy(nomoto(), 1e-3, 10, 1000);
  c.model.estimator.set_lambdas({5, 10, 15, 20, 25});
  cases.push_back({"nomoto 1 kHz, 1e-3, lambdas 5..25", c});
  return cases;
}

/// The same configuration in another scalar type.
template <typename S>
tv::Config<S> convert(const tv::Config<double>& d) {
  tv::Config<S> c;
  c.parameters = d.parameters;
  c.output_hold = d.output_hold;
  for (std::size_t k = 0; k < c.parameter.size(); ++k) {
    const auto& p = d.parameter[k];
    auto& q = c.parameter[k];
    q.generator = p.generator;
    q.degree = p.degree;
    q.omega = static_cast<S>(p.omega);
    q.rate = static_cast<S>(p.rate);
    q.with_offset = p.with_offset;
    q.hold = p.hold;
  }
  const auto& e = d.estimator;
  auto& f = c.estimator;
  for (std::size_t i = 0; i < f.lambdas.size(); ++i) f.lambdas[i] = static_cast<S>(e.lambdas[i]);
  f.lambda_count = e.lambda_count;
  f.extension = e.extension;
  f.forgetting = static_cast<S>(e.forgetting);
  f.initial_error = e.initial_error;
  f.gamma = static_cast<S>(e.gamma);
  f.rho = static_cast<S>(e.rho);
  f.normalized = e.normalized;
  f.normalization = e.normalization;
  f.peak_decay = static_cast<S>(e.peak_decay);
  for (std::size_t i = 0; i < f.prior.size(); ++i) f.prior[i] = static_cast<S>(e.prior[i]);
  f.prior_count = e.prior_count;
  f.refine = e.refine;
  f.sd_lags = e.sd_lags;
  f.sd_block = static_cast<S>(e.sd_block);
  f.sd_block_time_constants = static_cast<S>(e.sd_block_time_constants);
  return c;
}

/// Largest errors of a run over t in [from, to].
struct Errors {
  double a = 0, b = 0;        ///< |a_hat - a|, |b_hat - b|
  double a_d1 = 0, b_d1 = 0;  ///< the first derivatives (when the generators have them)
  double worst() const { return std::max(a, b); }
};

/// Samples of a case (simulated once, reused by the runs that need them).
inline std::vector<sim::NomotoSample> simulate(const Case& c) {
  return sim::simulate_nomoto(c.run);
}

/// Runs the estimator in scalar S, with time stamps in S too, over the samples; f is evaluated
/// from the measured y.
template <typename S = double, typename Observe>
Errors run_estimator(const Case& c, const std::vector<sim::NomotoSample>& data, double from,
                     double to, Observe&& observe) {
  tv::Estimator<S, S> est(convert<S>(c.model));
  Errors e;
  const bool a_moves = c.model.parameter[0].dim() > 1, b_moves = c.model.parameter[1].dim() > 1;
  for (const auto& s : data) {
    const S y = static_cast<S>(s.y_measured);
    const tv::Sample<S, S> sample{
        static_cast<S>(s.t), y, {static_cast<S>(c.run.plant.f(s.y_measured)), static_cast<S>(s.u)}};
    const auto& out = est.update(sample);
    observe(s, out);
    if (s.t < from || s.t > to) continue;
    e.a = std::max(e.a, std::abs(double(out.value(0)) - s.a[0]));
    e.b = std::max(e.b, std::abs(double(out.value(1)) - s.b[0]));
    if (a_moves) e.a_d1 = std::max(e.a_d1, std::abs(double(out.value(0, 1)) - s.a[1]));
    if (b_moves) e.b_d1 = std::max(e.b_d1, std::abs(double(out.value(1, 1)) - s.b[1]));
  }
  return e;
}

template <typename S = double>
Errors run_estimator(const Case& c, const std::vector<sim::NomotoSample>& data, double from,
                     double to = 1e300) {
  return run_estimator<S>(c, data, from, to, [](const auto&, const auto&) {});
}

template <typename S = double>
Errors run_estimator(const Case& c, double from, double to = 1e300) {
  return run_estimator<S>(c, simulate(c), from, to);
}

}  // namespace dremlib::test

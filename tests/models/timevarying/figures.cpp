// Prints every figure quoted in docs/timevarying.md. Not a test: run it by hand,
//   build/tv/tests/models/timevarying/drem_timevarying_figures [seeds]
// (seeds: noise runs per setting, default 20).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cases.hpp"

namespace {

namespace tv = dremlib::timevarying;
using dremlib::test::Case;
using dremlib::test::run_estimator;

Case defaults(Case c) {
  c.model.estimator = tv::Settings<double>{};
  return c;
}

void nomoto_noise_free() {
  std::printf("Nomoto, noise-free: max |error| over t in [3, 10]\n");
  std::printf("  %-10s %-6s %10s %10s %10s %10s\n", "settings", "rate", "a", "b", "a'", "b'");
  for (const bool paper : {true, false}) {
    for (const double rate : {1000.0, 500.0, 100.0}) {
      auto c = dremlib::test::nomoto(rate);
      if (!paper) c = defaults(c);
      const auto e = run_estimator(c, 3.0);
      std::printf("  %-10s %-6g %10.3e %10.3e %10.3e %10.3e\n", paper ? "paper" : "defaults", rate,
                  e.a, e.b, e.a_d1, e.b_d1);
    }
  }
  auto c = dremlib::test::nomoto();
  double w2 = 0, w5 = 0, w10 = 0, d2 = 0, d3 = 0;
  run_estimator(c, dremlib::test::simulate(c), 3.0, 10.0, [&](const auto& s, const auto& out) {
    const long ms = std::lround(s.t * 1000);
    if (ms == 2000) w2 = out.w, d2 = out.delta;
    if (ms == 3000) d3 = out.delta;
    if (ms == 5000) w5 = out.w;
    if (ms == 10000) w10 = out.w;
  });
  std::printf(
      "  paper settings: w(2) = %.6f, w(5) = %.6f, w(10) = %.6f, |Delta(2)| = %.3e, "
      "|Delta(3)| = %.3e\n",
      w2, w5, w10, std::abs(d2), std::abs(d3));
  for (const bool paper : {true, false}) {
    auto c1 = dremlib::test::nomoto();
    if (!paper) c1 = defaults(c1);
    const auto data = dremlib::test::simulate(c1);
    std::printf("  %s in float at 1 kHz: %.3e (double %.3e)\n", paper ? "paper   " : "defaults",
                run_estimator<float>(c1, data, 3.0).worst(),
                run_estimator<double>(c1, data, 3.0).worst());
  }
}

void default_cases() {
  std::printf("\nCases not in the paper, noise-free, 1 kHz: max |error| over t in [5, 10]\n");
  const Case cases[] = {dremlib::test::quadratic_a_linear_b(),
                        dremlib::test::sinusoidal_a_constant_b(),
                        dremlib::test::exponential_a_linear_b()};
  const char* names[] = {"quadratic a, linear b, varying u", "sinusoidal a, constant b",
                         "exponential a, linear b"};
  for (int i = 0; i < 3; ++i) {
    const auto data = dremlib::test::simulate(cases[i]);
    const auto d = run_estimator(cases[i], data, 5.0);
    const auto f = run_estimator<float>(cases[i], data, 5.0);
    Case p = cases[i];
    p.model.estimator = tv::Settings<double>::paper();
    const auto e = run_estimator(p, data, 5.0);
    std::printf("  %-34s defaults: a %.3e b %.3e a' %.3e | float %.3e | paper settings %.3e\n",
                names[i], d.a, d.b, d.a_d1, f.worst(), e.worst());
  }
}

struct Setting {
  std::string name;
  tv::Settings<double> s;
};

void noise(int seeds) {
  std::printf(
      "\nNomoto, white noise of std 1e-3 on y, %d seeds: mean (and worst) over seeds of\n"
      "max |a_hat - a|, max |b_hat - b| over t in [3, 10]\n",
      seeds);
  std::vector<Setting> settings;
  settings.push_back(
      {"paper (lambdas 1..4, gamma 1000 raw, rho 1)", tv::Settings<double>::paper()});
  settings.push_back({"defaults (lambdas 1..5)", tv::Settings<double>{}});
  {
    tv::Settings<double> s;
    s.refine = tv::Refine::none;
    settings.push_back({"defaults, refine none (the finite-time estimate)", s});
  }
  {
    tv::Settings<double> s;
    s.set_lambdas({5, 10, 15, 20, 25});
    s.gamma = 0.5;
    s.refine = tv::Refine::none;
    settings.push_back({"refine none, lambdas 5,10,15,20,25, gamma 0.5", s});
  }
  {
    tv::Settings<double> s;
    s.set_lambdas({5, 10, 15, 20, 25});
    settings.push_back({"lambdas 5,10,15,20,25", s});
  }
  {
    tv::Settings<double> s;
    s.gamma = 0.5;
    s.refine = tv::Refine::none;
    settings.push_back({"refine none, gamma 0.5", s});
  }
  {
    tv::Settings<double> s;
    s.gamma = 5;
    s.refine = tv::Refine::none;
    settings.push_back({"refine none, gamma 5", s});
  }
  {
    tv::Settings<double> s;
    s.initial_error = false;
    settings.push_back({"defaults without initial_error", s});
  }
  {
    tv::Settings<double> s;
    s.extension = tv::Extension::none;
    s.refine = tv::Refine::none;
    settings.push_back({"defaults without extension (instantaneous)", s});
  }
  {
    tv::Settings<double> s;
    s.forgetting = 0.1;
    settings.push_back({"defaults, forgetting 0.1", s});
  }
  {
    tv::Settings<double> s;
    s.normalization = tv::Normalization::peak;
    s.refine = tv::Refine::none;
    settings.push_back({"refine none, peak normalisation, gamma 1", s});
  }
  {
    tv::Settings<double> s;
    s.normalization = tv::Normalization::peak;
    s.gamma = 10;
    s.refine = tv::Refine::none;
    settings.push_back({"refine none, peak normalisation, gamma 10", s});
  }
  std::vector<double> sa(settings.size()), sb(settings.size()), worst(settings.size());
  for (int seed = 1; seed <= seeds; ++seed) {
    auto c = dremlib::test::nomoto(1000.0, 1e-3, static_cast<unsigned>(seed));
    const auto data = dremlib::test::simulate(c);
    for (std::size_t i = 0; i < settings.size(); ++i) {
      c.model.estimator = settings[i].s;
      const auto e = run_estimator(c, data, 3.0);
      sa[i] += e.a / seeds;
      sb[i] += e.b / seeds;
      worst[i] = std::max(worst[i], e.worst());
    }
  }
  for (std::size_t i = 0; i < settings.size(); ++i) {
    std::printf("  %-55s a %.3e  b %.3e  (worst %.3e)\n", settings[i].name.c_str(), sa[i], sb[i],
                worst[i]);
  }
}

// The Cramer-Rao bound of (a0, a1, b0, b1) from y sampled at 1 kHz with white noise of std 1e-3:
// Fisher information sum_k s_k s_k^T / sigma^2, s = dy/dtheta by forward sensitivities (RK4 with
// 10 sub-steps per sample), independent of the estimator.
void cramer_rao() {
  const double h = 1e-3, sigma = 1e-3;
  const int sub = 10;
  using V = Eigen::Matrix<double, 5, 1>;  // y and its sensitivities to a0, a1, b0, b1
  auto rhs = [](double t, const V& x) {
    const double y = x(0), f = y * std::abs(y), dfdy = 2 * std::abs(y), a = -0.5 * t, u = 15.0;
    const double j = a * dfdy;
    V d;
    d << a * f - 0.2 * t * u, j * x(1) + f, j * x(2) + t * f, j * x(3) + u, j * x(4) + t * u;
    return d;
  };
  V x = V::Zero();
  Eigen::Matrix4d info = Eigen::Matrix4d::Zero();
  double t = 0;
  for (int k = 0; k < 10000; ++k) {
    const double d = h / sub;
    for (int j = 0; j < sub; ++j) {
      const V k1 = rhs(t, x), k2 = rhs(t + d / 2, x + d / 2 * k1),
              k3 = rhs(t + d / 2, x + d / 2 * k2), k4 = rhs(t + d, x + d * k3);
      x += d / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += d;
    }
    const Eigen::Vector4d s = x.tail<4>();
    info += s * s.transpose() / (sigma * sigma);
  }
  const Eigen::Matrix4d cov = info.inverse();
  std::printf("\nCramer-Rao bound (any unbiased estimator from the same data): std of\n");
  for (const double at : {3.0, 5.0, 10.0}) {
    const Eigen::Vector4d ca(1, at, 0, 0), cb(0, 0, 1, at);
    std::printf("  a(%g) %.3e  b(%g) %.3e\n", at, std::sqrt(ca.dot(cov * ca)), at,
                std::sqrt(cb.dot(cov * cb)));
  }
}

// The refinement against the finite-time estimate alone on the noisy records: RMS error of every
// generator state over the last fifth of the record, over the seeds.
void refinement(int seeds) {
  std::printf(
      "\nRefinement: RMS error of every state over the last fifth, %d seeds: refine rls, "
      "none, their ratio\n",
      seeds);
  for (const auto& [name, c] : dremlib::test::noisy_records()) {
    double sq[2] = {0, 0};
    for (int seed = 1; seed <= seeds; ++seed) {
      auto d = c;
      d.run.seed = static_cast<unsigned>(seed);
      for (int m = 0; m < 2; ++m) {
        d.model.estimator.refine = m == 0 ? tv::Refine::rls : tv::Refine::none;
        tv::Estimator<double> est(d.model);
        dremlib::sim::NomotoSimulator simulator(d.run);
        double acc = 0;
        long n = 0;
        for (long k = 0; k < simulator.samples(); ++k) {
          const auto s = simulator.next();
          const auto& e = est.update({s.t, s.y_measured, {d.run.plant.f(s.y_measured), s.u}});
          if (s.t < 0.8 * d.run.duration) continue;
          for (int p = 0; p < e.parameters; ++p) {
            for (int j = 0; j < e.dim[static_cast<std::size_t>(p)]; ++j) {
              acc += std::pow(e.value(p, j) - (p == 0 ? s.a : s.b)[static_cast<std::size_t>(j)], 2);
            }
          }
          ++n;
        }
        sq[m] += acc / static_cast<double>(n) / seeds;
      }
    }
    std::printf("  %-36s %.3e  %.3e  %.2f\n", name, std::sqrt(sq[0]), std::sqrt(sq[1]),
                std::sqrt(sq[0] / sq[1]));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  nomoto_noise_free();
  default_cases();
  noise(seeds > 0 ? seeds : 20);
  cramer_rao();
  refinement(seeds > 0 ? seeds : 20);
  return 0;
}

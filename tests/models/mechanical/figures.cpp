// The figures of docs/mechanical.md's "Error bars" and "Model fit" sections that the tests do not
// print (not a test: build drem_mechanical_figures and run it; scripts/test does not compile it).
//
//   drem_mechanical_figures RATE AXIS MODEL NOISE [PRESET TC LAGS FIRST_SEED SEEDS SECONDS]
//     RATE [Hz]; AXIS viscous | coulomb (sim/axis.hpp, reversing_torque); MODEL viscous | coulomb
//     | asymmetric; NOISE: white Gaussian torque noise [N m]; PRESET default | measured; TC: the
//     error bars' block in slowest time constants; LAGS; seeds FIRST_SEED .. +SEEDS-1
//
// prints, over the seeds, RMS sd / RMS error, the +-2 sd coverage, the mean relative error and sd
// of j, f and tau_L, the mean noise_sd / NOISE (with NOISE 0: noise_sd itself), and fit's mean,
// min and max.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "drem/models/mechanical/mechanical.hpp"
#include "drem/sim/axis.hpp"
#include "drem/sim/noise.hpp"

int main(int argc, char** argv) {
  using namespace dremlib;
  if (argc < 5) {
    std::fprintf(stderr,
                 "usage: %s RATE viscous|coulomb MODEL NOISE [default|measured TC LAGS "
                 "FIRST_SEED SEEDS SECONDS]\n",
                 argv[0]);
    return 2;
  }
  const double rate = std::atof(argv[1]);
  const bool coulomb_axis = std::string(argv[2]) == "coulomb";
  const std::string model = argv[3];
  const double sd = std::atof(argv[4]);
  const bool measured = argc > 5 && std::string(argv[5]) == "measured";
  const double tc = argc > 6 ? std::atof(argv[6]) : 1.0;
  const int lags = argc > 7 ? std::atoi(argv[7]) : 8;
  const int first = argc > 8 ? std::atoi(argv[8]) : 1;
  const int seeds = argc > 9 ? std::atoi(argv[9]) : 20;
  const double seconds = argc > 10 ? std::atof(argv[10]) : 20.0;
  sim::AxisParameters p;
  if (!coulomb_axis) p.f_c = p.f_s = 0.0;
  const auto rec = sim::simulate_axis(p, sim::reversing_torque, rate, seconds);
  const double truth[3] = {p.j, p.f_pos, p.tau_L};
  double se[3] = {0, 0, 0}, ss[3] = {0, 0, 0}, cover[3] = {0, 0, 0};
  double noise = 0, fit = 0, fit_min = 1e300, fit_max = 0, rel[3] = {0, 0, 0}, bias[3] = {0, 0, 0};
  for (int seed = first; seed < first + seeds; ++seed) {
    auto cfg = measured ? mechanical::Config<double>::measured() : mechanical::Config<double>{};
    cfg.friction = model == "coulomb"      ? mechanical::Friction::coulomb
                   : model == "asymmetric" ? mechanical::Friction::asymmetric
                                           : mechanical::Friction::viscous;
    cfg.drem.sd_block_time_constants = tc;
    cfg.drem.sd_lags = lags;
    mechanical::Estimator<double> est(cfg);
    sim::GaussianNoise n(static_cast<std::uint64_t>(seed));
    for (const auto& a : rec) est.update({a.t, a.theta, a.torque + n(sd)});
    const auto& e = est.estimate();
    const auto b = est.error_bars();
    const double v[3] = {e.j, e.f, e.tau_L}, s[3] = {b.j, b.f, b.tau_L};
    for (int i = 0; i < 3; ++i) {
      const double err = v[i] - truth[i];
      se[i] += err * err;
      ss[i] += s[i] * s[i];
      cover[i] += std::abs(err) <= 2.0 * s[i] ? 1.0 : 0.0;
      rel[i] += s[i] / truth[i];
      bias[i] += err / truth[i];
    }
    noise += sd > 0 ? b.noise_sd / sd : b.noise_sd;
    fit += b.fit;
    fit_min = std::min(fit_min, b.fit);
    fit_max = std::max(fit_max, b.fit);
  }
  std::printf("%g Hz, %s axis, %s model, noise %g, %s, block %g tc, %d lags, seeds %d-%d:\n", rate,
              coulomb_axis ? "coulomb" : "viscous", model.c_str(), sd,
              measured ? "measured" : "default", tc, lags, first, first + seeds - 1);
  const char* names[3] = {"j", "f", "tau_L"};
  for (int i = 0; i < 3; ++i) {
    std::printf(
        "  %-5s sd/RMS error %.2f, cover %.0f %%, mean error %+.2e, mean sd %.2e (relative)\n",
        names[i], std::sqrt(ss[i] / se[i]), 100.0 * cover[i] / seeds, bias[i] / seeds,
        rel[i] / seeds);
  }
  std::printf("  noise_sd%s %.4g, fit %.3g [%.3g, %.3g]\n", sd > 0 ? " / noise" : "", noise / seeds,
              fit / seeds, fit_min, fit_max);
  return 0;
}

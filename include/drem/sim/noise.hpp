// Reproducible uniform measurement noise.
//
// UniformNoise draws n ~ U(-a, a) from a seeded std::mt19937_64. The standard fixes the engine's
// output sequence bit for bit but not the algorithm of std::uniform_real_distribution, so the
// mapping to [-a, a) is written out here: n = a (2 k 2^-53 - 1) with k the top 53 bits of one
// engine output. Hence a seed gives the same noise on every platform and standard library.
//
// Units: those of the amplitude a. Mean 0, variance a^2 / 3.
//
// GaussianNoise draws N(0, sd^2) by Box-Muller on UniformNoise's 53-bit samples (so it too is the
// same on every platform), two values per pair of uniform draws.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace dremlib::sim {

class UniformNoise {
 public:
  explicit UniformNoise(std::uint64_t seed = 1) : engine_(seed) {}

  /// A sample of U[0, 1) with 53 random bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// A sample of U[-a, a) (a >= 0; a = 0 gives 0 but still advances the engine, so switching one
  /// noise source off leaves the others' sequences unchanged).
  double operator()(double a) { return a * (2.0 * unit() - 1.0); }

  void seed(std::uint64_t s) { engine_.seed(s); }

 private:
  std::mt19937_64 engine_;
};

class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) : uniform_(seed) {}

  /// A sample of N(0, sd^2).
  double operator()(double sd) {
    if (has_spare_) {
      has_spare_ = false;
      return sd * spare_;
    }
    // 1 - unit() lies in (0, 1], so the logarithm is finite.
    const double r = std::sqrt(-2.0 * std::log(1.0 - uniform_.unit()));
    const double a = 2.0 * std::numbers::pi * uniform_.unit();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return sd * r * std::cos(a);
  }

 private:
  UniformNoise uniform_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace dremlib::sim

// Writes the recorded samples the embedded program runs on, as a C++ include (float literals in
// exponent form, so that host and target read the very same floats):
// - the paper's PMSM drive ([Pyrkin2023]) at 20 kHz, as a drive's firmware would sample it, with
//   the paper's measurement noise, for 0.7 s, with the motor's pole pairs and flux linkage;
// - the chirp of [Korotina2020]'s example (n = 3, A = 1.5, w0 = 2.1, from t0 = 1 s) at 10 kHz
//   with white noise of 1 % of A (the chirp_update_defaults workload's), 3 s;
// - the Nomoto example of [Dang2021] (a = -0.5 t, b = -0.2 t, u = 15, f = y|y|) at 1 kHz, 10 s.
#include <cstdio>

#include "drem/sim/chirp.hpp"
#include "drem/sim/noise.hpp"
#include "drem/sim/nomoto.hpp"
#include "drem/sim/pmsm_drive.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.inc\n", argv[0]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "w");
  if (f == nullptr) {
    std::perror(argv[1]);
    return 2;
  }
  dremlib::sim::DriveConfig cfg = dremlib::sim::DriveConfig::paper();
  cfg.control_rate = 20e3;
  dremlib::sim::PmsmDrive drive(cfg);
  const int n = 14000;
  std::fprintf(f, "constexpr int count = %d;\nconstexpr double rate = %.17g;\n", n,
               cfg.control_rate);
  // The motor's pole pairs and flux linkage, from which the program forms the electromagnetic
  // torque for the mechanical model.
  std::fprintf(f, "constexpr int pole_pairs = %d;\nconstexpr double lambda_m = %.17g;\n",
               cfg.motor.pole_pairs, cfg.motor.lambda_m);
  std::fprintf(f, "// theta, i_alpha, i_beta, u_alpha, u_beta at t = k / rate\n");
  std::fprintf(f, "const float data[][5] = {\n");
  for (int k = 0; k < n; ++k) {
    const auto s = drive.step();
    std::fprintf(f, "{%.9ef, %.9ef, %.9ef, %.9ef, %.9ef},\n", s.theta, s.i_alpha, s.i_beta,
                 s.u_alpha, s.u_beta);
  }
  std::fprintf(f, "};\n");

  const dremlib::sim::PowerLawChirp chirp{};
  dremlib::sim::GaussianNoise noise(1);
  const int chirp_n = 30001;
  std::fprintf(f, "constexpr int chirp_count = %d;\nconstexpr double chirp_rate = 10000;\n",
               chirp_n);
  std::fprintf(f, "constexpr double chirp_t0 = 1;\n// y at t = chirp_t0 + k / chirp_rate\n");
  std::fprintf(f, "const float chirp_y[] = {\n");
  for (int k = 0; k < chirp_n; ++k) {
    const long double t = 1.0L + static_cast<long double>(k) / 10000.0L;
    std::fprintf(f, "%.9ef,\n", static_cast<float>(chirp.value(t) + noise(0.015)));
  }
  std::fprintf(f, "};\n");

  const auto nomoto = dremlib::sim::simulate_nomoto(dremlib::sim::NomotoRun{});
  std::fprintf(f, "constexpr int nomoto_count = %d;\nconstexpr double nomoto_rate = 1000;\n",
               static_cast<int>(nomoto.size()));
  std::fprintf(f, "// y, u at t = k / nomoto_rate\nconst float nomoto_data[][2] = {\n");
  for (const auto& r : nomoto) std::fprintf(f, "{%.9ef, %.9ef},\n", r.y_measured, r.u);
  std::fprintf(f, "};\n");
  return std::fclose(f) == 0 ? 0 : 1;
}

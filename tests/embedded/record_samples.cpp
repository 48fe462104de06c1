// Writes the recorded samples the embedded program runs on, as a C++ include (float literals in
// exponent form, so that host and target read the very same floats): the paper's PMSM drive
// ([Pyrkin2023]) at 20 kHz, as a drive's firmware would sample it, with the paper's measurement
// noise, for 0.7 s, with the motor's pole pairs and flux linkage.
#include <cstdio>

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
  return std::fclose(f) == 0 ? 0 : 1;
}

// Writes the recorded samples the embedded program runs on, as a C++ include (float literals
// in exponent form, so that host and target read the very same floats).
#include <cmath>
#include <cstdio>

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
  const int n = 4000;
  const double h = 1e-3;
  std::fprintf(f, "constexpr int count = %d;\nconstexpr float h = %.9ef;\n", n, h);
  std::fprintf(f, "const float data[][4] = {\n");
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const double p0 = std::sin(t), p1 = std::cos(2 * t), p2 = 1.0;
    const double y = p0 + 2 * p1 + 3 * p2;
    std::fprintf(f, "{%.9ef, %.9ef, %.9ef, %.9ef},\n", p0, p1, p2, y);
  }
  std::fprintf(f, "};\n");
  return std::fclose(f) == 0 ? 0 : 1;
}

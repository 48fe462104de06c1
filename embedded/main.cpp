// embedded/main.cpp: the target program. Runs the estimator over the recorded samples and prints
// its estimates as float bit patterns through semihosting (see program.hpp for what it runs).
#include <cstdint>

#include "program.hpp"
#include "semihosting.hpp"

extern "C" std::uint32_t drem_stack_high_water();

namespace {
struct SemihostSink {
  void line(const char* s) { dremlib::embedded::write(s); }
};
}  // namespace

extern "C" int app_main() {
  SemihostSink sink;
  const int rc = dremlib::embedded::run_program(sink);
  char buf[48] = "stack_bytes ";
  char* p = dremlib::embedded::put_uint(buf + 12, drem_stack_high_water());
  *p++ = '\n';
  *p = '\0';
  sink.line(buf);
  return rc;
}

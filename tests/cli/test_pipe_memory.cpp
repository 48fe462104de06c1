// Streams 10 million rows of a pmsm-shaped input (t, theta, i_alpha, i_beta, u_alpha, u_beta)
// through a pipe into `drem estimate` and out through another pipe, and checks that every row
// comes out and the command's peak resident memory (wait4 ru_maxrss) stays below 50 MB.
// The `echo` model measures the framework alone; the `pmsm` case runs once that model exists.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "run_drem.hpp"

namespace {

constexpr long rows = 10'000'000;
constexpr long max_rss_kb = 50 * 1024;

struct Streamed {
  long lines = 0;
  long max_rss_kb = 0;
  int exit_code = -1;
  double seconds = 0;
  std::string err;
};

// Writes the header and `rows` rows to fd, then closes it.
void generate(int fd) {
  constexpr int period = 1000;
  std::array<std::string, period> theta, ia, ib, ua, ub;
  for (int j = 0; j < period; ++j) {
    const double ph = 2 * M_PI * j / period;
    const auto fmt = [](double v) {
      char b[32];
      return std::string(b, std::to_chars(b, b + sizeof b, v, std::chars_format::fixed, 6).ptr);
    };
    theta[j] = fmt(ph);
    ia[j] = fmt(2.5 * std::cos(4 * ph));
    ib[j] = fmt(2.5 * std::sin(4 * ph));
    ua[j] = fmt(24 * std::cos(4 * ph + 0.3));
    ub[j] = fmt(24 * std::sin(4 * ph + 0.3));
  }
  std::string buf = "t,theta,i_alpha,i_beta,u_alpha,u_beta\n";
  buf.reserve(1 << 17);
  const auto flush = [&] {
    const char* p = buf.data();
    std::size_t n = buf.size();
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w <= 0) return false;
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    buf.clear();
    return true;
  };
  char num[24];
  for (long k = 0; k < rows; ++k) {
    const int j = static_cast<int>(k % period);
    buf.append(num, std::to_chars(num, num + sizeof num, k).ptr);
    buf += "e-5,";
    buf += theta[j];
    buf += ',';
    buf += ia[j];
    buf += ',';
    buf += ib[j];
    buf += ',';
    buf += ua[j];
    buf += ',';
    buf += ub[j];
    buf += '\n';
    if (buf.size() > (1 << 16) && !flush()) break;
  }
  flush();
  ::close(fd);
}

Streamed stream(const std::vector<std::string>& args) {
  ::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2], err[2];
  if (::pipe2(in, O_CLOEXEC) || ::pipe2(out, O_CLOEXEC) || ::pipe2(err, O_CLOEXEC)) return {};
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(in[0], 0);
    ::dup2(out[1], 1);
    ::dup2(err[1], 2);
    std::vector<char*> argv;
    static std::string exe = DREM_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  ::close(err[1]);
  std::thread writer(generate, in[1]);
  Streamed s;
  std::thread errs([&] {
    char b[4096];
    ssize_t n;
    while ((n = ::read(err[0], b, sizeof b)) > 0) s.err.append(b, static_cast<std::size_t>(n));
  });
  std::vector<char> b(1 << 16);
  ssize_t n;
  while ((n = ::read(out[0], b.data(), b.size())) > 0) {
    for (ssize_t i = 0; i < n; ++i) s.lines += b[static_cast<std::size_t>(i)] == '\n';
  }
  writer.join();
  errs.join();
  ::close(out[0]);
  ::close(err[0]);
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.max_rss_kb = ru.ru_maxrss;
  s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return s;
}

void check(const Streamed& s) {
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(s.lines, rows + 1);  // header and every row
  EXPECT_LT(s.max_rss_kb, max_rss_kb) << "peak RSS " << s.max_rss_kb << " kB";
  EXPECT_LT(s.seconds, 60.0);
  std::printf(
      "[ measured ] %ld rows in %.2f s (%.2f M rows/s, generator included), peak RSS %ld kB\n",
      rows, s.seconds, rows / s.seconds / 1e6, s.max_rss_kb);
}

TEST(CliPipeMemory, ten_million_rows_through_the_framework_stay_below_50_mb) {
  const auto s = stream({"estimate", "echo", "--input", "-", "--set",
                         "columns=[\"theta\",\"i_alpha\",\"i_beta\",\"u_alpha\",\"u_beta\"]"});
  check(s);
}

TEST(CliPipeMemory, ten_million_pmsm_rows_stay_below_50_mb) {
  const auto listed = dremtest::run_drem({"list"});
  if (listed.out.find("model     pmsm") == std::string::npos) {
    GTEST_SKIP() << "`drem list` shows no pmsm model: this build of drem has none";
  }
  const auto s = stream({"estimate", "pmsm", "--input", "-", "--set", "motor.pole_pairs=4"});
  check(s);
}

}  // namespace

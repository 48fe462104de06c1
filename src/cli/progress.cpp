#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace dremcli {

Progress::Progress(bool enabled, std::uint64_t total_bytes)
    : enabled_(enabled),
      total_(total_bytes),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

bool Progress::should_show(int output_fd) {
  return ::isatty(STDERR_FILENO) == 1 && ::isatty(output_fd) != 1;
}

void Progress::draw(std::uint64_t rows, std::uint64_t bytes) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double rate = secs > 0 ? static_cast<double>(rows) / secs : 0.0;
  char line[128];
  int n = std::snprintf(line, sizeof line, "\rdrem: %llu rows, %.2f M rows/s",
                        static_cast<unsigned long long>(rows), rate / 1e6);
  if (total_ > 0 && n > 0 && static_cast<std::size_t>(n) < sizeof line) {
    const double pct = 100.0 * static_cast<double>(bytes) / static_cast<double>(total_);
    n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ", %.0f %%", pct);
  }
  if (n > 0) {
    if (::write(STDERR_FILENO, line, static_cast<std::size_t>(n)) < 0) enabled_ = false;
    drawn_ = true;
  }
}

void Progress::done() {
  if (!drawn_) return;
  drawn_ = false;
  static constexpr char erase[] = "\r\033[K";
  if (::write(STDERR_FILENO, erase, sizeof erase - 1) < 0) enabled_ = false;
}

}  // namespace dremcli

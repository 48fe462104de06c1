// A progress line on stderr for long runs: rows, rows/s and, when the input's size is known,
// percent. Shown only when stderr is a terminal (and the output is not that terminal), refreshed
// at most 5 times a second, erased at the end; otherwise silent.
#pragma once

#include <chrono>
#include <cstdint>

namespace dremcli {

class Progress {
 public:
  // enabled: whether to draw at all (see should_show). total_bytes: 0 when unknown.
  Progress(bool enabled, std::uint64_t total_bytes);
  ~Progress() { done(); }

  // Call once per row; cheap (looks at the clock every 16384 rows).
  void tick(std::uint64_t rows, std::uint64_t bytes) {
    if (!enabled_ || (rows & 0x3FFF) != 0) return;
    draw(rows, bytes);
  }
  // Erases the line.
  void done();

  // stderr is a terminal and output_fd is not a terminal.
  static bool should_show(int output_fd);

 private:
  void draw(std::uint64_t rows, std::uint64_t bytes);

  bool enabled_;
  bool drawn_ = false;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace dremcli

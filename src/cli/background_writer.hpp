// Rows written by a second thread: number formatting (the costliest part of a run after parsing)
// overlaps with reading and estimation. The rows go, in order, to a CsvWriter through a fixed ring
// of blocks of raw doubles, so memory stays constant; the thread writes as soon as it has rows, and
// flushes its CsvWriter whenever it has caught up, so rows reach the reader downstream promptly.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "csv.hpp"

namespace dremcli {

class BackgroundCsvWriter {
 public:
  // Rows of `width` values go to sink (whose header must already be written).
  BackgroundCsvWriter(CsvWriter& sink, std::size_t width);
  // Writes what is left and joins the thread (errors ignored: call flush() to see them).
  ~BackgroundCsvWriter();
  BackgroundCsvWriter(const BackgroundCsvWriter&) = delete;
  BackgroundCsvWriter& operator=(const BackgroundCsvWriter&) = delete;

  void write_row(std::span<const double> row) {
    std::memcpy(cur_ + fill_ * width_, row.data(), width_ * sizeof(double));
    if (++fill_ == rows_per_block_) submit();
  }
  // Hands the rows so far to the thread without waiting for them to be written.
  void submit();
  // Waits until every row so far is written and flushed; an I/O error is rethrown here.
  void flush();

 private:
  static constexpr std::size_t ring = 4;
  struct Block {
    std::vector<double> values;
    std::size_t rows = 0;
  };
  void run();
  void acquire();  // waits for a free block for cur_
  void rethrow_if_failed();

  CsvWriter& sink_;
  std::size_t width_;
  std::size_t rows_per_block_;
  Block blocks_[ring];
  double* cur_ = nullptr;
  std::size_t fill_ = 0;

  std::mutex m_;
  std::condition_variable to_writer_, to_main_;
  std::uint64_t submitted_ = 0;  // blocks handed over
  std::uint64_t written_ = 0;    // blocks written (and flushed when the thread caught up)
  bool done_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace dremcli

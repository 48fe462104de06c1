// Rows parsed by a second thread: on a regular file, CsvReader::next (splitting the fields,
// std::from_chars and the checks) runs ahead of the estimator, on the other core. The rows come
// back in order with exactly what CsvReader::next gives (status, values, the line, the message
// of a bad row) through a fixed ring of blocks, so memory stays constant; an exception from the
// reader (an I/O error) is rethrown after the rows before it. Only for regular files: their reads
// never wait for a writer, so a stop signal (handled by the main thread) never finds the reading
// thread blocked, and there is no input pause after which rows must be flushed downstream.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "csv.hpp"

namespace dremcli {

class BackgroundCsvReader {
 public:
  using Row = CsvReader::Row;

  // source: header read and columns selected; rows of `width` values (the selected columns).
  BackgroundCsvReader(CsvReader& source, std::size_t width);
  // Stops the reading thread and joins it.
  ~BackgroundCsvReader();
  BackgroundCsvReader(const BackgroundCsvReader&) = delete;
  BackgroundCsvReader& operator=(const BackgroundCsvReader&) = delete;

  // As CsvReader's.
  Row next(std::span<double> values);
  const std::string& error() const { return error_; }
  std::uint64_t line() const { return line_; }
  std::uint64_t bytes_read() const { return bytes_; }
  const std::string& name() const { return source_.name(); }
  std::uint64_t size() const { return source_.size(); }
  // Called just before next() waits for the reading thread.
  void on_refill(std::function<void()> f) { on_wait_ = std::move(f); }

 private:
  static constexpr std::size_t ring = 4;
  struct Block {
    std::vector<double> values;
    std::vector<Row> status;
    std::vector<std::uint64_t> lines;
    std::vector<std::size_t> message;  // for a bad row: its index in messages
    std::vector<std::string> messages;
    std::size_t rows = 0;
    std::uint64_t bytes = 0;   // the source's bytes_read() after the block's last row
    bool end = false;          // the source has no more rows after this block
    std::exception_ptr error;  // thrown by the source after the block's rows
  };
  void run();
  bool take_next_block();  // false: the end (or the error) was reached

  CsvReader& source_;
  std::size_t width_;
  std::size_t rows_per_block_;
  Block blocks_[ring];

  // The main thread's side: the block it reads and its position in it.
  const Block* cur_ = nullptr;
  std::size_t pos_ = 0;
  std::string error_;
  std::uint64_t line_ = 0;
  std::uint64_t bytes_ = 0;
  std::function<void()> on_wait_;

  std::mutex m_;
  std::condition_variable to_reader_, to_main_;
  std::uint64_t produced_ = 0;  // blocks filled
  std::uint64_t consumed_ = 0;  // blocks handed back by the main thread
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace dremcli

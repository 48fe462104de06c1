#include "background_writer.hpp"

#include <algorithm>

#include "worker_thread.hpp"

namespace dremcli {

BackgroundCsvWriter::BackgroundCsvWriter(CsvWriter& sink, std::size_t width)
    : sink_(sink),
      width_(std::max<std::size_t>(width, 1)),
      rows_per_block_(std::max<std::size_t>(32768 / width_, 64)) {
  for (auto& b : blocks_) b.values.resize(rows_per_block_ * width_);
  cur_ = blocks_[0].values.data();
  thread_ = start_worker_thread([this] { run(); });
}

BackgroundCsvWriter::~BackgroundCsvWriter() {
  try {
    flush();
  } catch (...) {
  }
  {
    std::lock_guard lock(m_);
    done_ = true;
  }
  to_writer_.notify_one();
  thread_.join();
}

void BackgroundCsvWriter::rethrow_if_failed() {
  if (error_) std::rethrow_exception(error_);
}

void BackgroundCsvWriter::acquire() {
  std::unique_lock lock(m_);
  to_main_.wait(lock, [this] { return submitted_ - written_ < ring || error_; });
  rethrow_if_failed();
  cur_ = blocks_[submitted_ % ring].values.data();
}

void BackgroundCsvWriter::submit() {
  if (fill_ == 0) return;
  {
    std::lock_guard lock(m_);
    rethrow_if_failed();
    blocks_[submitted_ % ring].rows = fill_;
    ++submitted_;
  }
  to_writer_.notify_one();
  fill_ = 0;
  acquire();
}

void BackgroundCsvWriter::flush() {
  submit();
  std::unique_lock lock(m_);
  to_main_.wait(lock, [this] { return written_ == submitted_ || error_; });
  rethrow_if_failed();
}

void BackgroundCsvWriter::run() {
  for (;;) {
    std::uint64_t next;
    {
      std::unique_lock lock(m_);
      to_writer_.wait(lock, [this] { return written_ < submitted_ || done_; });
      if (written_ == submitted_) return;  // done, nothing left
      next = written_;
    }
    Block& b = blocks_[next % ring];
    try {
      for (std::size_t r = 0; r < b.rows; ++r) {
        sink_.write_row(std::span<const double>(b.values.data() + r * width_, width_));
      }
      bool caught_up;
      {
        std::lock_guard lock(m_);
        caught_up = submitted_ == next + 1;
      }
      if (caught_up) sink_.flush();
    } catch (...) {
      std::lock_guard lock(m_);
      error_ = std::current_exception();
      to_main_.notify_all();
      return;
    }
    {
      std::lock_guard lock(m_);
      written_ = next + 1;
    }
    to_main_.notify_all();
  }
}

}  // namespace dremcli

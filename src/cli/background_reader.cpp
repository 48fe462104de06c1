#include "background_reader.hpp"

#include <algorithm>

#include "worker_thread.hpp"

namespace dremcli {

BackgroundCsvReader::BackgroundCsvReader(CsvReader& source, std::size_t width)
    : source_(source),
      width_(std::max<std::size_t>(width, 1)),
      rows_per_block_(std::max<std::size_t>(32768 / width_, 64)) {
  for (auto& b : blocks_) {
    b.values.resize(rows_per_block_ * width_);
    b.status.resize(rows_per_block_);
    b.lines.resize(rows_per_block_);
    b.message.resize(rows_per_block_);
  }
  thread_ = start_worker_thread([this] { run(); });
}

BackgroundCsvReader::~BackgroundCsvReader() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  to_reader_.notify_one();
  thread_.join();
}

void BackgroundCsvReader::run() {
  for (;;) {
    Block* b;
    {
      std::unique_lock lock(m_);
      to_reader_.wait(lock, [this] { return produced_ - consumed_ < ring || stop_; });
      if (stop_) return;
      b = &blocks_[produced_ % ring];
    }
    b->rows = 0;
    b->messages.clear();
    b->end = false;
    b->error = nullptr;
    try {
      while (b->rows < rows_per_block_) {
        const std::size_t r = b->rows;
        const Row got = source_.next(std::span<double>(b->values.data() + r * width_, width_));
        if (got == Row::end) {
          b->end = true;
          break;
        }
        b->status[r] = got;
        b->lines[r] = source_.line();
        if (got == Row::bad) {
          b->message[r] = b->messages.size();
          b->messages.push_back(source_.error());
        }
        ++b->rows;
      }
    } catch (...) {
      b->error = std::current_exception();
      b->end = true;
    }
    b->bytes = source_.bytes_read();
    const bool last = b->end;
    {
      std::lock_guard lock(m_);
      ++produced_;
    }
    to_main_.notify_one();
    if (last) return;
  }
}

bool BackgroundCsvReader::take_next_block() {
  if (cur_ != nullptr) {
    if (cur_->end) {
      if (cur_->error) std::rethrow_exception(cur_->error);
      return false;
    }
    {
      std::lock_guard lock(m_);
      ++consumed_;  // the block just read goes back to the reading thread
    }
    to_reader_.notify_one();
  }
  std::unique_lock lock(m_);
  if (produced_ == consumed_ && on_wait_) {
    lock.unlock();
    on_wait_();
    lock.lock();
  }
  to_main_.wait(lock, [this] { return produced_ > consumed_; });
  cur_ = &blocks_[consumed_ % ring];
  pos_ = 0;
  return true;
}

BackgroundCsvReader::Row BackgroundCsvReader::next(std::span<double> values) {
  while (cur_ == nullptr || pos_ == cur_->rows) {
    if (!take_next_block()) return Row::end;
  }
  const std::size_t r = pos_++;
  std::copy_n(cur_->values.data() + r * width_, width_, values.data());
  line_ = cur_->lines[r];
  bytes_ = pos_ == cur_->rows ? cur_->bytes : bytes_;
  const Row got = cur_->status[r];
  if (got == Row::bad) error_ = cur_->messages[cur_->message[r]];
  return got;
}

}  // namespace dremcli

#include "csv.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include "errors.hpp"
#include "number_format.hpp"
#include "signals.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

constexpr std::size_t max_record = std::size_t{64} << 20;
constexpr std::size_t write_buffer = std::size_t{256} << 10;

bool is_blank_char(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trimmed(const char* b, const char* e) {
  while (b < e && is_blank_char(*b)) ++b;
  while (e > b && is_blank_char(e[-1])) --e;
  return {b, static_cast<std::size_t>(e - b)};
}

bool is_blank_line(const char* b, const char* e) {
  for (; b < e; ++b) {
    if (!is_blank_char(*b) && *b != '\r') return false;
  }
  return true;
}

std::string errno_text(int err) {
  return std::generic_category().message(err);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// CsvReader

CsvReader::CsvReader(const std::string& path, std::size_t buffer_bytes) {
  if (path == "-") {
    name_ = "<stdin>";
    fd_ = STDIN_FILENO;
  } else {
    name_ = path;
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw UsageError("cannot open input '" + path + "': " + errno_text(errno));
    owns_fd_ = true;
  }
  struct stat st {};
  if (::fstat(fd_, &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      if (owns_fd_) ::close(fd_);
      throw UsageError("cannot read input '" + path + "': it is a directory");
    }
    if (S_ISREG(st.st_mode)) {
      size_ = static_cast<std::uint64_t>(st.st_size);
      regular_ = true;
      ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
    }
  }
  cap_ = buffer_bytes > 0 ? buffer_bytes : 1;
  buf_ = std::make_unique<char[]>(cap_);
}

CsvReader::~CsvReader() {
  if (owns_fd_) ::close(fd_);
}

void CsvReader::refill() {
  if (on_refill_) on_refill_();
  if (pos_ > 0) {
    std::memmove(buf_.get(), buf_.get() + pos_, end_ - pos_);
    consumed_base_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == cap_) {
    if (cap_ >= max_record) {
      throw DataError(name_ + ":" + std::to_string(next_line_) + ": a line longer than " +
                      std::to_string(max_record >> 20) + " MiB");
    }
    auto bigger = std::make_unique<char[]>(cap_ * 2);
    std::memcpy(bigger.get(), buf_.get(), end_);
    buf_ = std::move(bigger);
    cap_ *= 2;
  }
  for (;;) {
    // Wait for input or a stop signal, whichever comes first.
    if (stop_requested()) {
      interrupted_ = true;
      return;
    }
    if (const int sfd = stop_fd(); sfd >= 0) {
      pollfd fds[2] = {{fd_, POLLIN, 0}, {sfd, POLLIN, 0}};
      if (::poll(fds, 2, -1) < 0 && errno != EINTR) {
        throw IoError("cannot read " + name_ + ": " + errno_text(errno));
      }
      if (fds[1].revents != 0 || stop_requested()) {
        interrupted_ = true;
        return;
      }
    }
    const ssize_t n = ::read(fd_, buf_.get() + end_, cap_ - end_);
    if (n > 0) {
      end_ += static_cast<std::size_t>(n);
      return;
    }
    if (n == 0) {
      eof_ = true;
      return;
    }
    if (errno == EINTR) continue;
    throw IoError("cannot read " + name_ + ": " + errno_text(errno));
  }
}

bool CsvReader::next_record() {
  for (;;) {
    if (interrupted_) return false;
    char* const base = buf_.get();
    char* const p = base + pos_;
    char* const e = base + end_;
    if (p == e) {
      if (eof_) return false;
      refill();
      continue;
    }
    char* const nl = static_cast<char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
    if (nl == nullptr && !eof_) {
      refill();
      continue;
    }
    char* const line_end = nl != nullptr ? nl : e;
    if (std::memchr(p, '"', static_cast<std::size_t>(line_end - p)) == nullptr) {
      // Fast path: no quotes on this line.
      char* le = line_end;
      if (le > p && le[-1] == '\r') --le;
      record_line_ = next_line_++;
      pos_ = static_cast<std::size_t>((nl != nullptr ? nl + 1 : e) - base);
      if (is_blank_line(p, le)) continue;
      split_plain(p, le);
      return true;
    }
    // Quoted fields: the record ends at the first newline outside quotes.
    bool in_quotes = false;
    std::uint64_t inner_lines = 0;
    char* rec_end = nullptr;
    for (char* s = p; s < e; ++s) {
      if (*s == '"') {
        in_quotes = !in_quotes;
      } else if (*s == '\n') {
        if (!in_quotes) {
          rec_end = s;
          break;
        }
        ++inner_lines;
      }
    }
    if (rec_end == nullptr && !eof_) {
      refill();
      continue;
    }
    char* le = rec_end != nullptr ? rec_end : e;
    pos_ = static_cast<std::size_t>((rec_end != nullptr ? rec_end + 1 : e) - base);
    record_line_ = next_line_;
    next_line_ += 1 + inner_lines;
    if (le > p && le[-1] == '\r') --le;
    split_quoted(p, le);
    return true;
  }
}

void CsvReader::split_plain(const char* begin, const char* end) {
  fields_.clear();
  split_error_.clear();
  const char* p = begin;
  for (;;) {
    const char* c =
        static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    if (c == nullptr) {
      fields_.push_back(trimmed(p, end));
      return;
    }
    fields_.push_back(trimmed(p, c));
    p = c + 1;
  }
}

void CsvReader::split_quoted(char* begin, char* end) {
  fields_.clear();
  split_error_.clear();
  char* p = begin;
  for (;;) {
    while (p < end && is_blank_char(*p)) ++p;
    if (p < end && *p == '"') {
      ++p;
      char* const start = p;
      char* w = p;  // unescape "" in place
      bool closed = false;
      while (p < end) {
        if (*p == '"') {
          if (p + 1 < end && p[1] == '"') {
            *w++ = '"';
            p += 2;
            continue;
          }
          ++p;
          closed = true;
          break;
        }
        *w++ = *p++;
      }
      if (!closed) {
        split_error_ =
            "unterminated quoted field (field " + std::to_string(fields_.size() + 1) + ")";
        return;
      }
      fields_.emplace_back(start, static_cast<std::size_t>(w - start));
      while (p < end && is_blank_char(*p)) ++p;
      if (p == end) return;
      if (*p != ',') {
        split_error_ =
            "unexpected text after the closing quote of field " + std::to_string(fields_.size());
        return;
      }
      ++p;
      continue;
    }
    if (p > end) p = end;
    char* c = static_cast<char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    char* const fe = c != nullptr ? c : end;
    fields_.push_back(trimmed(p, fe));
    if (c == nullptr) return;
    p = c + 1;
  }
}

const std::vector<std::string>& CsvReader::read_header() {
  // Skip a UTF-8 byte order mark.
  while (end_ - pos_ < 3 && !eof_ && !interrupted_) refill();
  if (at_start_ && end_ - pos_ >= 3 && std::memcmp(buf_.get() + pos_, "\xEF\xBB\xBF", 3) == 0) {
    pos_ += 3;
  }
  at_start_ = false;
  if (!next_record()) {
    throw DataError(name_ + ": empty file, expected a header row naming the columns");
  }
  if (!split_error_.empty()) {
    throw DataError(name_ + ":" + std::to_string(record_line_) + ": header: " + split_error_);
  }
  header_.assign(fields_.begin(), fields_.end());
  return header_;
}

void CsvReader::select(std::span<const std::string> columns) {
  selected_.assign(columns.begin(), columns.end());
  index_.clear();
  for (const auto& name : selected_) {
    std::size_t found = header_.size();
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] != name) continue;
      if (found != header_.size()) {
        throw DataError(name_ + ":" + std::to_string(record_line_) + ": column '" + name +
                        "' appears twice in the header (fields " + std::to_string(found + 1) +
                        " and " + std::to_string(i + 1) + ")");
      }
      found = i;
    }
    if (found == header_.size()) {
      std::string have;
      for (std::size_t i = 0; i < header_.size() && i < 12; ++i) {
        const std::string q = quote_field(header_[i]);        // escaped, cut short
        have += (i ? ", " : "") + q.substr(1, q.size() - 2);  // without the quotes
      }
      if (header_.size() > 12) have += ", ...";
      throw DataError(name_ + ":" + std::to_string(record_line_) + ": missing column '" + name +
                      "' (the header has " + have + ")");
    }
    index_.push_back(found);
  }
}

bool CsvReader::parse_number(std::size_t column, std::string_view field, double& out) {
  const char* b = field.data();
  const char* const e = b + field.size();
  if (b == e) {
    error_ = "column '" + selected_[column] + "': empty field";
    return false;
  }
  if (*b == '+' && e - b > 1 && b[1] != '-' && b[1] != '+') ++b;
  const auto r = std::from_chars(b, e, out);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    error_ = "column '" + selected_[column] + "': " + quote_field(field) + " is out of range";
    return false;
  }
  if (r.ec != std::errc() || r.ptr != e) {
    error_ = "column '" + selected_[column] + "': " + quote_field(field) + " is not a number";
    return false;
  }
  if (!std::isfinite(out)) {
    error_ = "column '" + selected_[column] + "': " + quote_field(field) + " is not finite";
    return false;
  }
  return true;
}

CsvReader::Row CsvReader::next(std::span<double> values) {
  if (!next_record()) return Row::end;
  if (!split_error_.empty()) {
    error_ = split_error_;
    return Row::bad;
  }
  if (fields_.size() != header_.size()) {
    error_ = "row has " + std::to_string(fields_.size()) + " field" +
             (fields_.size() == 1 ? "" : "s") + ", the header has " +
             std::to_string(header_.size());
    return Row::bad;
  }
  const std::size_t n = index_.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (!parse_number(j, fields_[index_[j]], values[j])) return Row::bad;
  }
  return Row::ok;
}

// ---------------------------------------------------------------------------------------------
// CsvWriter

CsvWriter::CsvWriter(const std::string& path) {
  if (path == "-") {
    name_ = "<stdout>";
    fd_ = STDOUT_FILENO;
  } else {
    name_ = path;
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw UsageError("cannot open output '" + path + "': " + errno_text(errno));
    owns_fd_ = true;
  }
  cap_ = write_buffer;
  buf_ = std::make_unique<char[]>(cap_);
}

CsvWriter::~CsvWriter() {
  try {
    flush();
  } catch (...) {
  }
  if (owns_fd_) ::close(fd_);
}

bool CsvWriter::is_terminal() const {
  return ::isatty(fd_) == 1;
}

void CsvWriter::write_header(std::span<const std::string> names) {
  std::string line;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) line += ',';
    const std::string& n = names[i];
    const bool quote = n.find_first_of(",\"\r\n") != std::string::npos || n.empty() ||
                       is_blank_char(n.front()) || is_blank_char(n.back());
    if (!quote) {
      line += n;
      continue;
    }
    line += '"';
    for (char c : n) {
      if (c == '"') line += '"';
      line += c;
    }
    line += '"';
  }
  line += '\n';
  if (cap_ - used_ < line.size()) make_room(line.size());
  std::memcpy(buf_.get() + used_, line.data(), line.size());
  used_ += line.size();
}

char* CsvWriter::append_row(char* p, std::span<const double> values) {
  for (const double v : values) {
    p = format_double(p, v);
    *p++ = ',';
  }
  if (!values.empty()) --p;
  *p++ = '\n';
  return p;
}

void CsvWriter::make_room(std::size_t need) {
  flush();
  if (need > cap_) {
    cap_ = need;
    buf_ = std::make_unique<char[]>(cap_);
  }
}

void CsvWriter::flush() {
  if (used_ == 0) return;
  const std::size_t n = used_;
  used_ = 0;
  write_all(buf_.get(), n);
}

void CsvWriter::write_all(const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw IoError("cannot write " + name_ + ": " + errno_text(errno));
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace dremcli

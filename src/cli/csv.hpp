// Streaming CSV of numbers, in and out, in constant memory.
//
// Input (CsvReader): a header row naming the columns is required; columns are found by name and
// the others ignored; comma separator; fields may be quoted with double quotes ("" is a quote
// inside a quoted field, and a quoted field may span lines); LF or CRLF line ends; a UTF-8 byte
// order mark is skipped; spaces and tabs around a field are ignored; blank lines are skipped.
// Numbers are read by std::from_chars (a leading '+' is accepted). Every data row must have as
// many fields as the header. A bad row is reported with the line it starts on, e.g.
//   data.csv:1234: column 'i_alpha': 'abc' is not a number
// and "-" reads standard input. Memory: one buffer (1 MiB, grown only for a longer record).
//
// Output (CsvWriter): numbers in the shortest digits that read back as the same double, laid out
// as number_format.hpp says (0.0001, 100000, 1e-05). Lines are buffered and written whole: a
// write() never ends inside a line, so a run that is killed leaves only complete lines.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "number_format.hpp"

namespace dremcli {

class CsvReader {
 public:
  // Opens path ("-" = standard input). A file that cannot be opened is a UsageError.
  // buffer_bytes: the read buffer's initial size (the fuzz target and tests use a small one to
  // reach the refill and growth paths with small inputs).
  explicit CsvReader(const std::string& path, std::size_t buffer_bytes = std::size_t{1} << 20);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  // The input's name in messages: the path, or "<stdin>".
  const std::string& name() const { return name_; }

  // Reads the header row. An input without one (empty, or only blank lines) is a DataError
  // "NAME: empty file, expected a header row naming the columns".
  const std::vector<std::string>& read_header();
  const std::vector<std::string>& header() const { return header_; }

  // Chooses the columns next() returns, in this order. A missing column is a DataError
  // "NAME:LINE: missing column 'i_alpha' (the header has t, theta, ...)"; so is a needed column
  // named twice in the header.
  void select(std::span<const std::string> columns);

  enum class Row { ok, bad, end };
  // Reads the next data row. ok: values[j] holds selected column j (finite). bad: the row was
  // consumed and error() says why, e.g. "column 'y': 'nan' is not finite" (line() is its line).
  // end: no more rows.
  Row next(std::span<double> values);
  const std::string& error() const { return error_; }
  // The line on which the last record (header or row) starts, counted from 1.
  std::uint64_t line() const { return record_line_; }

  // Called just before the reader waits for more input (used to flush output, so rows reach the
  // reader downstream as soon as the input pauses).
  void on_refill(std::function<void()> f) { on_refill_ = std::move(f); }

  // For progress: bytes consumed so far, and the input's size (0 when unknown, e.g. a pipe).
  std::uint64_t bytes_read() const { return consumed_base_ + pos_; }
  std::uint64_t size() const { return size_; }
  // Whether the input is a regular file (its reads never wait for a writer).
  bool regular_file() const { return regular_; }

 private:
  bool next_record();
  void split_plain(const char* begin, const char* end);
  void split_quoted(char* begin, char* end);
  void refill();
  bool parse_number(std::size_t column, std::string_view field, double& out);

  std::string name_;
  int fd_ = -1;
  bool owns_fd_ = false;
  bool eof_ = false;
  bool interrupted_ = false;  // a stop signal arrived while waiting for input
  std::uint64_t size_ = 0;
  bool regular_ = false;

  std::unique_ptr<char[]> buf_;
  std::size_t cap_ = 0;
  std::size_t pos_ = 0;  // start of unconsumed data
  std::size_t end_ = 0;  // end of valid data
  std::uint64_t consumed_base_ = 0;
  bool at_start_ = true;  // nothing read yet (for the byte order mark)

  std::uint64_t next_line_ = 1;
  std::uint64_t record_line_ = 0;
  std::vector<std::string_view> fields_;
  std::string split_error_;

  std::vector<std::string> header_;
  std::vector<std::string> selected_;
  std::vector<std::size_t> index_;  // selected column j is field index_[j]
  std::string error_;
  std::function<void()> on_refill_;
};

class CsvWriter {
 public:
  // Opens path for writing, truncating it ("-" = standard output). A file that cannot be opened
  // is a UsageError.
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();  // flushes (errors ignored; call flush() to see them)
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write_header(std::span<const std::string> names);
  // One line: the values, comma separated, shortest round-trip form.
  void write_row(std::span<const double> values) {
    const std::size_t need = values.size() * (max_number_chars + 1) + 1;
    if (cap_ - used_ < need) make_room(need);
    char* p = buf_.get() + used_;
    p = append_row(p, values);
    used_ = static_cast<std::size_t>(p - buf_.get());
  }
  // Writes every buffered line. An I/O failure is an IoError.
  void flush();
  // Whether the output is a terminal.
  bool is_terminal() const;
  int fd() const { return fd_; }

 private:
  static char* append_row(char* p, std::span<const double> values);
  void make_room(std::size_t need);
  void write_all(const char* data, std::size_t n);

  std::string name_;
  int fd_ = -1;
  bool owns_fd_ = false;
  std::unique_ptr<char[]> buf_;
  std::size_t cap_ = 0;
  std::size_t used_ = 0;
};

}  // namespace dremcli

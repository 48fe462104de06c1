// Input from a MATLAB .mat file (v5, and v7.3 where libmatio was built with HDF5), behind the same
// row interface as CsvReader (csv.hpp), so `drem estimate` streams it the same way.
//
// The variable is a real numeric matrix (double, single or integer; logical too), one sample per
// row and one signal per column, as MATLAB logs are usually saved (a matrix with one signal per
// row, i.e. as many rows as names and more columns, is read transposed). A matrix has no column
// names, so they are given (MatOptions::columns, e.g. from --mat-columns t,theta_ref,theta,...):
// one name per column, in order. Without a variable name the file must hold exactly one numeric
// matrix with at least two columns (or rows), which is then taken.
//
// Errors: a file that cannot be opened or is no MAT file, a variable that is absent, and a
// number of names that matches neither dimension are UsageErrors (exit 2: the command line or
// config names the wrong thing, and no data have been read); a variable that is not a real
// numeric 2-D matrix is a DataError (exit 3). Rows: the name in messages is "FILE:VARIABLE" and
// line() the row number (from 1), so a bad value reads "log.mat:data:1234: column 't': nan is not
// finite". The variable is read whole into memory when the reader is constructed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dremcli {

struct MatOptions {
  std::optional<std::string> variable;  // nullopt: the only numeric matrix in the file
  std::vector<std::string> columns;     // the name of each column, in order (required)
};

// Whether path names a MAT file by its extension (.mat, any case).
bool is_mat_path(const std::string& path);

class MatReader {
 public:
  MatReader(const std::string& path, const MatOptions& options);

  const std::string& name() const { return name_; }
  // The column names given (checked: non-empty, unique).
  const std::vector<std::string>& read_header() { return header_; }
  const std::vector<std::string>& header() const { return header_; }
  // As CsvReader::select: a missing column is a DataError naming the columns there are.
  void select(std::span<const std::string> columns);

  enum class Row { ok, bad, end };
  Row next(std::span<double> values);
  const std::string& error() const { return error_; }
  std::uint64_t line() const { return row_; }

  void on_refill(std::function<void()>) {}  // the data are in memory: never waits
  std::uint64_t bytes_read() const { return row_ * sizeof(double) * header_.size(); }
  std::uint64_t size() const { return rows_ * sizeof(double) * header_.size(); }

  std::size_t rows() const { return rows_; }

 private:
  double at(std::size_t row, std::size_t column) const {
    return transposed_ ? data_[row * header_.size() + column] : data_[column * rows_ + row];
  }

  std::string name_;
  std::vector<std::string> header_;
  std::vector<double> data_;  // column-major rows_ x columns (transposed_: columns x rows_)
  std::size_t rows_ = 0;
  bool transposed_ = false;
  std::vector<std::size_t> index_;
  std::uint64_t row_ = 0;
  std::string error_;
};

}  // namespace dremcli

#include "mat_input.hpp"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <memory>

#include "errors.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

struct MatClose {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatClose>;
using MatVar = std::unique_ptr<matvar_t, VarFree>;

const char* class_name(matio_classes c) {
  switch (c) {
    case MAT_C_EMPTY:
      return "empty";
    case MAT_C_CELL:
      return "cell array";
    case MAT_C_STRUCT:
      return "struct";
    case MAT_C_OBJECT:
      return "object";
    case MAT_C_CHAR:
      return "char array";
    case MAT_C_SPARSE:
      return "sparse matrix";
    case MAT_C_FUNCTION:
      return "function handle";
    case MAT_C_OPAQUE:
      return "opaque object";
    default:
      return "numeric";
  }
}

bool numeric(matio_classes c) {
  return c >= MAT_C_DOUBLE && c <= MAT_C_UINT64;
}

template <class T>
void convert(const void* data, std::size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(p[i]);
}

// The data of a real numeric matrix, as doubles in MATLAB's (column-major) order.
bool to_doubles(const matvar_t& v, std::size_t n, std::vector<double>& out) {
  switch (v.data_type) {
    case MAT_T_DOUBLE:
      convert<double>(v.data, n, out);
      return true;
    case MAT_T_SINGLE:
      convert<float>(v.data, n, out);
      return true;
    case MAT_T_INT8:
      convert<std::int8_t>(v.data, n, out);
      return true;
    case MAT_T_UINT8:
      convert<std::uint8_t>(v.data, n, out);
      return true;
    case MAT_T_INT16:
      convert<std::int16_t>(v.data, n, out);
      return true;
    case MAT_T_UINT16:
      convert<std::uint16_t>(v.data, n, out);
      return true;
    case MAT_T_INT32:
      convert<std::int32_t>(v.data, n, out);
      return true;
    case MAT_T_UINT32:
      convert<std::uint32_t>(v.data, n, out);
      return true;
    case MAT_T_INT64:
      convert<std::int64_t>(v.data, n, out);
      return true;
    case MAT_T_UINT64:
      convert<std::uint64_t>(v.data, n, out);
      return true;
    default:
      return false;
  }
}

std::string shape(const matvar_t& v) {
  std::string s;
  for (int i = 0; i < v.rank; ++i) {
    if (i > 0) s += "x";
    s += std::to_string(v.dims[i]);
  }
  return s;
}

bool is_matrix(const matvar_t& v) {
  return numeric(v.class_type) && v.isComplex == 0 && v.rank == 2 &&
         std::max(v.dims[0], v.dims[1]) > 0 && std::min(v.dims[0], v.dims[1]) >= 2;
}

// The name of the only numeric matrix (at least 2 x 2) in the file; a UsageError otherwise.
std::string only_matrix(mat_t* mat, const std::string& path) {
  Mat_Rewind(mat);
  std::vector<std::string> matrices, all;
  while (matvar_t* info = Mat_VarReadNextInfo(mat)) {
    MatVar v(info);
    const std::string name = v->name ? v->name : "";
    all.push_back(name + " (" + shape(*v) + " " + class_name(v->class_type) + ")");
    if (is_matrix(*v)) matrices.push_back(name);
  }
  auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? std::string("none") : s;
  };
  if (matrices.size() == 1) return matrices[0];
  if (matrices.empty()) {
    throw UsageError(path + ": no numeric matrix of samples in the file (variables: " + list(all) +
                     ")");
  }
  throw UsageError(path + ": several numeric matrices (" + list(matrices) +
                   "): choose one with --mat-variable or the config key input.mat_variable");
}

}  // namespace

bool is_mat_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mat";
}

MatReader::MatReader(const std::string& path, const MatOptions& options) {
  if (options.columns.empty()) {
    throw UsageError(path +
                     ": a MAT file's matrix has no column names: name its columns with "
                     "--mat-columns t,... or the config key input.mat_columns");
  }
  for (std::size_t i = 0; i < options.columns.size(); ++i) {
    const std::string& c = options.columns[i];
    if (c.empty()) throw UsageError("--mat-columns: column " + std::to_string(i + 1) + " is empty");
    for (std::size_t j = 0; j < i; ++j) {
      if (options.columns[j] == c) {
        throw UsageError("--mat-columns: '" + c + "' is named twice (columns " +
                         std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
      }
    }
  }
  MatFile mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw UsageError(path + ": cannot open it as a MATLAB .mat file");
  const std::string variable = options.variable ? *options.variable : only_matrix(mat.get(), path);
  name_ = path + ":" + variable;

  MatVar info(Mat_VarReadInfo(mat.get(), variable.c_str()));
  if (!info) {
    throw UsageError(path + ": no variable '" + variable + "' in the file");
  }
  if (!is_matrix(*info)) {
    throw DataError(name_ + ": expected a real numeric matrix of samples (at least 2 x 2), got " +
                    shape(*info) + " " + (info->isComplex ? "complex " : "") +
                    class_name(info->class_type));
  }
  const std::size_t r = info->dims[0], c = info->dims[1], n = options.columns.size();
  if (n == c) {
    rows_ = r;
  } else if (n == r) {
    rows_ = c;
    transposed_ = true;
  } else {
    throw UsageError(name_ + " is " + std::to_string(r) + "x" + std::to_string(c) + ", but " +
                     std::to_string(n) + " column names are given (one per column)");
  }
  MatVar var(Mat_VarRead(mat.get(), variable.c_str()));
  if (!var || var->data == nullptr || !to_doubles(*var, r * c, data_)) {
    throw DataError(name_ + ": cannot read the matrix's data");
  }
  header_ = options.columns;
}

void MatReader::select(std::span<const std::string> columns) {
  index_.clear();
  for (const auto& name : columns) {
    const auto it = std::find(header_.begin(), header_.end(), name);
    if (it == header_.end()) {
      std::string have;
      for (const auto& h : header_) have += (have.empty() ? "" : ", ") + h;
      throw DataError(name_ + ": missing column '" + name + "' (the columns are named " + have +
                      ")");
    }
    index_.push_back(static_cast<std::size_t>(it - header_.begin()));
  }
}

MatReader::Row MatReader::next(std::span<double> values) {
  if (row_ >= rows_) return Row::end;
  const std::size_t row = row_++;
  for (std::size_t j = 0; j < index_.size(); ++j) {
    const double v = at(row, index_[j]);
    if (!std::isfinite(v)) {
      error_ = "column '" + header_[index_[j]] + "': " + format_number(v) + " is not finite";
      return Row::bad;
    }
    values[j] = v;
  }
  return Row::ok;
}

}  // namespace dremcli

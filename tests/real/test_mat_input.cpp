// `drem estimate` on MATLAB v5 files written here by libmatio (src/cli/mat_input.hpp): the
// layouts and element types it reads, and the errors it reports. The HSM150 original is in
// test_hsm150.cpp.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "real_data.hpp"
#include "run_drem.hpp"

namespace {

using dremtest::run_drem;
using dremtest::TempDir;

struct Var {
  std::string name;
  matio_classes cls;
  matio_types type;
  std::size_t rows, cols;
  const void* data;
};

void write_mat(const std::string& path, const std::vector<Var>& vars, bool compress = false) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  for (const auto& v : vars) {
    size_t dims[2] = {v.rows, v.cols};
    matvar_t* m = Mat_VarCreate(v.name.c_str(), v.cls, v.type, 2, dims, const_cast<void*>(v.data),
                                MAT_F_DONT_COPY_DATA);
    ASSERT_NE(m, nullptr);
    ASSERT_EQ(Mat_VarWrite(mat, m, compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(m);
  }
  Mat_Close(mat);
}

// Columns t, a, b of 4 samples, column-major as MATLAB stores them.
const std::vector<double> samples = {0, 0.5, 1, 1.5, 10, 11, 12, 13, -1, -2, -3, -4};

dremtest::Table echo(const std::string& path, std::vector<std::string> extra) {
  std::vector<std::string> args = {"estimate", "echo",  "--input",
                                   path,       "--set", "columns=[\"b\", \"a\"]"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_drem(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dremtest::parse_csv_text(r.out);
}

void expect_samples(const dremtest::Table& e) {
  ASSERT_EQ(e.rows(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(e["t"][i], samples[i]);
    EXPECT_EQ(e["a"][i], samples[4 + i]);
    EXPECT_EQ(e["b"][i], samples[8 + i]);
  }
}

TEST(MatInput, reads_a_matrix_of_samples_by_the_column_names_given) {
  TempDir dir;
  const std::string path = (dir.path() / "log.mat").string();
  write_mat(path, {{"log", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, samples.data()}});
  expect_samples(echo(path, {"--mat-columns", "t,a,b"}));
  expect_samples(echo(path, {"--mat-variable", "log", "--mat-columns", "t,a,b"}));
}

TEST(MatInput, a_matrix_with_one_signal_per_row_is_read_transposed) {
  TempDir dir;
  std::vector<double> rows(12);  // 3 x 4: row j is signal j
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = 0; j < 3; ++j) rows[i * 3 + j] = samples[j * 4 + i];
  }
  const std::string path = (dir.path() / "rows.mat").string();
  write_mat(path, {{"x", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, 4, rows.data()}});
  expect_samples(echo(path, {"--mat-columns", "t,a,b"}));
}

TEST(MatInput, single_and_integer_matrices_and_compressed_files_are_read) {
  TempDir dir;
  std::vector<float> f(samples.begin(), samples.end());
  std::vector<std::int32_t> n = {0, 1, 2, 3, 10, 11, 12, 13, -1, -2, -3, -4};
  const std::string pf = (dir.path() / "f.mat").string();
  const std::string pn = (dir.path() / "n.mat").string();
  write_mat(pf, {{"x", MAT_C_SINGLE, MAT_T_SINGLE, 4, 3, f.data()}}, true);
  write_mat(pn, {{"x", MAT_C_INT32, MAT_T_INT32, 4, 3, n.data()}});
  expect_samples(echo(pf, {"--mat-columns", "t,a,b"}));
  const auto e = echo(pn, {"--mat-columns", "t,a,b"});
  ASSERT_EQ(e.rows(), 4u);
  EXPECT_EQ(e["t"][3], 3.0);
  EXPECT_EQ(e["b"][3], -4.0);
}

TEST(MatInput, a_non_finite_value_is_a_bad_row_named_by_variable_and_row) {
  TempDir dir;
  std::vector<double> bad = samples;
  bad[4 + 2] = std::numeric_limits<double>::quiet_NaN();  // a, row 3
  const std::string path = (dir.path() / "bad.mat").string();
  write_mat(path, {{"log", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, bad.data()}});
  const std::vector<std::string> args = {
      "estimate", "echo", "--input", path, "--set", "columns=[\"a\"]", "--mat-columns", "t,a,b"};
  const auto r = run_drem(args);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("bad.mat:log:3: column 'a': nan is not finite"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "t,a\n0,10\n0.5,11\n");  // the rows before it are kept
  auto skip = args;
  skip.push_back("--skip-bad-rows");
  const auto s = run_drem(skip);
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_EQ(s.out, "t,a\n0,10\n0.5,11\n1.5,13\n");
}

TEST(MatInput, without_a_variable_name_the_file_must_hold_one_matrix) {
  TempDir dir;
  const double scalar = 1.0;
  const std::string one = (dir.path() / "one.mat").string();
  const std::string two = (dir.path() / "two.mat").string();
  const std::string none = (dir.path() / "none.mat").string();
  write_mat(one, {{"k", MAT_C_DOUBLE, MAT_T_DOUBLE, 1, 1, &scalar},
                  {"log", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, samples.data()}});
  write_mat(two, {{"p", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, samples.data()},
                  {"q", MAT_C_DOUBLE, MAT_T_DOUBLE, 4, 3, samples.data()}});
  write_mat(none, {{"k", MAT_C_DOUBLE, MAT_T_DOUBLE, 1, 1, &scalar}});
  expect_samples(echo(one, {"--mat-columns", "t,a,b"}));
  const auto r2 = run_drem(
      {"estimate", "echo", "--input", two, "--set", "columns=[\"a\"]", "--mat-columns", "t,a,b"});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("several numeric matrices (p, q)"), std::string::npos) << r2.err;
  const auto r0 = run_drem(
      {"estimate", "echo", "--input", none, "--set", "columns=[\"a\"]", "--mat-columns", "t,a,b"});
  EXPECT_EQ(r0.exit_code, 2);
  EXPECT_NE(r0.err.find("no numeric matrix of samples in the file (variables: k (1x1 numeric))"),
            std::string::npos)
      << r0.err;
}

TEST(MatInput, a_missing_file_is_a_usage_error_and_leaves_the_output_alone) {
  TempDir dir;
  const std::string out = (dir.path() / "out.csv").string();
  std::ofstream(out) << "keep\n";
  const auto r = run_drem({"estimate", "echo", "--input", (dir.path() / "absent.mat").string(),
                           "--set", "columns=[\"a\"]", "--mat-columns", "t,a", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot open it as a MATLAB .mat file"), std::string::npos) << r.err;
  EXPECT_EQ(dremtest::read_file(out), "keep\n");
}

// The config's MAT keys on an input read as CSV would be ignored: a config error (exit 2) naming
// the key, before any row is written.
TEST(MatInput, mat_keys_in_the_config_of_a_csv_input_are_a_config_error) {
  TempDir dir;
  const std::string csv = (dir.path() / "in.csv").string();
  std::ofstream(csv) << "t,a\n0,1\n1,2\n";
  const std::string cfg = (dir.path() / "c.toml").string();
  std::ofstream(cfg) << "columns = [\"a\"]\n[input]\nmat_variable = \"data\"\n";
  const auto r = run_drem({"estimate", "echo", "--input", csv, "--config", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("input.mat_variable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("read as CSV"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

}  // namespace

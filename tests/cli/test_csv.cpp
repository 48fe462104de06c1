// Unit tests of the CSV reader and writer (src/cli/csv.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "csv.hpp"
#include "errors.hpp"
#include "run_drem.hpp"

namespace {

using dremcli::CsvReader;
using dremcli::CsvWriter;
using dremcli::DataError;
using dremtest::TempDir;
using Row = CsvReader::Row;

struct Read {
  std::vector<std::vector<double>> rows;
  std::vector<std::string> errors;  // "LINE: message"
};

Read read_all(const std::string& path, const std::vector<std::string>& columns) {
  CsvReader r(path);
  r.read_header();
  r.select(columns);
  Read out;
  std::vector<double> v(columns.size());
  for (;;) {
    const Row row = r.next(v);
    if (row == Row::end) break;
    if (row == Row::ok) out.rows.push_back(v);
    if (row == Row::bad) out.errors.push_back(std::to_string(r.line()) + ": " + r.error());
  }
  return out;
}

TEST(CliCsvReader, header_fields_are_unquoted_unescaped_and_trimmed) {
  TempDir d;
  CsvReader r(d.write("a.csv", "\xEF\xBB\xBF t ,\"i_alpha\",\"say \"\"hi\"\"\", \"a,b\" \n"));
  EXPECT_EQ(r.read_header(), (std::vector<std::string>{"t", "i_alpha", "say \"hi\"", "a,b"}));
  EXPECT_EQ(r.line(), 1u);
}

TEST(CliCsvReader, selected_columns_come_back_in_the_order_asked) {
  TempDir d;
  const auto got = read_all(d.write("a.csv", "a,b,c\n1,2,3\n4,5,6\n"), {"c", "a"});
  EXPECT_EQ(got.rows, (std::vector<std::vector<double>>{{3, 1}, {6, 4}}));
  EXPECT_TRUE(got.errors.empty());
}

TEST(CliCsvReader, number_forms_accepted_by_from_chars_and_a_leading_plus) {
  TempDir d;
  const auto got = read_all(
      d.write("a.csv", "v\n1e3\n-0\n+2.5\n.5\n5.\n1E-3\n0.1\n4.9e-324\n1.7976931348623157e308\n"),
      {"v"});
  ASSERT_TRUE(got.errors.empty()) << got.errors.front();
  const std::vector<double> want{
      1e3, -0.0, 2.5, 0.5, 5.0, 1e-3, 0.1, 4.9e-324, 1.7976931348623157e308};
  ASSERT_EQ(got.rows.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(got.rows[i][0], want[i]) << i;
  EXPECT_TRUE(std::signbit(got.rows[1][0]));
}

TEST(CliCsvReader, bad_rows_are_reported_with_their_line_and_reading_goes_on) {
  TempDir d;
  const auto got =
      read_all(d.write("a.csv", "a,b\n1,2\nx,2\n\n3\n+-1,2\n1,2,3\n\"5\",\"6\"\n\"7\n8\",9\n10,11"),
               {"a", "b"});
  EXPECT_EQ(got.rows, (std::vector<std::vector<double>>{{1, 2}, {5, 6}, {10, 11}}));
  EXPECT_EQ(got.errors,
            (std::vector<std::string>{
                "3: column 'a': 'x' is not a number", "5: row has 1 field, the header has 2",
                "6: column 'a': '+-1' is not a number", "7: row has 3 fields, the header has 2",
                "9: column 'a': '7\\x0a8' is not a number"}));
}

TEST(CliCsvReader, long_fields_are_cut_short_in_messages) {
  TempDir d;
  const auto got = read_all(d.write("a.csv", "a\n" + std::string(100, 'z') + "\n"), {"a"});
  ASSERT_EQ(got.errors.size(), 1u);
  EXPECT_EQ(got.errors[0], "2: column 'a': '" + std::string(40, 'z') + "...' is not a number");
}

TEST(CliCsvReader, a_record_longer_than_the_buffer_grows_it) {
  TempDir d;
  std::string header, row;
  for (int i = 0; i < 200000; ++i) {  // about 1.5 MB per line, more than the 1 MiB buffer
    header += i ? ",c" : "c";
    header += std::to_string(i);
    row += i ? "," : "";
    row += std::to_string(i);
  }
  const auto got = read_all(d.write("a.csv", header + "\n" + row + "\n" + row + "\n"),
                            {"c0", "c199999", "c100000"});
  ASSERT_TRUE(got.errors.empty()) << got.errors.front();
  EXPECT_EQ(got.rows, (std::vector<std::vector<double>>{{0, 199999, 100000}, {0, 199999, 100000}}));
}

TEST(CliCsvReader, rows_across_buffer_refills_and_a_quoted_record_across_one) {
  TempDir d;
  std::string text = "k,v\n";
  double sum = 0;
  for (int k = 0; k < 300000; ++k) {
    text += std::to_string(k) + (k % 1000 == 0 ? ",\"0.5\"\n" : ",0.5\n");
    sum += k;
  }
  const auto got = read_all(d.write("a.csv", text), {"k", "v"});
  ASSERT_TRUE(got.errors.empty()) << got.errors.front();
  ASSERT_EQ(got.rows.size(), 300000u);
  double s = 0;
  for (std::size_t i = 0; i < got.rows.size(); ++i) {
    ASSERT_EQ(got.rows[i][0], static_cast<double>(i));
    ASSERT_EQ(got.rows[i][1], 0.5);
    s += got.rows[i][0];
  }
  EXPECT_EQ(s, sum);
}

TEST(CliCsvReader, missing_column_names_the_column_and_the_header) {
  TempDir d;
  CsvReader r(d.write("a.csv", "t,x\n"));
  r.read_header();
  try {
    r.select(std::vector<std::string>{"t", "y"});
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()),
              (d / "a.csv").string() + ":1: missing column 'y' (the header has t, x)");
  }
}

TEST(CliCsvReader, an_unopenable_path_is_a_usage_error) {
  EXPECT_THROW(CsvReader("/nonexistent/file.csv"), dremcli::UsageError);
  TempDir d;
  EXPECT_THROW(CsvReader(d.path().string()), dremcli::UsageError);
}

TEST(CliCsvReader, bytes_read_reaches_the_file_size) {
  TempDir d;
  const std::string text = "a\n1\n2\n3\n";
  CsvReader r(d.write("a.csv", text));
  EXPECT_EQ(r.size(), text.size());
  r.read_header();
  r.select(std::vector<std::string>{"a"});
  double v;
  while (r.next({&v, 1}) != Row::end) {
  }
  EXPECT_EQ(r.bytes_read(), text.size());
}

TEST(CliCsvWriter, numbers_read_back_to_the_same_double) {
  TempDir d;
  const std::string path = (d / "o.csv").string();
  std::mt19937_64 rng(42);
  std::vector<std::vector<double>> rows;
  {
    CsvWriter w(path);
    w.write_header(std::vector<std::string>{"a", "b", "c"});
    for (int i = 0; i < 20000; ++i) {
      std::vector<double> row(3);
      for (auto& x : row) {
        const std::uint64_t bits = rng();
        std::memcpy(&x, &bits, sizeof x);
        if (!std::isfinite(x)) x = static_cast<double>(bits >> 11) * 1e-300;
      }
      if (i % 2 == 1) {  // magnitudes where the fixed layout is used, and around its edges
        std::uniform_real_distribution<double> mant(1.0, 10.0);
        std::uniform_int_distribution<int> exp10(-8, 18);
        for (auto& x : row) x = mant(rng) * std::pow(10.0, exp10(rng)) * (rng() % 2 ? 1 : -1);
        if (i % 6 == 1) row[0] = std::round(row[0]);
      }
      if (i == 0) {
        row = {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), -0.0};
      }
      w.write_row(row);
      rows.push_back(row);
    }
    w.flush();
  }
  const auto got = read_all(path, {"a", "b", "c"});
  ASSERT_TRUE(got.errors.empty()) << got.errors.front();
  ASSERT_EQ(got.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      ASSERT_EQ(std::memcmp(&got.rows[i][j], &rows[i][j], sizeof(double)), 0) << i << "," << j;
    }
  }
}

TEST(CliCsvWriter, numbers_are_fixed_for_exponents_minus_4_to_15_and_scientific_outside) {
  TempDir d;
  const std::string path = (d / "o.csv").string();
  {
    CsvWriter w(path);
    w.write_row(std::vector<double>{100000, -0.0, 0, 999999999999999, 1e15, 1.25e15, 1e16});
    w.write_row(std::vector<double>{1e-4, 1e-5, -1.5e-5, 0.00012, 0.1, -2.5, 123456.789});
    w.write_row(std::vector<double>{0.30000000000000004, 5e300, -2.2250738585072014e-308});
  }
  EXPECT_EQ(dremtest::read_file(path),
            "100000,-0,0,999999999999999,1000000000000000,1250000000000000,1e+16\n"
            "0.0001,1e-05,-1.5e-05,0.00012,0.1,-2.5,123456.789\n"
            "0.30000000000000004,5e+300,-2.2250738585072014e-308\n");
}

TEST(CliCsvWriter, header_names_needing_quotes_are_quoted) {
  TempDir d;
  const std::string path = (d / "o.csv").string();
  {
    CsvWriter w(path);
    w.write_header(std::vector<std::string>{"t", "a,b", "say \"x\"", " pad"});
    w.write_row(std::vector<double>{1, 2, 3, 4});
  }
  EXPECT_EQ(dremtest::read_file(path), "t,\"a,b\",\"say \"\"x\"\"\",\" pad\"\n1,2,3,4\n");
}

TEST(CliCsvWriter, rows_stay_in_the_buffer_until_flushed_and_are_written_whole) {
  TempDir d;
  const std::string path = (d / "o.csv").string();
  CsvWriter w(path);
  w.write_row(std::vector<double>{1.5, 2});
  EXPECT_EQ(dremtest::read_file(path), "");
  w.flush();
  EXPECT_EQ(dremtest::read_file(path), "1.5,2\n");
  // More than the buffer holds: every write ends on a line boundary.
  for (int i = 0; i < 100000; ++i) w.write_row(std::vector<double>{0.1 * i, -1.0 / (i + 1)});
  const std::string partial = dremtest::read_file(path);
  ASSERT_FALSE(partial.empty());
  EXPECT_EQ(partial.back(), '\n');
}

}  // namespace

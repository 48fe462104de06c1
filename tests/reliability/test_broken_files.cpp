// `drem estimate` on broken files, generated here: truncated rows, binary garbage, a 1 MB line, a
// UTF-8 byte order mark, only a header, NaN and Inf written out, negative and repeated times.
// Each gives its documented exit code (docs/reliability.md; 3 = bad input data) and message, and
// every row before the fault is written, intact. (tests/cli/test_estimate_command.cpp covers the
// plain cases: nan, inf, -infinity, 1e999, empty fields, wrong field counts, repeated and
// decreasing times, quotes, a BOM before a plain header, a header alone.)
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "run_drem.hpp"

namespace {

using dremtest::run_drem;
using dremtest::RunResult;
using dremtest::TempDir;

class BrokenFiles : public ::testing::Test {
 protected:
  RunResult echo(const std::string& text, std::vector<std::string> extra = {}) {
    const std::string in = dir.write("data.csv", text);
    std::vector<std::string> args{"estimate", "echo", "--input", in, "--set=columns=[\"x\",\"y\"]"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_drem(args);
  }
  std::string err(const std::string& rest) const {
    return "drem: " + (dir / "data.csv").string() + rest + "\n";
  }
  TempDir dir;
};

const std::string good = "t,x,y\n0,1,2\n0.5,3,4\n";  // and its output: the same rows

TEST_F(BrokenFiles, a_file_cut_in_the_middle_of_a_row_keeps_the_rows_before) {
  auto r = echo(good + "1,5");  // cut after a field, no newline
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, good);
  EXPECT_EQ(r.err, err(":4: row has 2 fields, the header has 3"));
  r = echo(good + "1,5,6e");  // cut inside a number
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, good);
  EXPECT_EQ(r.err, err(":4: column 'y': '6e' is not a number"));
  r = echo(good + "1,5,6");  // cut exactly at the end of the last number: a complete row
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, good + "1,5,6\n");
}

// Random bytes (NUL, ESC and the rest) after good rows: exit 3 at the line the garbage starts,
// the rows before written, no control character of the file in the message.
TEST_F(BrokenFiles, binary_garbage_after_good_rows_is_a_data_error_at_its_line) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    std::string junk(512, '\0');
    for (char& c : junk) c = static_cast<char>(rng() & 0xff);
    junk[0] = '\x1b';  // a terminal escape
    const auto r = echo(good + junk);
    EXPECT_EQ(r.exit_code, 3) << trial;
    EXPECT_EQ(r.out, good) << trial;
    EXPECT_EQ(r.err.rfind(err(":4: ").substr(0, err(":4: ").size() - 1), 0), 0u) << r.err;
    for (const char c : r.err.substr(0, r.err.size() - 1)) {
      ASSERT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << trial << ": " << r.err;
    }
  }
}

TEST_F(BrokenFiles, a_binary_file_is_a_missing_column_error_with_the_header_escaped) {
  const auto r =
      echo(std::string("\x7f"
                       "ELF\x02\x01\x01\0\0\0,\x1b[2J\n\x01\x02\x03\n",
                       20));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, err(":1: missing column 't' (the header has \\x7fELF\\x02\\x01\\x01\\x00\\x00"
                       "\\x00, \\x1b[2J)"));
}

// A 1 MiB line: in a column drem does not read it is passed over; in a column it reads it is
// a bad number, the message cut short. A line over 64 MiB is refused.
TEST_F(BrokenFiles, a_one_megabyte_line_is_read_whole) {
  const std::string big(std::size_t{1} << 20, 'z');
  auto r = echo("t,x,y,note\n0,1,2,a\n1,3,4," + big + "\n2,5,6,b\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n2,5,6\n");
  r = echo(good + "1," + std::string(std::size_t{1} << 20, '7') + "x,8\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, good);
  EXPECT_EQ(r.err, err(":4: column 'x': '" + std::string(40, '7') + "...' is not a number"));
}

TEST_F(BrokenFiles, a_line_longer_than_64_mib_is_refused_after_the_rows_before) {
  const auto r = echo(good + "1,2," + std::string((std::size_t{64} << 20) + 16, '3') + "\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, good);
  EXPECT_EQ(r.err, err(":4: a line longer than 64 MiB"));
}

// The byte order mark of Excel's "CSV UTF-8" export is skipped (with CRLF line ends and a quoted
// header too); a mark alone is an empty file; a mark anywhere else is data.
TEST_F(BrokenFiles, a_utf8_byte_order_mark_is_skipped_at_the_start_only) {
  auto r = echo("\xEF\xBB\xBF\"t\",\"x\",\"y\"\r\n0,1,2\r\n0.5,3,4\r\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, good);
  r = echo("\xEF\xBB\xBF");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, err(": empty file, expected a header row naming the columns"));
  r = echo(good +
           "\xEF\xBB\xBF"
           "1,5,6\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, good);
  EXPECT_EQ(r.err, err(":4: column 't': '\xEF\xBB\xBF"
                       "1' is not a number"));
}

TEST_F(BrokenFiles, only_a_header_without_a_newline_writes_the_header_and_exits_0) {
  const auto r = echo("t,x,y");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n");
  EXPECT_EQ(r.err,
            "drem: warning: " + (dir / "data.csv").string() + " has a header but no data rows\n");
}

TEST_F(BrokenFiles, nan_and_inf_in_any_spelling_are_not_finite) {
  for (const char* v : {"NAN", "-nan", "nan(0x1)", "+Inf", "INFINITY", "-inf"}) {
    const auto r = echo(good + "1,3," + v + "\n");
    EXPECT_EQ(r.exit_code, 3) << v;
    EXPECT_EQ(r.out, good) << v;
    EXPECT_EQ(r.err, err(std::string(":4: column 'y': '") + v + "' is not finite")) << v;
  }
}

// Negative times are times like any other; a repeated one (-0 after 0 too) is refused.
TEST_F(BrokenFiles, negative_times_are_accepted_and_repeated_ones_refused) {
  auto r = echo("t,x,y\n-3,1,2\n-2.5,3,4\n-0,5,6\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n-3,1,2\n-2.5,3,4\n-0,5,6\n");
  r = echo("t,x,y\n-3,1,2\n-2.5,3,4\n-2.5,5,6\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "t,x,y\n-3,1,2\n-2.5,3,4\n");
  EXPECT_EQ(r.err, err(":4: column 't': -2.5 is not after the previous time -2.5 (line 3)"));
  r = echo("t,x,y\n0,1,2\n-0,3,4\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, err(":3: column 't': -0 is not after the previous time 0 (line 2)"));
  // With --skip-bad-rows the repeated row is dropped and the run goes on.
  r = echo("t,x,y\n0,1,2\n0,3,4\n1,5,6\n", {"--skip-bad-rows"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,5,6\n");
}

}  // namespace

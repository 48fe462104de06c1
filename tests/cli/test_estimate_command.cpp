// End-to-end tests of `drem estimate`, run on the built command with the hidden `echo` model
// (copies the columns named by `columns` to the output, times transform.gain): what is accepted,
// every bad input with its exit code, message and the rows written before it, config errors
// before any data is read, --every, --skip-bad-rows, standard input and streaming.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include "run_drem.hpp"

namespace {

using dremtest::count_of;
using dremtest::run_drem;
using dremtest::RunOptions;
using dremtest::RunResult;
using dremtest::TempDir;

const std::string xy = "--set=columns=[\"x\",\"y\"]";

class CliEstimate : public ::testing::Test {
 protected:
  // drem estimate echo --input FILE(text) --set columns=["x","y"] EXTRA...
  RunResult echo(const std::string& text, std::vector<std::string> extra = {}) {
    const std::string in = dir.write("data.csv", text);
    std::vector<std::string> args{"estimate", "echo", "--input", in, xy};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_drem(args);
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  TempDir dir;
};

// ---- accepted input ------------------------------------------------------------------------

TEST_F(CliEstimate, copies_every_row_of_a_clean_file_exactly) {
  const auto r = echo("t,x,y\n0,1,2\n0.5,3.25,-4\n1,1e-7,5e300\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n0.5,3.25,-4\n1,1e-07,5e+300\n");
  EXPECT_EQ(r.err, "");
}

TEST_F(CliEstimate, output_numbers_read_back_to_the_same_double) {
  const auto r =
      echo("t,x,y\n0,0.1,0.30000000000000004\n1,2.2250738585072014e-308,1.7976931348623157e308\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      r.out,
      "t,x,y\n0,0.1,0.30000000000000004\n1,2.2250738585072014e-308,1.7976931348623157e+308\n");
}

TEST_F(CliEstimate, finds_columns_by_name_in_any_order_and_ignores_extra_columns) {
  const auto r = echo("note,y,extra,t,x\nabc,2,zzz,0,1\n,4,,1,3\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n");
}

TEST_F(CliEstimate, accepts_crlf_line_ends) {
  const auto r = echo("t,x,y\r\n0,1,2\r\n1,3,4\r\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n");
}

TEST_F(CliEstimate, accepts_double_quoted_fields_and_header_names) {
  const auto r = echo(
      "\"t\",\"x\",\"y\",\"a, \"\"quoted\"\" note\"\n\"0\",\"1\",2,\"hi, "
      "there\"\n1,\"3\",\"4\",\"two\nlines\"\n2,5,6,x\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n2,5,6\n");
}

TEST_F(CliEstimate, skips_a_utf8_byte_order_mark) {
  const auto r = echo("\xEF\xBB\xBFt,x,y\n0,1,2\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n");
}

TEST_F(CliEstimate, accepts_spaces_around_fields_and_a_leading_plus) {
  const auto r = echo("t , x,\ty\n 0 ,+1,  2\t\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n");
}

TEST_F(CliEstimate, skips_blank_lines_and_reads_a_last_line_without_newline) {
  const auto r = echo("\nt,x,y\n\n0,1,2\n   \n1,3,4");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n");
}

TEST_F(CliEstimate, reads_standard_input_when_the_input_is_a_dash) {
  RunOptions opt;
  opt.stdin_data = "t,x,y\n0,1,2\n1,3,4\n";
  const auto r = run_drem({"estimate", "echo", "--input", "-", xy}, opt);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n");
}

TEST_F(CliEstimate, stdin_errors_are_reported_as_stdin_with_the_line) {
  RunOptions opt;
  opt.stdin_data = "t,x,y\n0,1,2\n1,oops,4\n";
  const auto r = run_drem({"estimate", "echo", "--input", "-", xy}, opt);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n");
  EXPECT_EQ(r.err, "drem: <stdin>:3: column 'x': 'oops' is not a number\n");
}

TEST_F(CliEstimate, writes_the_output_file_given_by_output) {
  const auto r = echo("t,x,y\n0,1,2\n", {"--output", path("out.csv")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(dremtest::read_file(dir / "out.csv"), "t,x,y\n0,1,2\n");
}

TEST_F(CliEstimate, reads_many_rows_across_read_buffer_boundaries) {
  std::string text = "t,x,y\n";
  std::string expect = "t,x,y\n";
  for (int k = 0; k < 200000; ++k) {  // about 4 MB: several 1 MiB buffer refills
    const std::string row =
        std::to_string(k) + "," + std::to_string(k % 977) + "," + std::to_string(-k) + "\n";
    text += row;
    expect += row;
  }
  const auto r = echo(text);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out == expect) << "outputs differ; sizes " << r.out.size() << " vs "
                               << expect.size();
}

// A regular file is parsed on a thread of its own, in blocks of a few thousand rows
// (src/cli/background_reader.hpp); standard input is read on the main thread. Bad rows spread over
// many blocks, and a fatal one far in, must give the same rows, warnings and message both ways.
TEST_F(CliEstimate, a_file_parsed_ahead_gives_what_standard_input_gives_across_many_blocks) {
  std::string text = "t,x,y\n", clean = "t,x,y\n";
  for (int k = 0; k < 60000; ++k) {
    const std::string good = std::to_string(k) + "," + std::to_string(k % 13) + ",1\n";
    clean += good;
    // 8 bad rows (k = 5, 7924, ...), skipped with --skip-bad-rows.
    text += k % 7919 == 5 ? std::to_string(k) + ",oops," + std::to_string(k) + "\n" : good;
  }
  const std::string fatal = clean + "60000,1\n60001,2,3\n";  // line 60002: 2 fields
  for (const auto& [input, skip] : {std::pair{text, true}, std::pair{fatal, false}}) {
    const std::string in = dir.write("blocks.csv", input);
    std::vector<std::string> file_args{"estimate", "echo", "--input", in, xy};
    if (skip) file_args.push_back("--skip-bad-rows");
    const auto from_file = run_drem(file_args);
    RunOptions opt;
    opt.stdin_data = input;
    std::vector<std::string> pipe_args{"estimate", "echo", "--input", "-", xy};
    if (skip) pipe_args.push_back("--skip-bad-rows");
    const auto from_pipe = run_drem(pipe_args, opt);
    EXPECT_EQ(from_file.exit_code, skip ? 0 : 3) << from_file.err;
    EXPECT_EQ(from_pipe.exit_code, from_file.exit_code);
    EXPECT_TRUE(from_file.out == from_pipe.out) << "outputs differ";
    EXPECT_EQ(count_of(from_file.out, "\n"), skip ? 60000 - 8 + 1 : 60000 + 1);
    // The messages are the same but for the input's name.
    std::string err = from_pipe.err;
    for (std::size_t at; (at = err.find("<stdin>")) != std::string::npos;) err.replace(at, 7, in);
    EXPECT_EQ(from_file.err, err);
    if (!skip) {
      EXPECT_NE(from_file.err.find(in + ":60002: row has 2 fields"), std::string::npos);
    }
  }
}

TEST_F(CliEstimate, header_only_writes_the_header_exits_0_and_warns) {
  const auto r = echo("t,x,y\n");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n");
  EXPECT_EQ(r.err, "drem: warning: " + path("data.csv") + " has a header but no data rows\n");
}

// ---- bad input: exit 3, message, and every row before it written ----------------------------

struct BadCase {
  const char* name;
  const char* text;
  const char* rows_before;  // output expected before the error
  const char* message;      // after "drem: DATA:"
};

class CliBadInput : public CliEstimate, public ::testing::WithParamInterface<BadCase> {};

TEST_P(CliBadInput, exits_3_naming_file_line_and_column_after_writing_the_rows_before) {
  const auto& c = GetParam();
  const auto r = echo(c.text);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.out, c.rows_before);
  EXPECT_EQ(r.err, "drem: " + path("data.csv") + c.message + "\n");
}

TEST_P(CliBadInput, with_an_output_file_the_rows_before_are_in_the_file) {
  const auto& c = GetParam();
  const auto r = echo(c.text, {"--output", path("out.csv")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(dremtest::read_file(dir / "out.csv"), c.rows_before);
}

const BadCase bad_cases[] = {
    {"not_a_number", "t,x,y\n0,1,2\n1,3,4\n2,abc,5\n3,6,7\n", "t,x,y\n0,1,2\n1,3,4\n",
     ":4: column 'x': 'abc' is not a number"},
    {"trailing_garbage", "t,x,y\n0,1,2\n1,3.5kg,4\n", "t,x,y\n0,1,2\n",
     ":3: column 'x': '3.5kg' is not a number"},
    {"nan", "t,x,y\n0,1,2\n1,3,nan\n", "t,x,y\n0,1,2\n", ":3: column 'y': 'nan' is not finite"},
    {"inf", "t,x,y\n0,1,2\n1,inf,3\n", "t,x,y\n0,1,2\n", ":3: column 'x': 'inf' is not finite"},
    {"minus_infinity", "t,x,y\n0,-infinity,2\n", "t,x,y\n",
     ":2: column 'x': '-infinity' is not finite"},
    {"nan_time", "t,x,y\n0,1,2\nNaN,3,4\n", "t,x,y\n0,1,2\n",
     ":3: column 't': 'NaN' is not finite"},
    {"out_of_range", "t,x,y\n0,1,2\n1,1e999,4\n", "t,x,y\n0,1,2\n",
     ":3: column 'x': '1e999' is out of range"},
    {"empty_field", "t,x,y\n0,1,2\n1,,4\n", "t,x,y\n0,1,2\n", ":3: column 'x': empty field"},
    {"too_few_fields", "t,x,y\n0,1,2\n1,3\n", "t,x,y\n0,1,2\n",
     ":3: row has 2 fields, the header has 3"},
    {"too_many_fields", "t,x,y\n0,1,2\n1,3,4,5\n", "t,x,y\n0,1,2\n",
     ":3: row has 4 fields, the header has 3"},
    {"time_repeated", "t,x,y\n0,1,2\n0.5,3,4\n0.5,5,6\n", "t,x,y\n0,1,2\n0.5,3,4\n",
     ":4: column 't': 0.5 is not after the previous time 0.5 (line 3)"},
    {"time_decreasing", "t,x,y\n0,1,2\n1,3,4\n\n0.25,5,6\n", "t,x,y\n0,1,2\n1,3,4\n",
     ":5: column 't': 0.25 is not after the previous time 1 (line 3)"},
    {"time_gap", "t,x,y\n0,1,2\n1,3,4\n2,5,6\n13,7,8\n", "t,x,y\n0,1,2\n1,3,4\n2,5,6\n",
     ":5: column 't': 13 comes 11 after the previous time (line 4): a gap of 11 times the first "
     "step 1 (more than --max-gap 10; --max-gap 0 takes any step as one step of the declared "
     "hold)"},
    {"line_counted_through_crlf_and_blank_lines", "t,x,y\r\n\r\n0,1,2\r\n1,x,4\r\n",
     "t,x,y\n0,1,2\n", ":4: column 'x': 'x' is not a number"},
    {"line_counted_through_a_quoted_newline", "t,x,y,n\n0,1,2,\"a\nb\"\n1,z,4,c\n",
     "t,x,y\n0,1,2\n", ":4: column 'x': 'z' is not a number"},
    {"unterminated_quote", "t,x,y\n0,1,2\n1,\"3,4\n", "t,x,y\n0,1,2\n",
     ":3: unterminated quoted field (field 2)"},
    {"text_after_closing_quote", "t,x,y\n0,1,2\n1,\"3\"4,5\n", "t,x,y\n0,1,2\n",
     ":3: unexpected text after the closing quote of field 2"},
    {"missing_column", "t,x,z\n0,1,2\n", "", ":1: missing column 'y' (the header has t, x, z)"},
    {"missing_time_column", "time,x,y\n0,1,2\n", "",
     ":1: missing column 't' (the header has time, x, y)"},
    {"needed_column_twice", "t,x,y,x\n0,1,2,3\n", "",
     ":1: column 'x' appears twice in the header (fields 2 and 4)"},
    {"empty_file", "", "", ": empty file, expected a header row naming the columns"},
    {"only_blank_lines", "\n\r\n  \n", "",
     ": empty file, expected a header row naming the columns"},
};

INSTANTIATE_TEST_SUITE_P(Cases, CliBadInput, ::testing::ValuesIn(bad_cases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(CliEstimate, a_row_the_model_rejects_exits_3_with_the_models_reason) {
  const auto r = echo("t,x,y\n0,1,2\n1,30,4\n", {"--set", "transform.reject_above=10"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n");
  EXPECT_EQ(r.err, "drem: " + path("data.csv") +
                       ":3: column 'x': 30 is above transform.reject_above = 10\n");
}

// A step up to --max-gap first steps is taken; --max-gap 0 takes any (irregular sampling); a gap
// is not skipped by --skip-bad-rows (every later row would be a gap from the last good one).
TEST_F(CliEstimate, max_gap_sets_the_largest_step_and_zero_takes_any) {
  const std::string text = "t,x,y\n0,1,2\n1,3,4\n13,7,8\n14,9,10\n";
  const std::string all = "t,x,y\n0,1,2\n1,3,4\n13,7,8\n14,9,10\n";
  const auto wide = echo(text, {"--max-gap", "12"});
  EXPECT_EQ(wide.exit_code, 0) << wide.err;
  EXPECT_EQ(wide.out, all);
  const auto any = echo(text, {"--max-gap", "0"});
  EXPECT_EQ(any.exit_code, 0) << any.err;
  EXPECT_EQ(any.out, all);
  const auto skip = echo(text, {"--skip-bad-rows"});
  EXPECT_EQ(skip.exit_code, 3);
  EXPECT_EQ(skip.out, "t,x,y\n0,1,2\n1,3,4\n");
  EXPECT_NE(skip.err.find(":4: column 't': 13 comes 12 after"), std::string::npos) << skip.err;
  const auto negative = echo(text, {"--max-gap", "-1"});
  EXPECT_EQ(negative.exit_code, 2);
}

// ---- --skip-bad-rows ------------------------------------------------------------------------

TEST_F(CliEstimate, skip_bad_rows_writes_the_good_rows_warns_and_counts_the_bad) {
  const auto r = echo("t,x,y\n0,1,2\n1,abc,3\n2,4\n3,5,6\n3,7,8\n4,9,10\n", {"--skip-bad-rows"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n3,5,6\n4,9,10\n");
  const std::string f = path("data.csv");
  EXPECT_EQ(r.err,
            "drem: warning: " + f + ":3: column 'x': 'abc' is not a number (row skipped)\n" +
                "drem: warning: " + f + ":4: row has 2 fields, the header has 3 (row skipped)\n" +
                "drem: warning: " + f +
                ":6: column 't': 3 is not after the previous time 3 (line 5) (row skipped)\n" +
                "drem: skipped 3 bad rows\n");
}

TEST_F(CliEstimate, skip_bad_rows_shows_ten_warnings_then_only_the_count) {
  std::string text = "t,x,y\n";
  for (int k = 0; k < 25; ++k) {
    text += std::to_string(k) + (k % 5 == 0 ? ",1,2\n" : ",bad,2\n");
  }
  const auto r = echo(text, {"--skip-bad-rows"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n5,1,2\n10,1,2\n15,1,2\n20,1,2\n");
  EXPECT_EQ(count_of(r.err, "(row skipped)"), 10u);
  EXPECT_NE(r.err.find("drem: (10 more bad rows not shown)\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("drem: skipped 20 bad rows\n"), std::string::npos) << r.err;
}

TEST_F(CliEstimate, skip_bad_rows_does_not_excuse_a_missing_column) {
  const auto r = echo("t,x\n0,1\n", {"--skip-bad-rows"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "");
}

// ---- --every --------------------------------------------------------------------------------

TEST_F(CliEstimate, every_n_writes_rows_0_n_2n_of_the_good_rows) {
  std::string text = "t,x,y\n";
  for (int k = 0; k < 10; ++k) text += std::to_string(k) + ",1,2\n";
  const auto r = echo(text, {"--every", "4"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n4,1,2\n8,1,2\n");
}

TEST_F(CliEstimate, every_zero_is_a_usage_error) {
  const auto r = echo("t,x,y\n0,1,2\n", {"--every", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("--every"), std::string::npos) << r.err;
}

// ---- config and usage errors: exit 2, naming the key, before any data is read ---------------

// The input would fail (missing column y, exit 3), so exit 2 with nothing written shows the
// config was checked first; the output file is not even created.
class CliConfigFirst : public CliEstimate {
 protected:
  RunResult run(std::vector<std::string> args) {
    const std::string in = dir.write("data.csv", "t,x\n0,1\n");
    std::vector<std::string> all{"estimate", "echo", "--input", in, "--output", path("out.csv")};
    all.insert(all.end(), args.begin(), args.end());
    auto r = run_drem(all);
    EXPECT_FALSE(dremtest::fs::exists(dir / "out.csv"));
    EXPECT_EQ(r.out, "");
    return r;
  }
};

TEST_F(CliConfigFirst, unknown_key_exits_2_and_suggests_the_nearest_key) {
  const auto r = run({xy, "--set", "transform.gian=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: unknown key 'transform.gian' (did you mean 'transform.gain'?)\n");
}

TEST_F(CliConfigFirst, every_unknown_key_is_listed) {
  const auto r = run({xy, "--set", "foo=1", "--set", "stage1.gama=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: unknown key 'foo'\ndrem: unknown key 'stage1.gama'\n");
}

TEST_F(CliConfigFirst, wrong_type_exits_2_naming_key_expected_and_got) {
  const auto r = run({xy, "--set", "transform.gain=fast"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: config key 'transform.gain': expected a number, got string\n");
}

TEST_F(CliConfigFirst, wrong_element_type_in_an_array_is_named) {
  const auto r = run({"--set", "columns=[\"x\", 2]"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drem: config key 'columns': expected an array of strings, got an array with an "
            "integer at index 1\n");
}

TEST_F(CliConfigFirst, missing_required_key_exits_2_naming_it) {
  const auto r = run({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: missing required config key 'columns'\n");
}

TEST_F(CliConfigFirst, invalid_value_exits_2_with_the_models_reason) {
  const auto r = run({xy, "--set", "transform.reject_above=-1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: config key 'transform.reject_above': must be positive, got -1\n");
}

TEST_F(CliConfigFirst, errors_in_a_config_file_name_the_file_and_line) {
  const std::string cfg =
      dir.write("c.toml", "columns = [\"x\", \"y\"]\n\n[transform]\ngain = \"two\"\n");
  const auto r = run({"--config", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drem: config key 'transform.gain': expected a number, got string (" + cfg + ":4)\n");
}

TEST_F(CliConfigFirst, unknown_key_in_a_config_file_names_the_file_and_line) {
  const std::string cfg = dir.write("c.toml", "columns = [\"x\", \"y\"]\n[transform]\ngian = 2\n");
  const auto r = run({"--config", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: unknown key 'transform.gian' (did you mean 'transform.gain'?) (" + cfg +
                       ":3)\n");
}

TEST_F(CliConfigFirst, an_unused_empty_table_is_an_unknown_key) {
  const std::string cfg = dir.write("c.toml", "columns = [\"x\", \"y\"]\n[stage3]\n");
  const auto r = run({"--config", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: unknown key 'stage3' (" + cfg + ":2)\n");
}

TEST_F(CliConfigFirst, toml_syntax_error_exits_2_with_line_and_column) {
  const std::string cfg = dir.write("c.toml", "columns = [\"x\"\n");
  const auto r = run({"--config", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drem: " + cfg + ":", 0), 0u) << r.err;
}

TEST_F(CliConfigFirst, missing_config_file_exits_2) {
  const auto r = run({"--config", path("nope.toml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: cannot read config file '" + path("nope.toml") + "': no such file\n");
}

TEST_F(CliConfigFirst, set_without_equals_exits_2) {
  const auto r = run({xy, "--set", "transform.gain"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "drem: --set 'transform.gain': expected key=value\n");
}

TEST_F(CliConfigFirst, set_through_a_value_that_is_not_a_table_exits_2) {
  const auto r = run({xy, "--set", "transform.gain=2", "--set", "transform.gain.x=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drem: --set 'transform.gain.x=1': 'transform.gain' is an integer, not a table\n");
}

TEST_F(CliConfigFirst, set_with_an_index_past_the_end_of_an_array_exits_2) {
  const auto r = run({xy, "--set", "columns.2=\"z\""});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drem: --set 'columns.2=\"z\"': 'columns.2' is not an element of the array (2 "
            "elements, numbered from 0)\n");
}

TEST_F(CliEstimate, set_with_an_index_replaces_an_array_element) {
  const auto r = echo("t,x,y\n0,1,2\n", {"--set", "columns.1=\"x\""});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,x\n0,1,1\n");
}

TEST_F(CliConfigFirst, set_with_a_malformed_array_exits_2) {
  const auto r = run({"--set", "columns=[\"x\""});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drem: --set 'columns=[\"x\"': not a valid TOML value", 0), 0u) << r.err;
}

TEST_F(CliConfigFirst, unknown_model_exits_2) {
  const std::string in = dir.write("data.csv", "t,x\n0,1\n");
  const auto r = run_drem({"estimate", "nosuchmodel", "--input", in});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("drem: unknown model 'nosuchmodel' (models: ", 0), 0u) << r.err;
}

TEST_F(CliEstimate, missing_input_file_exits_2_without_touching_the_output) {
  dir.write("out.csv", "keep me\n");
  const auto r =
      run_drem({"estimate", "echo", "--input", path("nope.csv"), "--output", path("out.csv"), xy});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "drem: cannot open input '" + path("nope.csv") + "': No such file or directory\n");
  EXPECT_EQ(dremtest::read_file(dir / "out.csv"), "keep me\n");
}

TEST_F(CliEstimate, missing_input_option_exits_2) {
  const auto r = run_drem({"estimate", "echo", xy});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--input"), std::string::npos) << r.err;
}

TEST_F(CliEstimate, unknown_option_exits_2) {
  const auto r = run_drem({"estimate", "echo", "--input", "-", "--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
}

// ---- --set values and the config file -------------------------------------------------------

TEST_F(CliEstimate, set_reads_numbers_and_the_last_set_wins) {
  const auto r = echo("t,x,y\n0,1,2\n", {"--set", "transform.gain=3", "--set=transform.gain=2.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,2.5,5\n");
}

TEST_F(CliEstimate, set_overrides_the_config_file) {
  const std::string cfg =
      dir.write("c.toml", "columns = [\"y\"]\n[transform]\ngain = 10\nreject_above = 1e9\n");
  const std::string in = dir.write("data.csv", "t,x,y\n0,1,2\n");
  const auto r = run_drem(
      {"estimate", "echo", "--input", in, "--config", cfg, "--set", "transform.gain=-1", xy});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "t,x,y\n0,-1,-2\n");
}

TEST_F(CliEstimate, set_takes_a_bare_word_as_a_string) {
  const std::string in = dir.write("data.csv", "t,x,y\n0,1,2\n");
  const auto r = run_drem({"estimate", "echo", "--input", in, "--set", "columns=[x]"});
  // [x] is not TOML (bare words are not values inside arrays): a usage error, not a string.
  EXPECT_EQ(r.exit_code, 2);
  const auto r2 = run_drem({"estimate", "echo", "--input", in, "--set", "columns=y"});
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_EQ(r2.err, "drem: config key 'columns': expected an array of strings, got string\n");
}

// ---- streaming and stopping -----------------------------------------------------------------

TEST_F(CliEstimate, rows_are_written_while_the_input_is_still_open) {
  dremtest::Child c({"estimate", "echo", "--input", "-", xy}, {});
  c.send("t,x,y\n0,1,2\n1,3,4\n");
  const bool seen =
      c.pump_until([&] { return c.out() == "t,x,y\n0,1,2\n1,3,4\n"; }, std::chrono::seconds(20));
  EXPECT_TRUE(seen) << "output so far: '" << c.out() << "'";
  c.send("2,5,6\n");
  c.close_stdin();
  const auto r = c.finish();
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y\n0,1,2\n1,3,4\n2,5,6\n");
}

TEST_F(CliEstimate, a_run_stopped_while_waiting_for_input_has_written_every_complete_row) {
  dremtest::Child c({"estimate", "echo", "--input", "-", xy}, {});
  std::string rows = "t,x,y\n";
  for (int k = 0; k < 50000; ++k) rows += std::to_string(k) + ",1.5,-2.25\n";
  c.send(rows);
  c.send("50000,7,");  // half a row, then nothing: drem waits for the rest
  // Before waiting for more input, drem writes out every row it has.
  ASSERT_TRUE(c.pump_until([&] { return c.out().size() == rows.size(); }, std::chrono::seconds(30)))
      << c.out().size() << " of " << rows.size();
  ::kill(c.pid(), SIGTERM);
  const auto r = c.finish();
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(r.out == rows);  // and not the half row
}

TEST_F(CliEstimate, a_run_stopped_in_the_middle_leaves_only_complete_rows_in_order) {
  dremtest::Child c({"estimate", "echo", "--input", "-", xy}, {});
  std::string rows = "t,x,y\n";
  for (int k = 0; k < 400000; ++k) rows += std::to_string(k) + ",1.5,-2.25\n";
  c.send(rows);
  ASSERT_TRUE(c.pump_until([&] { return c.out().size() > 100000; }, std::chrono::seconds(30)));
  ::kill(c.pid(), SIGINT);
  const auto r = c.finish();
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_EQ(rows.compare(0, r.out.size(), r.out), 0) << "output is not a prefix of the rows";
  if (r.out.size() < rows.size()) {
    EXPECT_EQ(r.signal, SIGINT);
  }
}

// ---- progress -------------------------------------------------------------------------------

TEST_F(CliEstimate, progress_line_appears_only_when_stderr_is_a_terminal) {
  std::string text = "t,x,y\n";
  for (int k = 0; k < 3000000; ++k) text += std::to_string(k) + ",1.5,-2.25\n";
  const std::string in = dir.write("big.csv", text);
  text.clear();
  const std::vector<std::string> args{"estimate", "echo", "--input", in, xy};

  // stderr a pipe: silent.
  const auto quiet = run_drem(args);
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");

  // stderr a terminal, stdout not: rows, rows/s and percent, erased at the end.
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(master);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(slave, 2);
    std::vector<std::string> copy = args;
    std::vector<char*> argv{const_cast<char*>(DREM_EXE)};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(DREM_EXE, argv.data());
    ::_exit(127);
  }
  ::close(slave);
  std::string tty;
  char buf[4096];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;)
    tty.append(buf, static_cast<std::size_t>(n));
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_NE(tty.find("\rdrem: "), std::string::npos) << tty;
  EXPECT_NE(tty.find(" rows, "), std::string::npos) << tty;
  EXPECT_NE(tty.find("M rows/s, "), std::string::npos) << tty;
  EXPECT_NE(tty.find(" %"), std::string::npos) << tty;
  EXPECT_GE(tty.size(), 4u);
  EXPECT_EQ(tty.substr(tty.size() - 4), "\r\033[K") << tty;
}

// ---- help -----------------------------------------------------------------------------------

TEST_F(CliEstimate, help_of_a_model_lists_its_config_keys_with_types_and_defaults) {
  const auto r = run_drem({"estimate", "echo", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("columns"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("array of strings  required"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("transform.gain          number            1.0"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--skip-bad-rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--every"), std::string::npos) << r.out;
}

TEST_F(CliEstimate, help_works_on_every_command) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"estimate", "--help"}, {"simulate", "--help"}, {"list", "--help"}}) {
    const auto r = run_drem(args);
    EXPECT_EQ(r.exit_code, 0) << args[0];
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args[0] << ": " << r.out;
  }
}

TEST_F(CliEstimate, no_command_is_a_usage_error) {
  const auto r = run_drem({});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace

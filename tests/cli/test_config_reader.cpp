// Unit tests of the config reader and --set parsing (src/cli/config.hpp).
#include <gtest/gtest.h>

#include <drem/common.hpp>

#include "config.hpp"
#include "run_drem.hpp"

namespace {

using dremcli::apply_set;
using dremcli::ConfigError;
using dremcli::ConfigReader;
using dremcli::UsageError;

toml::table parse(std::string_view text) {
  return toml::parse(text);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CliConfigReader, typed_getters_return_values_defaults_and_accept_integers_as_numbers) {
  ConfigReader c(
      parse("n = 2\nx = 2.5\nflag = true\nname = \"y\"\nv = [1, 2.5]\niv = [1, 2]\nsv = [\"a\"]\n"
            "[stage1]\ngamma = 1000\n"));
  EXPECT_EQ(c.require<double>("n"), 2.0);
  EXPECT_EQ(c.get("x", 0.0), 2.5);
  EXPECT_EQ(c.get("flag", false), true);
  EXPECT_EQ(c.get("name", "z"), "y");
  EXPECT_EQ(c.require<std::vector<double>>("v"), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(c.require<std::vector<std::int64_t>>("iv"), (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(c.require<std::vector<std::string>>("sv"), (std::vector<std::string>{"a"}));
  EXPECT_EQ(c.require<int>("stage1.gamma"), 1000);
  EXPECT_EQ(c.get("stage1.mu", 7.0), 7.0);
  EXPECT_FALSE(c.find<double>("stage2.mu").has_value());
  EXPECT_TRUE(c.unread_keys().empty());
  EXPECT_NO_THROW(c.finish());
}

TEST(CliConfigReader, wrong_types_name_the_key_what_was_expected_and_what_was_found) {
  ConfigReader c(parse("s = \"abc\"\nx = 1.5\ni = 3\nb = 1\na = [1, \"two\"]\nbig = 3000000000\n"));
  EXPECT_EQ(error_of([&] { c.find<double>("s"); }),
            "config key 's': expected a number, got string");
  EXPECT_EQ(error_of([&] { c.find<std::int64_t>("x"); }),
            "config key 'x': expected an integer, got float");
  EXPECT_EQ(error_of([&] { c.find<bool>("b"); }),
            "config key 'b': expected a boolean (true or false), got integer");
  EXPECT_EQ(error_of([&] { c.find<std::string>("i"); }),
            "config key 'i': expected a string, got integer");
  EXPECT_EQ(error_of([&] { c.find<std::vector<double>>("a"); }),
            "config key 'a': expected an array of numbers, got an array with a string at index 1");
  EXPECT_EQ(error_of([&] { c.find<std::vector<double>>("x"); }),
            "config key 'x': expected an array of numbers, got float");
  EXPECT_EQ(error_of([&] { c.find<int>("big"); }), "config key 'big': 3000000000 is out of range");
  EXPECT_EQ(error_of([&] { c.require<double>("absent.key"); }),
            "missing required config key 'absent.key'");
}

TEST(CliConfigReader, config_errors_carry_the_key) {
  ConfigReader c(parse("[signal]\nn = \"x\"\n"));
  try {
    c.find<double>("signal.n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "signal.n");
  }
}

TEST(CliConfigReader, unread_keys_are_found_in_nested_tables_arrays_of_tables_and_empty_tables) {
  ConfigReader c(
      parse("top = 1\n[a]\nx = 1\ny = 2\n[a.b]\nz = 3\n[empty]\n"
            "[[parameter]]\nname = \"a\"\ndegree = 1\n[[parameter]]\nname = \"b\"\ndegre = 0\n"));
  c.find<double>("top");
  c.find<double>("a.x");
  ASSERT_EQ(c.array_size("parameter"), 2u);
  for (int i = 0; i < 2; ++i) {
    c.find<std::string>("parameter." + std::to_string(i) + ".name");
    c.find<std::int64_t>("parameter." + std::to_string(i) + ".degree");
  }
  EXPECT_EQ(c.unread_keys(),
            (std::vector<std::string>{"a.b.z", "a.y", "empty", "parameter.1.degre"}));
  EXPECT_EQ(error_of([&] { c.finish(); }),
            "unknown key 'a.b.z'\ndrem: unknown key 'a.y'\ndrem: unknown key 'empty'\n"
            "drem: unknown key 'parameter.1.degre' (did you mean 'parameter.1.degree'?)");
}

TEST(CliConfigReader, an_empty_table_whose_keys_were_asked_for_is_known) {
  ConfigReader c(parse("[estimator]\n"));
  c.get("estimator.gamma", 1.0);
  EXPECT_TRUE(c.unread_keys().empty());
}

TEST(CliConfigReader, mark_read_accepts_a_whole_subtree) {
  ConfigReader c(parse("[raw]\na = 1\n[raw.deep]\nb = [1, 2]\n[other]\nc = 1\n"));
  c.mark_read("raw");
  EXPECT_EQ(c.unread_keys(), (std::vector<std::string>{"other.c"}));
}

TEST(CliConfigReader, hints_come_from_documented_keys_too) {
  ConfigReader c(parse("[stage1]\ngama = 5\n"));
  const dremcli::ConfigKey keys[] = {{"stage1.gamma", "number", "1000", "gain"}};
  c.add_hints(keys);
  EXPECT_EQ(error_of([&] { c.finish(); }),
            "unknown key 'stage1.gama' (did you mean 'stage1.gamma'?)");
}

TEST(CliConfigReader, no_hint_when_nothing_is_close) {
  ConfigReader c(parse("zzzzzz = 5\n"));
  c.get("gamma", 1.0);
  EXPECT_EQ(error_of([&] { c.finish(); }), "unknown key 'zzzzzz'");
}

TEST(CliConfigReader, fail_names_the_key_and_the_file_line_of_its_value) {
  dremtest::TempDir d;
  const std::string path = d.write("c.toml", "# comment\n[signal]\nn = 0.5\n");
  ConfigReader c(dremcli::load_config_file(path));
  EXPECT_EQ(error_of([&] { c.fail("signal.n", "must be greater than 1, got 0.5"); }),
            "config key 'signal.n': must be greater than 1, got 0.5 (" + path + ":3)");
}

TEST(CliConfigReader, check_turns_a_library_validate_result_into_one_error_naming_each_key) {
  dremtest::TempDir d;
  const std::string path = d.write("c.toml", "[motor]\npole_pairs = 0\n");
  ConfigReader c(dremcli::load_config_file(path));
  dremlib::Problems none;
  EXPECT_NO_THROW(c.check(none));
  dremlib::Problems p;
  p.add("motor.pole_pairs", "must be a positive integer");
  p.add("stage1.mu", "must be positive");
  try {
    c.check(p);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "motor.pole_pairs");
    EXPECT_EQ(std::string(e.what()), "config key 'motor.pole_pairs': must be a positive integer (" +
                                         path +
                                         ":2)\ndrem: config key 'stage1.mu': must be positive");
  }
}

TEST(CliConfigReader, type_of_and_has_do_not_mark_keys_read) {
  ConfigReader c(parse("gamma = [1, 2, 3]\n"));
  EXPECT_TRUE(c.has("gamma"));
  EXPECT_EQ(c.type_of("gamma"), "array");
  EXPECT_EQ(c.type_of("nope"), "");
  EXPECT_EQ(c.unread_keys(), (std::vector<std::string>{"gamma"}));
}

TEST(CliLoadConfigFile, a_syntax_error_gives_file_line_and_column) {
  dremtest::TempDir d;
  const std::string path = d.write("c.toml", "a = 1\nb = = 2\n");
  const std::string e = error_of([&] { dremcli::load_config_file(path); });
  EXPECT_EQ(e.rfind(path + ":2:", 0), 0u) << e;
}

// ---- --set ----------------------------------------------------------------------------------

TEST(CliApplySet, values_are_read_as_toml_and_a_bare_word_as_a_string) {
  toml::table t;
  apply_set(t, "i=4");
  apply_set(t, "f=2.5");
  apply_set(t, "neg=-1e-3");
  apply_set(t, "b=true");
  apply_set(t, "arr=[1, 2, 3]");
  apply_set(t, "strs=[\"a\", \"b\"]");
  apply_set(t, "q=\"quoted string\"");
  apply_set(t, "word=y");
  apply_set(t, "expr=y*abs(y)");
  apply_set(t, "spaced = two words ");
  apply_set(t, "empty=");
  apply_set(t, "inl={ a = 1 }");
  ConfigReader c(t);
  EXPECT_EQ(c.require<std::int64_t>("i"), 4);
  EXPECT_EQ(c.require<double>("f"), 2.5);
  EXPECT_EQ(c.require<double>("neg"), -1e-3);
  EXPECT_EQ(c.require<bool>("b"), true);
  EXPECT_EQ(c.require<std::vector<double>>("arr"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.require<std::vector<std::string>>("strs"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.require<std::string>("q"), "quoted string");
  EXPECT_EQ(c.require<std::string>("word"), "y");
  EXPECT_EQ(c.require<std::string>("expr"), "y*abs(y)");
  EXPECT_EQ(c.require<std::string>("spaced"), "two words");
  EXPECT_EQ(c.require<std::string>("empty"), "");
  EXPECT_EQ(c.require<std::int64_t>("inl.a"), 1);
}

TEST(CliApplySet, dotted_keys_create_tables_and_replace_values) {
  toml::table t = parse("[stage1]\ngamma = 1\nmu = 2\n");
  apply_set(t, "stage1.gamma=5");
  apply_set(t, "stage2.rho.x=0.5");
  ConfigReader c(t);
  EXPECT_EQ(c.require<double>("stage1.gamma"), 5);
  EXPECT_EQ(c.require<double>("stage1.mu"), 2);
  EXPECT_EQ(c.require<double>("stage2.rho.x"), 0.5);
}

TEST(CliApplySet, a_numeric_part_indexes_an_array_of_tables) {
  toml::table t = parse("[[parameter]]\nname = \"a\"\n[[parameter]]\nname = \"b\"\n");
  apply_set(t, "parameter.1.degree=2");
  apply_set(t, "parameter.0.name=c");
  ConfigReader c(t);
  EXPECT_EQ(c.require<std::int64_t>("parameter.1.degree"), 2);
  EXPECT_EQ(c.require<std::string>("parameter.0.name"), "c");
  EXPECT_EQ(c.require<std::string>("parameter.1.name"), "b");
}

TEST(CliApplySet, malformed_assignments_are_usage_errors) {
  toml::table t = parse("n = 1\narr = [1]\n");
  EXPECT_EQ(error_of([&] { apply_set(t, "novalue"); }), "--set 'novalue': expected key=value");
  EXPECT_EQ(error_of([&] { apply_set(t, "=1"); }),
            "--set '=1': '' is not a key (letters, digits, '_' and '-', parts joined by '.')");
  EXPECT_EQ(error_of([&] { apply_set(t, "a..b=1"); }),
            "--set 'a..b=1': 'a..b' is not a key (letters, digits, '_' and '-', parts joined by "
            "'.')");
  EXPECT_EQ(error_of([&] { apply_set(t, "n.x=1"); }),
            "--set 'n.x=1': 'n' is an integer, not a table");
  EXPECT_EQ(
      error_of([&] { apply_set(t, "arr.3=1"); }),
      "--set 'arr.3=1': 'arr.3' is not an element of the array (1 elements, numbered from 0)");
  EXPECT_EQ(
      error_of([&] { apply_set(t, "x=[1,"); }).rfind("--set 'x=[1,': not a valid TOML value", 0),
      0u);
  EXPECT_THROW(apply_set(t, "x=\"open"), UsageError);
}

}  // namespace

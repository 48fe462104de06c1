// End to end: `drem estimate timevarying` on CSV files of simulated plants (the CLI's numbers are
// the library's, bit for bit), its config errors (exit 2, naming the key, before any data is
// read), and `drem simulate nomoto`.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cases.hpp"
#include "run_drem.hpp"

namespace {

namespace tv = dremlib::timevarying;
using dremtest::read_file;
using dremtest::run_drem;
using dremtest::TempDir;

std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, r.ptr);
}

/// t, y, u and the truth of a simulated case, as CSV.
std::string csv_of(const std::vector<dremlib::sim::NomotoSample>& data) {
  std::string s = "t,y,u,a_true,b_true\n";
  for (const auto& x : data) {
    s += number(x.t) + "," + number(x.y_measured) + "," + number(x.u) + "," + number(x.a[0]) + "," +
         number(x.b[0]) + "\n";
  }
  return s;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (first) {
      t.header = fields;
      first = false;
      continue;
    }
    std::vector<double> row;
    for (const auto& f : fields) {
      double v = 0;
      std::from_chars(f.data(), f.data() + f.size(), v);
      row.push_back(v);
    }
    t.rows.push_back(row);
  }
  return t;
}

const char* paper_config = R"toml([model]
output = "y"
[[parameter]]
name = "a"
regressor = "y*abs(y)"
generator = "polynomial"
degree = 1
[[parameter]]
name = "b"
regressor = "u"
generator = "polynomial"
degree = 1
[estimator]
preset = "paper"
)toml";

class CliTimeVarying : public ::testing::Test {
 protected:
  TempDir dir;
};

TEST_F(CliTimeVarying, estimates_are_the_librarys_bit_for_bit_in_the_documented_columns) {
  const auto c = dremlib::test::nomoto(1000.0);
  const auto data = dremlib::test::simulate(c);
  const std::string in = dir.write("nomoto.csv", csv_of(data));
  const std::string cfg = dir.write("paper.toml", paper_config);
  const std::string out = (dir / "est.csv").string();
  const auto r =
      run_drem({"estimate", "timevarying", "--config", cfg, "--input", in, "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(read_file(out));
  const std::vector<std::string> header{"t",       "a",     "a_d1",      "b",       "b_d1",
                                        "w",       "delta", "converged", "refined", "a_sd",
                                        "a_d1_sd", "b_sd",  "b_d1_sd",   "noise_sd"};
  EXPECT_EQ(t.header, header);
  ASSERT_EQ(t.rows.size(), data.size());
  tv::Estimator<double> est(c.model);  // Config::paper(): the same settings
  double worst = 0.0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    const auto& e = est.update({s.t, s.y_measured, {s.y_measured * std::abs(s.y_measured), s.u}});
    const auto& row = t.rows[k];
    ASSERT_EQ(row[1], e.value(0)) << k;
    ASSERT_EQ(row[2], e.value(0, 1)) << k;
    ASSERT_EQ(row[3], e.value(1)) << k;
    ASSERT_EQ(row[4], e.value(1, 1)) << k;
    ASSERT_EQ(row[5], e.w) << k;
    ASSERT_EQ(row[6], e.delta) << k;
    ASSERT_EQ(row[7], e.converged ? 1.0 : 0.0) << k;
    ASSERT_EQ(row[8], 0.0) << k;  // the paper's settings do not refine
    for (int i = 9; i < 13; ++i) ASSERT_TRUE(std::isnan(row[static_cast<std::size_t>(i)])) << k;
    if (s.t >= 3) worst = std::max({worst, std::abs(row[1] - s.a[0]), std::abs(row[3] - s.b[0])});
  }
  EXPECT_LT(worst, 3e-6);  // the library's 2.5e-6 (test_estimator.cpp)
}

TEST_F(CliTimeVarying, every_estimator_key_left_out_converges_on_a_case_the_paper_lacks) {
  const auto c = dremlib::test::quadratic_a_linear_b();
  const auto data = dremlib::test::simulate(c);
  const std::string in = dir.write("quad.csv", csv_of(data));
  const std::string cfg = dir.write("quad.toml", R"toml([[parameter]]
name = "a"
regressor = "y * abs(y)"
degree = 2
[[parameter]]
name = "b"
regressor = "u"
degree = 1
)toml");
  const auto r = run_drem({"estimate", "timevarying", "--config", cfg, "--input", in});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  const std::vector<std::string> header{
      "t",         "a",       "a_d1", "a_d2",    "b",       "b_d1", "w",       "delta",
      "converged", "refined", "a_sd", "a_d1_sd", "a_d2_sd", "b_sd", "b_d1_sd", "noise_sd"};
  EXPECT_EQ(t.header, header);
  double worst = 0.0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    if (data[k].t < 5.0) continue;
    worst = std::max({worst, std::abs(t.rows[k][t.col("a")] - data[k].a[0]),
                      std::abs(t.rows[k][t.col("b")] - data[k].b[0])});
    EXPECT_EQ(t.rows[k][t.col("converged")], 1.0);
  }
  EXPECT_LT(worst, 1e-5);  // target 1e-3; the library's 6.4e-6
}

TEST_F(CliTimeVarying, held_columns_take_their_regressor_with_zero_order_hold) {
  auto c = dremlib::test::nomoto(100.0);
  c.model.estimator = tv::Settings<double>{};
  c.run.plant.u = dremlib::sim::Trajectory([](double t, int) { return 10.0 + 5.0 * std::sin(t); });
  c.run.plant.u_held = true;
  const auto data = dremlib::test::simulate(c);
  const std::string in = dir.write("held.csv", csv_of(data));
  std::string text = paper_config;
  text = text.substr(0, text.find("[estimator]"));
  text.insert(text.find("[[parameter]]"), "held = [\"u\"]\n");
  const std::string cfg = dir.write("held.toml", text);
  const auto r = run_drem({"estimate", "timevarying", "--config", cfg, "--input", in});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  c.model.parameter[1].hold = dremlib::Hold::zero_order;
  tv::Estimator<double> est(c.model);
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto& s = data[k];
    const auto& e = est.update({s.t, s.y_measured, {s.y_measured * std::abs(s.y_measured), s.u}});
    ASSERT_EQ(t.rows[k][t.col("b")], e.value(1)) << k;
  }
}

TEST_F(CliTimeVarying, bad_config_is_an_error_naming_the_key_before_any_data_is_read) {
  const std::string in =
      dir.write("nomoto.csv", csv_of(dremlib::test::simulate(dremlib::test::nomoto(100.0))));
  const std::string cfg = dir.write("paper.toml", paper_config);
  struct Bad {
    std::string set, key, words;
  };
  const Bad bad[] = {
      {"parameter.0.regressor=\"2*3\"", "parameter.0.regressor", "names no input column"},
      {"parameter.0.regressor=\"y*(\"", "parameter.0.regressor", "cannot parse"},
      {"parameter.1.generator=\"sinusoid\"", "parameter.1.omega", "frequency"},
      {"parameter.1.degree=-1", "parameter.1.degree", "0 or more"},
      {"estimator.lambdas=[1, 2, 3]", "estimator.lambdas", "fewer filter constants than unknowns"},
      {"estimator.lambdas=[1, 2, 2, 4]", "estimator.lambdas", "distinct"},
      {"estimator.gamma=0", "estimator.gamma", "> 0"},
      {"estimator.extension=\"magic\"", "estimator.extension", "kreisselmeier"},
      {"parameter.1.generator=\"sine\"", "parameter.1.generator", "polynomial"},
  };
  for (const auto& b : bad) {
    const std::string out = (dir / "never.csv").string();
    const auto r = run_drem({"estimate", "timevarying", "--config", cfg, "--input", in, "--output",
                             out, "--set", b.set});
    EXPECT_EQ(r.exit_code, 2) << b.set << ": " << r.err;
    EXPECT_NE(r.err.find("config key '" + b.key + "'"), std::string::npos)
        << b.set << ": " << r.err;
    EXPECT_NE(r.err.find(b.words), std::string::npos) << b.set << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << b.set;
  }
  // A key the generator does not use is an unknown key (here degree, for an exponential).
  const auto stray =
      run_drem({"estimate", "timevarying", "--config", cfg, "--input", in, "--set",
                "parameter.1.generator=\"exponential\"", "--set", "parameter.1.rate=-1"});
  EXPECT_EQ(stray.exit_code, 2);
  EXPECT_NE(stray.err.find("unknown key 'parameter.1.degree'"), std::string::npos) << stray.err;
  // A column the data lacks is found when the header is read, before any row (exit 3).
  const auto missing = run_drem({"estimate", "timevarying", "--config", cfg, "--input", in, "--set",
                                 "parameter.0.regressor=\"v*abs(y)\""});
  EXPECT_EQ(missing.exit_code, 3) << missing.err;
  EXPECT_NE(missing.err.find("missing column 'v'"), std::string::npos) << missing.err;
}

TEST_F(CliTimeVarying, the_deprecated_key_estimator_theta0_is_read_as_estimator_prior) {
  const std::string in =
      dir.write("nomoto.csv", csv_of(dremlib::test::simulate(dremlib::test::nomoto(100.0))));
  const std::string cfg = dir.write("paper.toml", paper_config);
  const auto run = [&](const std::string& set) {
    return run_drem({"estimate", "timevarying", "--config", cfg, "--input", in, "--set", set});
  };
  const auto by_new = run("estimator.prior=[0.1, 0.2, 0.3, 0.4]");
  const auto by_old = run("estimator.theta0=[0.1, 0.2, 0.3, 0.4]");
  const auto zeros = run("estimator.prior=[0, 0, 0, 0]");
  ASSERT_EQ(by_new.exit_code, 0) << by_new.err;
  ASSERT_EQ(by_old.exit_code, 0) << by_old.err;
  EXPECT_EQ(by_old.out, by_new.out);
  EXPECT_NE(by_old.out, zeros.out);  // the prior was applied
  EXPECT_EQ(by_new.err.find("deprecated"), std::string::npos) << by_new.err;
  EXPECT_NE(by_old.err.find("drem: warning: config key 'estimator.theta0' is deprecated: it is "
                            "now 'estimator.prior'"),
            std::string::npos)
      << by_old.err;
  // validate()'s problem with it is reported under the new name.
  const auto bad = run("estimator.theta0=[1, 2]");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("config key 'estimator.prior': needs one value per generator state"),
            std::string::npos)
      << bad.err;
}

TEST_F(CliTimeVarying, simulate_nomoto_reproduces_the_papers_example) {
  const std::string out = (dir / "run").string();
  const auto r = run_drem({"simulate", "nomoto", "-o", out},
                          {.env = {{"DREM_PYTHON", "/nonexistent/python3"}}});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(read_file(dir / "run" / "estimates.csv"));
  ASSERT_EQ(t.rows.size(), 10001u);
  double worst = 0.0;
  for (const auto& row : t.rows) {
    if (row[0] < 3.0) continue;
    worst = std::max({worst, std::abs(row[t.col("a")] - row[t.col("a_true")]),
                      std::abs(row[t.col("b")] - row[t.col("b_true")])});
  }
  EXPECT_LT(worst, 3e-6);  // [Ref-Dang2021] 2.5e-6; target: at most 1e-5
  const std::string json = read_file(dir / "run" / "summary.json");
  for (const char* p : {"\"a\"", "\"a_d1\"", "\"b\"", "\"b_d1\""}) {
    EXPECT_NE(json.find(p), std::string::npos) << json;
  }
  const std::string figures = read_file(dir / "run" / "figures.json");
  for (const char* f : {"nomoto_fig1_derivatives.png", "nomoto_fig2_a.png", "nomoto_fig3_b.png"}) {
    EXPECT_NE(figures.find(f), std::string::npos) << figures.substr(0, 200);
  }
}

}  // namespace

// Hidden scenario `selftest`: no plant, estimates with a known time course, to test the simulate
// framework (estimates.csv, summary.json, settled_at, figures). Parameter p = 2 is estimated by
// p_hat = 2 (1 - exp(-t / tau)), whose relative error exp(-t / tau) falls below 1 % at
// t = tau ln 100; q = -1 is estimated by q_hat = -1.5 throughout and never settles.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "key_table.hpp"
#include "scenario.hpp"
#include "text.hpp"

namespace dremcli {

namespace {

struct SelfTestRun {
  double duration = 1.0;
  double rate = 1000.0;
  double tau = 0.1;
  double fail_at = std::numeric_limits<double>::infinity();
};

// The keys, one table (key_table.hpp): the defaults are SelfTestRun{}'s.
const KeyTable<SelfTestRun>& selftest_table() {
  namespace io = key_io;
  using R = SelfTestRun;
  KeyIo<R> fail_at = io::value<R, double>([](R& r) -> double& { return r.fail_at; });
  fail_at.show = [](const R& r) {
    return std::isinf(r.fail_at) ? std::string("none") : io::show_number(r.fail_at);
  };
  static const KeyTable<R> t(
      {
          {"duration", "number", "simulated time [s]", "", "",
           io::value<R, double>([](R& r) -> double& { return r.duration; })},
          {"rate", "number", "samples per second", "", "",
           io::value<R, double>([](R& r) -> double& { return r.rate; })},
          {"tau", "number", "time constant of p_hat [s]", "", "",
           io::value<R, double>([](R& r) -> double& { return r.tau; })},
          {"fail_at", "number", "throw at this time (tests the failure path)", "", "", fail_at},
      },
      R{});
  return t;
}

class SelfTest final : public Simulation {
 public:
  SelfTest(double duration, double rate, double tau, double fail_at)
      : duration_(duration), rate_(rate), tau_(tau), fail_at_(fail_at) {}

  std::vector<std::string> columns() const override { return {"p", "p_hat", "q", "q_hat", "u"}; }

  std::vector<ParameterSpec> parameters() const override {
    return {{.name = "p", .true_column = "p", .estimate_column = "p_hat"},
            {.name = "q", .true_column = "q", .estimate_column = "q_hat"}};
  }

  std::vector<Figure> figures() const override {
    return {
        {.file = "selftest_estimates.png",
         .title = "Estimates against truth",
         .panels = {{.ylabel = "p [-]",
                     .series = {{.column = "p", .label = "p", .style = "truth"},
                                {.column = "p_hat", .label = "p estimate"}}},
                    {.ylabel = "q [-]",
                     .series = {{.column = "q", .label = "q", .style = "truth"},
                                {.column = "q_hat", .label = "q estimate"}}}}},
        {.file = "selftest_errors.png",
         .title = "Relative errors",
         .panels = {{.ylabel = "relative error [-]",
                     .log_y = true,
                     .series = {{.column = "p_hat",
                                 .label = "|p_hat - p| / |p|",
                                 .style = "error",
                                 .minus = "p",
                                 .relative = true},
                                {.column = "q_hat",
                                 .label = "|q_hat - q| / |q|",
                                 .style = "error",
                                 .minus = "q",
                                 .relative = true}}}}},
    };
  }

  void run(RowSink& sink) override {
    const auto n = static_cast<long>(std::llround(duration_ * rate_));
    double row[5];
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / rate_;
      if (t >= fail_at_) throw std::runtime_error("asked to fail at t = " + format_number(t));
      row[0] = 2.0;
      row[1] = 2.0 * (1.0 - std::exp(-t / tau_));
      row[2] = -1.0;
      row[3] = -1.5;
      row[4] = std::sin(2 * 3.141592653589793 * t);
      sink.row(t, row);
    }
  }

 private:
  double duration_, rate_, tau_, fail_at_;
};

std::unique_ptr<Simulation> make_selftest(ConfigReader& config) {
  SelfTestRun r;
  selftest_table().read(config, "", r);
  const double duration = r.duration, rate = r.rate, tau = r.tau, fail_at = r.fail_at;
  if (!(duration > 0)) config.fail("duration", "must be positive, got " + format_number(duration));
  if (!(rate > 0)) config.fail("rate", "must be positive, got " + format_number(rate));
  if (!(tau > 0)) config.fail("tau", "must be positive, got " + format_number(tau));
  return std::make_unique<SelfTest>(duration, rate, tau, fail_at);
}

}  // namespace

const ScenarioAdapter& selftest_scenario() {
  static const ScenarioAdapter adapter{
      .name = "selftest",
      .summary = "estimates with a known course, for testing the simulate framework",
      .keys = selftest_table().docs(),
      .make = make_selftest,
      .hidden = true,
  };
  return adapter;
}

}  // namespace dremcli

// The figures of docs/chirp.md: every table there is printed by this program.
//   drem_chirp_figures [paper|noninteger|quadrature|coordinates|float|noise|long|all]
// (`all` leaves out `long`, which takes a few seconds.)
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "chirp_cases.hpp"

namespace {

using chirp_test::Record;
using dremlib::chirp::Clock;
using dremlib::chirp::Config;
using dremlib::chirp::Estimator;

template <typename Est>
void time_table(Est& est, const Record& r, const std::vector<double>& times) {
  std::printf(
      "| t [s] | omega h | A | omega0 | phi [rad] | Delta | w |\n|---|---|---|---|---|---|---|\n");
  std::size_t next = 0;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if (next < times.size() && t >= times[next] - 1e-9) {
      const auto err = chirp_test::errors(e, r.signal);
      std::printf("| %g | %.3f | %.1e | %.1e | %.1e | %.2e | %.1e |\n", times[next],
                  r.signal.frequency(t) / r.rate, err.A, err.omega0, err.phi, double(e.delta),
                  double(e.w));
      ++next;
    }
  });
}

template <typename Est>
void max_row(const char* label, Est& est, const Record& r, double from, double to) {
  double settled = -1;
  chirp_test::MaxErrors m;
  chirp_test::run(est, r, [&](double t, const auto& e) {
    if (settled < 0 && e.settled) settled = t;
    if (t >= from && t <= to) m.take(chirp_test::errors(e, r.signal));
  });
  std::printf("| %s | %.1e | %.1e | %.1e | %.3f |\n", label, m.A, m.omega0, m.phi, settled);
}

void header(const char* what, double from, double to) {
  std::printf("| %s | max A over [%g, %g] | omega0 | phi [rad] | settled at [s] |\n", what, from,
              to);
  std::printf("|---|---|---|---|---|\n");
}

void paper() {
  std::printf("\n## paper example (n = 3, A = 1.5, w0 = 2.1, phi = 0, 10 kHz), defaults\n\n");
  const Record r = chirp_test::paper_example();
  Estimator<double> est(chirp_test::config_for<double>(r));
  time_table(est, r, {1.5, 2, 3, 3.5, 3.75, 4, 5, 6, 7, 8});
}

void noninteger() {
  std::printf("\n## non-integer n (n = 2.5, A = 1.5, phi = 1, 2 kHz), defaults apart from n\n\n");
  Record r = chirp_test::non_integer_case();
  Estimator<double> est(chirp_test::config_for<double>(r));
  time_table(est, r, {3, 3.5, 4, 6, 8, 10, 12});
  std::printf("\n");
  header("w0", 4, 12);
  for (double w : {1.0, 1.2, 1.5, 2.1, 3.0}) {
    r.signal.omega0 = w;
    Estimator<double> e(chirp_test::config_for<double>(r));
    max_row(std::to_string(w).substr(0, 3).c_str(), e, r, 4, 12);
  }
}

void quadrature() {
  std::printf(
      "\n## quadrature: nodes, paper's coordinates, no re-anchoring (n = 2.5, w0 = 1.2, "
      "2 kHz)\n\n");
  const Record r = chirp_test::non_integer_case();
  std::printf(
      "| nodes | A at 4 s | A at 8 s | A at 11 s | omega0 at 11 s |\n|---|---|---|---|---|\n");
  for (int nodes : {2, 4, 6, 8}) {
    Config<double> c = chirp_test::config_for<double>(r);
    c.nodes = nodes;
    c.decorrelate = false;
    c.reanchor = 0;
    Estimator<double> est(c);
    double a4 = 0, a8 = 0, a11 = 0, w11 = 0;
    chirp_test::run(est, r, [&](double t, const auto& e) {
      const auto err = chirp_test::errors(e, r.signal);
      if (std::abs(t - 4) < 1e-9) a4 = err.A;
      if (std::abs(t - 8) < 1e-9) a8 = err.A;
      if (std::abs(t - 11) < 1e-9) {
        a11 = err.A;
        w11 = err.omega0;
      }
    });
    std::printf("| %d | %.1e | %.1e | %.1e | %.1e |\n", nodes, a4, a8, a11, w11);
  }
  std::printf(
      "\n| nodes | A at 11 s | omega0 at 11 s | (defaults otherwise) |\n|---|---|---|---|\n");
  for (int nodes : {2, 4, 6, 8}) {
    Config<double> c = chirp_test::config_for<double>(r);
    c.nodes = nodes;
    Estimator<double> est(c);
    double a11 = 0, w11 = 0;
    chirp_test::run(est, r, [&](double t, const auto& e) {
      if (std::abs(t - 11) < 1e-9) {
        const auto err = chirp_test::errors(e, r.signal);
        a11 = err.A;
        w11 = err.omega0;
      }
    });
    std::printf("| %d | %.1e | %.1e | |\n", nodes, a11, w11);
  }
}

void coordinates() {
  std::printf("\n## coordinates: decorrelation and re-anchoring (paper example, to 8 s)\n\n");
  const Record r = chirp_test::paper_example();
  header("settings", 4, 8);
  for (int variant = 0; variant < 4; ++variant) {
    Config<double> c = chirp_test::config_for<double>(r);
    c.decorrelate = variant & 1;
    c.reanchor = (variant & 2) ? 5.0 : 0.0;
    Estimator<double> est(c);
    const std::string label = std::string("decorrelate ") + (c.decorrelate ? "on" : "off") +
                              ", reanchor " + (c.reanchor > 0 ? "5 s" : "never");
    max_row(label.c_str(), est, r, 4, 8);
  }
}

void float_figures() {
  std::printf("\n## float (paper example, 10 kHz)\n\n");
  const Record r = chirp_test::paper_example();
  header("arithmetic, time stamps", 4, 8);
  {
    Estimator<double> est(chirp_test::config_for<double>(r));
    max_row("double, double", est, r, 4, 8);
  }
  {
    Estimator<float, double> est(chirp_test::config_for<float>(r));
    max_row("float, double", est, r, 4, 8);
  }
  {
    Config<float> c = chirp_test::config_for<float>(r);
    c.decorrelate = false;
    Estimator<float, double> est(c);
    max_row("float, double, decorrelate off", est, r, 4, 8);
  }
  {
    Estimator<float, float> est(chirp_test::config_for<float>(r));
    max_row("float, float", est, r, 4, 8);
    Estimator<float, float> est2(chirp_test::config_for<float>(r));
    max_row("float, float (over [4, 4.5] only)", est2, r, 4, 4.5);
  }
  std::printf(
      "\nfloat, double time stamps, the paper's signal to t = 20 s, by re-anchoring "
      "period:\n\n");
  header("reanchor", 4, 20);
  for (double re : {5.0, 1.0, 0.25}) {
    Record longer = r;
    longer.t_end = 20;
    Config<float> c = chirp_test::config_for<float>(longer);
    c.reanchor = float(re);
    Estimator<float, double> e(c);
    max_row((std::to_string(re).substr(0, 4) + " s").c_str(), e, longer, 4, 20);
  }
  std::printf("\nfloat, double time stamps, by time (the paper's signal continued to 20 s):\n\n");
  Record longer = r;
  longer.t_end = 20;
  Estimator<float, double> est(chirp_test::config_for<float>(longer));
  time_table(est, longer, {4, 5, 6, 7, 8, 9, 10, 12, 15, 20});
  std::printf("\nthe same with a = 2 (memory 0.5 s):\n\n");
  Config<float> short_memory = chirp_test::config_for<float>(longer);
  short_memory.a = 2;
  short_memory.gamma.setConstant(3.5e4f);
  Estimator<float, double> est_short(short_memory);
  time_table(est_short, longer, {4, 5, 6, 7, 8, 9, 10, 12, 15, 20});
  std::printf("\nfloat, float time stamps, by time:\n\n");
  Estimator<float, float> est2(chirp_test::config_for<float>(r));
  time_table(est2, r, {4, 5, 6, 7, 8});
}

void noise() {
  std::printf(
      "\n## white noise, sd 1 %% of A (paper example, 10 kHz), max error over [9.5, 10] s"
      " for seeds 1, 2, 3\n\n");
  struct Setting {
    const char* label;
    Clock clock;
    double a, gamma;
  };
  const Setting settings[] = {{"paper: clock t, a 0.5, gamma 3.5", Clock::t, 0.5, 3.5},
                              {"clock t, a 2, gamma 3.5e4", Clock::t, 2, 3.5e4},
                              {"clock t, a 20, gamma 3.5e10", Clock::t, 20, 3.5e10},
                              {"clock tau, a 0.1, gamma 0.1", Clock::tau, 0.1, 0.1},
                              {"clock tau, a 0.3, gamma 0.1", Clock::tau, 0.3, 0.1},
                              {"clock tau, a 0.3, gamma 1", Clock::tau, 0.3, 1},
                              {"clock tau, a 0.3, gamma 0.03", Clock::tau, 0.3, 0.03}};
  std::printf("| setting | A | omega0 |\n|---|---|---|\n");
  for (const auto& s : settings) {
    std::string a_col, w_col;
    for (int seed = 1; seed <= 3; ++seed) {
      Record r = chirp_test::paper_example();
      r.noise = 0.01;
      r.t_end = 10;
      r.seed = seed;
      Config<double> c = chirp_test::config_for<double>(r);
      c.clock = s.clock;
      c.a = s.a;
      c.gamma.setConstant(s.gamma);
      Estimator<double> est(c);
      const auto m = chirp_test::max_errors(est, r, 9.5, 10);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%.1e", seed > 1 ? ", " : "", m.A);
      a_col += buf;
      std::snprintf(buf, sizeof buf, "%s%.1e", seed > 1 ? ", " : "", m.omega0);
      w_col += buf;
    }
    std::printf("| %s | %s | %s |\n", s.label, a_col.c_str(), w_col.c_str());
  }
  std::printf("\npaper settings with noise, by time (seed 1):\n\n");
  Record r = chirp_test::paper_example();
  r.noise = 0.01;
  r.t_end = 10;
  Estimator<double> est(chirp_test::config_for<double>(r));
  time_table(est, r, {3.5, 3.75, 4, 5, 6, 8, 10});
}

void long_record() {
  std::printf("\n## long record (n = 1.5, A = 1, w0 = 2.1, 1 kHz, t from 1 to 1e4 s)\n\n");
  const Record r = chirp_test::long_record();
  for (int variant = 0; variant < 2; ++variant) {
    Config<double> c = chirp_test::config_for<double>(r);
    if (variant == 1) {
      c.decorrelate = false;
      c.reanchor = 0;
    }
    std::printf(
        "%s:\n\n| t in | max A | omega0 | phi [rad] | omega h at the end |\n"
        "|---|---|---|---|---|\n",
        variant == 0 ? "defaults" : "paper's coordinates (decorrelate off, no re-anchoring)");
    Estimator<double> est(c);
    const double edges[] = {10, 30, 100, 300, 1000, 3000, 10000.5};
    double mA = 0, mw = 0, mp = 0, lo = 8;
    int next = 0;
    chirp_test::run(est, r, [&](double t, const auto& e) {
      if (t < 8) return;  // settled at 7.8 s
      const auto err = chirp_test::parameter_errors(e, r.signal);
      mA = std::max(mA, err.A);
      mw = std::max(mw, err.omega0);
      mp = std::max(mp, err.phi);
      if (t >= edges[next] - 1e-9 || t >= r.t_end - 1e-9) {
        std::printf("| [%g, %g] | %.1e | %.1e | %.1e | %.3f |\n", lo,
                    std::min(edges[next], r.t_end), mA, mw, mp, r.signal.frequency(t) / r.rate);
        lo = edges[next];
        mA = mw = mp = 0;
        ++next;
      }
    });
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  const bool all = what == "all";
  if (all || what == "paper") paper();
  if (all || what == "noninteger") noninteger();
  if (all || what == "quadrature") quadrature();
  if (all || what == "coordinates") coordinates();
  if (all || what == "float") float_figures();
  if (all || what == "noise") noise();
  if (what == "long") long_record();
  return 0;
}

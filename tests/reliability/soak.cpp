// Soak: N updates of each model (timevarying, chirp, mechanical, pmsm) on exact, persistently
// exciting synthetic data in closed form, in double (release build).
//
// timevarying, mechanical and pmsm (Kreisselmeier forgetting 2/s) see inputs that repeat exactly
// every P samples (the signals are computed from the time within the period), so once converged
// each estimate is periodic too: drift is the largest relative difference between the estimate at
// update k and at the same phase of the reference period (the first whole period after N/2).
// chirp's signal does not repeat and its frequency grows without bound, and with it the
// sampled-data error (as omega(t) h): its drift is how much the largest relative error from the
// true A, omega0 after the reference window (N/20 samples from N/2) exceeds the largest error
// within it, and the pass mark is that error against --chirp-max-error (1e-4, the model's
// long-record bound) instead of --max-drift.
// Also reported: allocations in the loop (operator new is counted), growth of the resident set
// from two periods after the reference to the end [kB], and the time per update. Exit 1 when a
// model is not converged at the reference, a value is not finite, a pass mark is missed, or
// there is an allocation or any growth of the resident set.
//
//   soak [--updates N] [--max-drift D] [--chirp-max-error E] [--model NAME]
// (default N = 1e6; docs/reliability.md reports N = 1e8)
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "count_allocations.hpp"
#include "drem/models/chirp/estimator.hpp"
#include "drem/models/mechanical/mechanical.hpp"
#include "drem/models/pmsm/estimator.hpp"
#include "drem/models/timevarying/estimator.hpp"
#include "synthetic.hpp"

namespace {

// Resident set [kB] from /proc/self/statm, read without the heap.
long rss_kb() {
  char buf[128] = {};
  const int fd = ::open("/proc/self/statm", O_RDONLY);
  if (fd < 0) return -1;
  const ssize_t got = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  if (got <= 0) return -1;
  // The second field, parsed by hand: sscanf may take heap memory of its own.
  const char* p = buf;
  while (*p != '\0' && *p != ' ') ++p;
  long resident = 0;
  for (++p; *p >= '0' && *p <= '9'; ++p) resident = resident * 10 + (*p - '0');
  return resident * (::sysconf(_SC_PAGESIZE) / 1024);
}

struct Result {
  std::string name;
  std::vector<std::string> names;
  std::vector<double> reference, drift, error;  // error: largest relative error from the truth
  bool converged_at_reference = false;
  bool finite = true;
  long allocations = 0;
  long rss_growth_kb = 0;
  double seconds = 0;
};

// Runs n updates; step(k, v) performs update k and writes the estimate's parameters to v;
// converged() says whether the model reports convergence; truth holds the true parameters.
// period > 0: the inputs repeat every period samples; period = 0: compare with the truth.
template <typename Step, typename Converged>
Result soak(const std::string& name, std::vector<std::string> names, std::vector<double> truth,
            long n, long period, Step&& step, Converged&& converged) {
  Result r;
  r.name = name;
  r.names = std::move(names);
  const std::size_t p = r.names.size();
  r.reference.assign(p, 0.0);
  r.drift.assign(p, 0.0);
  r.error.assign(p, 0.0);
  const long window = period > 0 ? period : n / 20;
  const long k_ref = (n / 2 + window - 1) / window * window;
  std::vector<double> stored(static_cast<std::size_t>(window) * p);  // before the loop
  std::vector<double> ref_error(p, 0.0);
  std::array<double, 8> v{};
  const long a0 = dremlib::test::g_allocations.load();
  long rss0 = rss_kb();  // a first call pages in what reading the resident set needs
  rusage u0{};
  ::getrusage(RUSAGE_SELF, &u0);
  for (long k = 0; k < n; ++k) {
    step(k, v);
    if (k < k_ref) continue;
    if (k == k_ref) {
      r.converged_at_reference = converged();
      for (std::size_t i = 0; i < p; ++i) r.reference[i] = v[i];
    }
    if (k == k_ref + 2 * window) rss0 = rss_kb();  // code of the comparison paged in by then
    const long phase = k - k_ref;
    for (std::size_t i = 0; i < p; ++i) {
      if (!std::isfinite(v[i])) r.finite = false;
      const double err = std::abs(v[i] - truth[i]) / std::abs(truth[i]);
      if (phase < window) {
        ref_error[i] = std::max(ref_error[i], err);
        stored[static_cast<std::size_t>(phase) * p + i] = v[i];
        continue;
      }
      r.error[i] = std::max(r.error[i], err);
      double d;
      if (period > 0) {
        const double s = stored[static_cast<std::size_t>(phase % window) * p + i];
        d = std::abs(v[i] - s) / std::abs(s);
      } else {
        d = std::max(0.0, err - ref_error[i]);
      }
      r.drift[i] = std::isnan(d) ? INFINITY : std::max(d, r.drift[i]);
    }
  }
  rusage u1{};
  ::getrusage(RUSAGE_SELF, &u1);
  r.allocations = dremlib::test::g_allocations.load() - a0;
  r.rss_growth_kb = rss_kb() - rss0;
  for (std::size_t i = 0; i < p; ++i) r.error[i] = std::max(r.error[i], ref_error[i]);
  r.seconds = double(u1.ru_utime.tv_sec - u0.ru_utime.tv_sec) +
              1e-6 * double(u1.ru_utime.tv_usec - u0.ru_utime.tv_usec);
  return r;
}

using dremtest::kTwoPi;
using dremtest::Motion;
using dremtest::wrapped;
// Kreisselmeier forgetting [1/s], as a long-running deployment sets it: without forgetting the
// extension is the least-squares solution over all data so far, which keeps moving (towards its
// limit) and is never periodic; with it, the estimate's steady state repeats with the data.
constexpr double kForgetting = 2.0;

// timevarying: y' = a u1 + b u2 with constant a, b; u1 = sin(w1 t) + 3/8, u2 = cos(w2 t) + 1/2
// (a 3/8 + b / 2 = 0, so y = y0 + a (1 - cos w1 t) / w1 + b sin(w2 t) / w2 repeats), period
// 10 s at 1 kHz.
Result timevarying(long n) {
  namespace tv = dremlib::timevarying;
  tv::Config<double> cfg;
  cfg.add(tv::Parameter<double>::polynomial(0)).add(tv::Parameter<double>::polynomial(0));
  cfg.estimator.forgetting = kForgetting;
  static tv::Estimator<double> est(cfg);  // 116 kB: static, not on the stack
  const double a = -0.8, b = 0.6, h = 1e-3;
  const long period = 10000;
  const double w1 = 2 * kTwoPi / 10, w2 = kTwoPi / 10;
  bool converged = false;
  return soak(
      "timevarying", {"a", "b"}, {a, b}, n, period,
      [&](long k, std::array<double, 8>& v) {
        const double tp = double(k % period) * h;  // time within the period
        tv::Sample<double> s;
        s.t = double(k) * h;
        s.y = 0.2 + a * (1 - std::cos(w1 * tp)) / w1 + b * std::sin(w2 * tp) / w2;
        s.f[0] = std::sin(w1 * tp) + 0.375;
        s.f[1] = std::cos(w2 * tp) + 0.5;
        const auto& e = est.update(s);
        v[0] = e.value(0);
        v[1] = e.value(1);
        converged = e.converged;
      },
      [&] { return converged; });
}

// chirp: y = A sin(w0 t^n + phi), n = 1.5, from t = 1 s at 1 kHz (the model's long record).
Result chirp(long n) {
  namespace ch = dremlib::chirp;
  ch::Config<double> cfg;
  cfg.n = 1.5;
  cfg.t0 = 1.0;
  static ch::Estimator<double, double> est(cfg);
  const double A = 1.0, w0 = 2.1, phi = 0.4, h = 1e-3;
  bool settled = false;
  return soak(
      "chirp", {"A", "omega0"}, {A, w0}, n, 0,
      [&](long k, std::array<double, 8>& v) {
        const double t = 1.0 + double(k) * h;
        const auto& e = est.update({t, A * std::sin(w0 * std::pow(t, 1.5) + phi)});
        v[0] = e.A;
        v[1] = e.omega0;
        settled = e.settled;
      },
      [&] { return settled; });
}

// mechanical: the angle wrapped to [0, 2 pi) as an encoder gives it, 10 kHz, period 1 s.
Result mechanical(long n) {
  namespace me = dremlib::mechanical;
  me::Config<double> cfg;
  cfg.drem.forgetting = kForgetting;
  static me::Estimator<double> est(cfg);
  const Motion m;
  const double h = 1e-4;
  const long period = 10000;
  bool converged = false;
  return soak(
      "mechanical", {"j", "f", "tau_L"}, {m.j, m.f, m.tau}, n, period,
      [&](long k, std::array<double, 8>& v) {
        const double tp = double(k % period) * h;
        const auto& e = est.update({double(k) * h, wrapped(m.theta(tp)), m.torque(tp)});
        v[0] = e.j;
        v[1] = e.f;
        v[2] = e.tau_L;
        converged = e.converged;
      },
      [&] { return converged; });
}

// pmsm: a surface PMSM (n_p = 4) on the same motion, current on the q axis making the torque,
// voltage u = R i + L i' + lambda_m d/dt C(theta) sampled at each t (the model holds it over the
// step, which costs an O(h) error, periodic as the rest), 20 kHz, period 1 s.
Result pmsm(long n) {
  namespace pm = dremlib::pmsm;
  pm::Config<double> cfg;
  cfg.pole_pairs = 4;
  cfg.stage1.drem.forgetting = kForgetting;
  cfg.stage2.drem.forgetting = kForgetting;
  static pm::Estimator<double> est(cfg);
  const Motion m;
  const double R = 0.5, L = 2e-3, lam = 0.02, np = 4, h = 5e-5;
  const long period = 20000;
  bool converged = false;
  return soak(
      "pmsm", {"R", "L", "lambda_m", "j", "f", "tau_L"}, {R, L, lam, m.j, m.f, m.tau}, n, period,
      [&](long k, std::array<double, 8>& v) {
        const double tp = double(k % period) * h;
        const auto x = dremtest::pmsm_signals(m, tp, R, L, lam, np);
        const auto& r = est.update({double(k) * h, wrapped(m.theta(tp)), x.ia, x.ib, x.ua, x.ub});
        v[0] = r.R;
        v[1] = r.L;
        v[2] = r.lambda_m;
        v[3] = r.j;
        v[4] = r.f;
        v[5] = r.tau_L;
        converged = r.stage1.converged && r.stage2.converged;
      },
      [&] { return converged; });
}

}  // namespace

int main(int argc, char** argv) {
  long n = 1'000'000;
  double max_drift = 1e-9, chirp_max_error = 1e-4;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--updates"))
      n = std::atol(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max-drift"))
      max_drift = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--chirp-max-error"))
      chirp_max_error = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--model"))
      only = argv[i + 1];
    else {
      std::fprintf(
          stderr,
          "usage: soak [--updates N] [--max-drift D] [--chirp-max-error E] [--model NAME]\n");
      return 2;
    }
  }
  if (n < 10000) {
    std::fprintf(stderr, "soak: --updates must be at least 10000\n");
    return 2;
  }
  using Run = Result (*)(long);
  const std::pair<const char*, Run> models[] = {
      {"timevarying", timevarying}, {"chirp", chirp}, {"mechanical", mechanical}, {"pmsm", pmsm}};
  bool ok = true;
  std::printf("soak: %ld updates per model, reference at update %ld\n", n, n / 2);
  for (const auto& [name, run] : models) {
    if (!only.empty() && only != name) continue;
    const Result r = run(n);
    bool pass = r.converged_at_reference && r.finite && r.allocations == 0 && r.rss_growth_kb <= 0;
    std::printf("%-12s %.3f us/update  allocs %ld  rss growth %ld kB  converged %s\n",
                r.name.c_str(), 1e6 * r.seconds / double(n), r.allocations, r.rss_growth_kb,
                r.converged_at_reference ? "yes" : "NO");
    for (std::size_t i = 0; i < r.names.size(); ++i) {
      pass = pass && (r.name == "chirp" ? r.error[i] <= chirp_max_error : r.drift[i] <= max_drift);
      std::printf("  %-9s reference %.17g  max relative drift %.3g  max error %.3g\n",
                  r.names[i].c_str(), r.reference[i], r.drift[i], r.error[i]);
    }
    if (!pass) std::printf("  FAILED\n");
    ok = ok && pass;
  }
  return ok ? 0 : 1;
}

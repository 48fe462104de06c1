// The long record: n = 1.5, A = 1, w0 = 2.1, t from 1 s to 1e4 s at 1 kHz (~1e7
// samples), in double. A few seconds in Release (about 3 s of it the estimator).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "chirp_cases.hpp"

namespace {

TEST(ChirpLongRecord, ten_million_samples_stay_finite_and_within_1e_4_once_settled) {
  const chirp_test::Record r = chirp_test::long_record();
  dremlib::chirp::Estimator<double> est(chirp_test::config_for<double>(r));
  double settled_at = -1;
  bool finite = true, stayed_settled = true;
  // Largest errors per decade of t once settled.
  double decade_A[5] = {}, decade_w[5] = {}, decade_phi[5] = {};
  chirp_test::run(est, r, [&](double t, const auto& e) {
    finite =
        finite && std::isfinite(e.A) && std::isfinite(e.omega0) && std::isfinite(e.phi) &&
        std::isfinite(e.delta) &&
        (e.status == dremlib::SampleStatus::first || e.status == dremlib::SampleStatus::accepted);
    if (settled_at < 0 && e.settled) settled_at = t;
    if (settled_at < 0) return;
    stayed_settled = stayed_settled && e.settled;
    const auto err = chirp_test::parameter_errors(e, r.signal);
    const int d = std::min(4, int(std::floor(std::log10(t))));
    decade_A[d] = std::max(decade_A[d], err.A);
    decade_w[d] = std::max(decade_w[d], err.omega0);
    decade_phi[d] = std::max(decade_phi[d], err.phi);
  });
  std::printf("[ measured ] settled at t = %.3f s; %zu re-anchorings, %zu decorrelations\n",
              settled_at, est.estimate().reanchors, est.estimate().decorrelations);
  for (int d = 0; d < 4; ++d)
    std::printf("[ measured ] t in [1e%d, 1e%d): max error A %.2e omega0 %.2e phi %.2e rad\n", d,
                d + 1, decade_A[d], decade_w[d], decade_phi[d]);
  EXPECT_EQ(est.estimate().samples, std::size_t(r.samples()));
  EXPECT_TRUE(finite);
  EXPECT_TRUE(stayed_settled);
  EXPECT_GT(settled_at, 7.0);
  EXPECT_LT(settled_at, 9.0);  // measured 7.835 s
  for (int d = 0; d < 4; ++d) {
    EXPECT_LT(decade_A[d], 1e-4) << "decade " << d;  // the target (docs/chirp.md)
    EXPECT_LT(decade_w[d], 1e-4) << "decade " << d;
  }
  EXPECT_LT(decade_A[3], 3e-6);  // measured 6.1e-7
  EXPECT_LT(decade_w[3], 2e-6);  // measured 2.9e-7
}

}  // namespace

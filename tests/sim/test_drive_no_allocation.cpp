// PmsmDrive::step allocates nothing after construction (operator new is counted; own binary,
// since replacing the global operator new affects every test linked with it).
#include <gtest/gtest.h>

#include <cmath>

#include "count_allocations.hpp"
#include "drem/sim/pmsm_drive.hpp"

namespace dremlib::sim {
namespace {

TEST(SimDriveNoAllocation, step_allocates_nothing_after_construction) {
  DriveConfig cfg = DriveConfig::paper();  // noise on, load step at 0.1 s inside the run
  cfg.foc.voltage_limit = 25.0;            // limiter and anti-windup paths too
  cfg.foc.current_limit = 1.0;
  PmsmDrive drive(cfg);
  double sink = 0.0;
  const long before = dremlib::test::g_allocations.load();
  drive.run(0.15, [&sink](const DriveSample& s) { sink += s.u_alpha; });
  const long during = dremlib::test::g_allocations.load() - before;
  EXPECT_EQ(during, 0);
  EXPECT_EQ(drive.k(), 15000u);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter works: record() stores samples in a std::vector.
  drive.record(0.16);
  EXPECT_GT(dremlib::test::g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace dremlib::sim

// The direction of motion from angle increments (mechanical/direction.hpp): the reversal instant
// of a smooth motion to the parabola's accuracy, a quantised extreme by its middle, hysteresis.
#include <gtest/gtest.h>

#include <cmath>

#include "drem/models/mechanical/direction.hpp"

namespace {

using dremlib::mechanical::Direction;

// theta = -(t - t_v)^2 reverses at t_v; the vertex of three samples is exact for a parabola.
TEST(MechanicalDirection, reversal_of_a_parabola_is_found_at_its_vertex) {
  Direction<double> d;
  const double tv = 0.0123456, h = 1e-3;
  auto th = [&](double t) { return 5.0 * t - 200.0 * (t - tv) * (t - tv); };
  // Moving up until tv + 5/400 ... the vertex of 5 t - 200 (t - tv)^2 is at tv + 5 / 400.
  const double vertex = tv + 5.0 / 400.0;
  d.reset(0.0);
  double prev = th(0.0), found = -1;
  int changes = 0;
  for (int k = 1; k < 60; ++k) {
    const double t = k * h, v = th(t);
    const auto c = d.next(t, v - prev);
    prev = v;
    if (c.changed) {
      ++changes;
      if (c.from == 1 && c.to == -1) found = c.at;
    }
  }
  EXPECT_EQ(changes, 2);  // from rest upwards, then down
  EXPECT_NEAR(found, vertex, 1e-12);
  EXPECT_EQ(d.direction(), -1);
}

// A quantised angle holds one count around the vertex: its middle is the reversal.
TEST(MechanicalDirection, quantised_extreme_is_found_at_its_middle) {
  Direction<double> d;
  const double q = 1e-3, h = 1e-4, tv = 0.05;
  auto th = [&](double t) { return q * std::floor((1.0 - 40.0 * (t - tv) * (t - tv)) / q); };
  d.reset(0.0);
  double prev = th(0.0), found = -1;
  for (int k = 1; k < 1000; ++k) {
    const double t = k * h, v = th(t);
    const auto c = d.next(t, v - prev);
    prev = v;
    if (c.changed && c.from == 1) found = c.at;
  }
  EXPECT_NEAR(found, tv, 2 * h);  // within the sampling's resolution
  EXPECT_NEAR(d.hysteresis(), q, 1e-12);
}

// Dither between two counts is not motion: with the one-count hysteresis it neither reverses nor
// counts as moving.
TEST(MechanicalDirection, dither_of_one_count_does_not_reverse) {
  Direction<double> d(0.0, 0.01);
  d.reset(0.0);
  double t = 0;
  for (int k = 0; k < 20; ++k) d.next(t += 1e-3, 1e-3);  // moving up, 1 count a sample
  ASSERT_EQ(d.direction(), 1);
  int changes = 0;
  for (int k = 0; k < 200; ++k) changes += d.next(t += 1e-3, k % 2 ? 1e-3 : -1e-3).changed;
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(d.direction(), 1);
  EXPECT_TRUE(d.standing(t));
}

}  // namespace

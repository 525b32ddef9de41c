// Damping zone, paper Eqs. (31)-(32): factor values and component selection.
#include <gtest/gtest.h>

#include "physics/damping.h"

using namespace wcf;

TEST(Damping, FactorFollowsEq32) {
  DampingZone d;
  d.x0 = 5.0;
  d.x1 = 11.0;
  d.beta = 10.f;
  const double dt = 1e-3;
  // f = 1 - dt beta ((x - x0) / (x1 - x0))^2, exact values (float rounding: 1e-7)
  EXPECT_FLOAT_EQ(damping_factor(d, 4.0, dt), 1.f);   // before the zone
  EXPECT_FLOAT_EQ(damping_factor(d, 5.0, dt), 1.f);   // at x0
  EXPECT_NEAR(damping_factor(d, 8.0, dt), 1.0 - 1e-3 * 10.0 * 0.25, 1e-7);  // half way
  EXPECT_NEAR(damping_factor(d, 11.0, dt), 1.0 - 1e-2, 1e-7);               // at x1
  EXPECT_NEAR(damping_factor(d, 13.0, dt), 1.0 - 1e-2, 1e-7);  // beyond x1: ratio held at 1
  // quadratic growth: f(x0 + 3/4 L) deficit is (3/4)^2 of the full deficit
  EXPECT_NEAR((1.0 - damping_factor(d, 9.5, dt)) / 1e-2, 0.5625, 1e-5);
  // the factor never goes negative (dt beta > 1)
  d.beta = 300.f;
  EXPECT_FLOAT_EQ(damping_factor(d, 11.0, 0.01), 0.f);
  EXPECT_NEAR(damping_factor(d, 8.0, 0.01), 1.0 - 0.01 * 300 * 0.25, 1e-6);
}

TEST(Damping, ZOnlyLeavesHorizontalVelocityUntouched) {
  DampingZone d;
  d.x0 = 0.0;
  d.x1 = 1.0;
  d.beta = 300.f;
  d.damp_x = false;
  d.damp_z = true;
  float vx = 0.1f, vz = 0.2f;
  apply_damping(d, 0.5, 1e-3, vx, vz);
  EXPECT_EQ(vx, 0.1f);  // bit-exact: the current is not touched
  EXPECT_NEAR(vz, 0.2 * (1.0 - 1e-3 * 300 * 0.25), 1e-7);
  d.damp_x = true;  // both components (waves alone)
  vx = 0.1f;
  vz = 0.2f;
  apply_damping(d, 0.5, 1e-3, vx, vz);
  EXPECT_NEAR(vx, 0.1 * 0.925, 1e-7);
  EXPECT_NEAR(vz, 0.2 * 0.925, 1e-7);
}

// uuv::vehicle thrust curve, allocation, saturation.
#include <gtest/gtest.h>

#include <cmath>

#include "uuv/vehicle/thrusters.hpp"

namespace uuv::vehicle {
namespace {

ThrustCurveParams simple_curve() {
  // Asymmetric: reverse -40 N at 1100 us, forward +50 N at 1900 us, deadband 1475..1525.
  ThrustCurveParams p;
  p.points = {{1100, -40}, {1300, -10}, {1700, 10}, {1900, 50}};
  return p;
}

TEST(ThrustCurve, NeutralAndDeadband) {
  const ThrustCurve c(simple_curve());
  EXPECT_EQ(c.pulse_us(0.0), 1500.0);  // exactly zero -> neutral, not the deadband edge
  EXPECT_EQ(c.pulse_us(NAN), 1500.0);
  // The smallest force jumps over the deadband.
  EXPECT_NEAR(c.pulse_us(1e-9), 1525.0, 1e-6);
  EXPECT_NEAR(c.pulse_us(-1e-9), 1475.0, 1e-6);
  EXPECT_EQ(c.force_n(1500), 0.0);
  EXPECT_EQ(c.force_n(1480), 0.0);
  EXPECT_EQ(c.force_n(1525), 0.0);
}

TEST(ThrustCurve, InterpolationIsLinearAndAsymmetric) {
  const ThrustCurve c(simple_curve());
  // Forward: (1525, 0) -> (1700, 10): 5 N at 1612.5 us; (1700, 10) -> (1900, 50): 30 N at 1800.
  EXPECT_DOUBLE_EQ(c.pulse_us(5.0), 1612.5);
  EXPECT_DOUBLE_EQ(c.pulse_us(30.0), 1800.0);
  // Reverse: (1300, -10) -> (1475, 0): -5 N at 1387.5 us; (1100, -40) -> (1300, -10): -25 at 1200.
  EXPECT_DOUBLE_EQ(c.pulse_us(-5.0), 1387.5);
  EXPECT_DOUBLE_EQ(c.pulse_us(-25.0), 1200.0);
  // Same magnitude, different pulse distance from neutral: asymmetric.
  EXPECT_NE(c.pulse_us(30.0) - 1500.0, 1500.0 - c.pulse_us(-30.0));
  // Clamped beyond the table.
  EXPECT_EQ(c.pulse_us(80.0), 1900.0);
  EXPECT_EQ(c.pulse_us(-80.0), 1100.0);
  EXPECT_EQ(c.max_forward_n(), 50.0);
  EXPECT_EQ(c.max_reverse_n(), -40.0);
  // Round trip.
  for (double f : {-39.0, -12.3, -0.5, 0.7, 9.9, 42.0})
    EXPECT_NEAR(c.force_n(c.pulse_us(f)), f, 1e-9);
  EXPECT_EQ(c.pulse_us_rounded(5.0), 1613);   // 1612.5 rounds half away from zero
  EXPECT_EQ(c.pulse_us_rounded(-5.0), 1388);  // 1387.5
}

TEST(ThrustCurve, T200TableIsValidAndAsymmetric) {
  const ThrustCurve c(ThrustCurveParams::t200_16v_approx());
  EXPECT_NEAR(c.max_forward_n(), 5.25 * 9.80665, 1e-9);
  EXPECT_NEAR(c.max_reverse_n(), -4.07 * 9.80665, 1e-9);
  EXPECT_GT(c.pulse_us(20.0), 1525.0);
  EXPECT_LT(c.pulse_us(-20.0), 1475.0);
}

TEST(ThrustCurve, RejectsBadTables) {
  auto p = simple_curve();
  p.points = {{1100, -40}, {1480, -1}, {1900, 50}};  // a point inside the deadband
  EXPECT_NE(p.validate(), "");
  p.points = {{1100, -40}, {1000, -50}, {1900, 50}};  // not increasing
  EXPECT_NE(p.validate(), "");
  p.points = {{1100, 40}, {1900, 50}};  // positive force below the deadband
  EXPECT_NE(p.validate(), "");
  p.points = {{1600, 10}, {1900, 50}};  // no reverse side
  EXPECT_NE(p.validate(), "");
  EXPECT_THROW(ThrustCurve{p}, std::invalid_argument);
}

std::vector<ThrusterSpec> two_vertical() {
  return {{"port", 0, +1, 1.0, -40, 50}, {"stbd", 1, -1, 1.0, -40, 50}};
}

TEST(Allocation, SplitsByWeightAndDirection) {
  const auto t = two_vertical();
  const Allocation a = allocate(t, 30.0);
  EXPECT_FALSE(a.saturated);
  EXPECT_DOUBLE_EQ(a.heave_n, 30.0);
  EXPECT_DOUBLE_EQ(a.force_n[0], 15.0);   // forward pushes down
  EXPECT_DOUBLE_EQ(a.force_n[1], -15.0);  // mounted reversed
  std::vector<ThrusterSpec> w = t;
  w[0].weight = 3.0;
  const Allocation b = allocate(w, 40.0);
  EXPECT_DOUBLE_EQ(b.force_n[0], 30.0);
  EXPECT_DOUBLE_EQ(b.force_n[1], -10.0);
  EXPECT_EQ(allocate(t, 0.0).force_n[0], 0.0);
  EXPECT_EQ(allocate(t, NAN).heave_n, 0.0);
}

TEST(Allocation, SaturationPreservesDirection) {
  const auto t = two_vertical();
  // Down 100 N: port +50 (ok at its limit), stbd -50 < -40: s = 0.8 for both.
  const Allocation a = allocate(t, 100.0);
  EXPECT_TRUE(a.saturated);
  EXPECT_DOUBLE_EQ(a.scale, 0.8);
  EXPECT_DOUBLE_EQ(a.heave_n, 80.0);
  EXPECT_DOUBLE_EQ(a.force_n[0], 40.0);
  EXPECT_DOUBLE_EQ(a.force_n[1], -40.0);
  // Up 200 N: port -100 -> -40 limit: s = 0.4; stbd +100 -> 50: s = 0.5; min 0.4.
  const Allocation b = allocate(t, -200.0);
  EXPECT_TRUE(b.saturated);
  EXPECT_DOUBLE_EQ(b.heave_n, -80.0);
  EXPECT_DOUBLE_EQ(b.force_n[0], -40.0);
  EXPECT_DOUBLE_EQ(b.force_n[1], 40.0);
  // Direction is kept: the sign of the achieved force equals the command's.
  for (double f : {-500.0, -81.0, -1.0, 1.0, 81.0, 500.0}) {
    const Allocation c = allocate(t, f);
    EXPECT_GT(c.heave_n * f, 0.0);
    EXPECT_LE(std::fabs(c.heave_n), std::fabs(f));
    for (std::size_t i = 0; i < c.count; ++i) {
      EXPECT_LE(c.force_n[i], t[i].max_n + 1e-12);
      EXPECT_GE(c.force_n[i], t[i].min_n - 1e-12);
    }
  }
  const HeaveRange r = heave_range(t);
  EXPECT_DOUBLE_EQ(r.max_n, 80.0);
  EXPECT_DOUBLE_EQ(r.min_n, -80.0);
  EXPECT_FALSE(allocate(t, 80.0).saturated);
  EXPECT_TRUE(allocate(t, 80.001).saturated);
}

TEST(Allocation, Validation) {
  auto t = two_vertical();
  EXPECT_EQ(validate_thrusters(t, 15), "");
  t[1].channel = 0;
  EXPECT_NE(validate_thrusters(t, 15), "");
  t = two_vertical();
  t[0].direction = 0.5;
  EXPECT_NE(validate_thrusters(t, 15), "");
  t = two_vertical();
  t[0].weight = t[1].weight = 0;
  EXPECT_NE(validate_thrusters(t, 15), "");
  EXPECT_NE(validate_thrusters({}, 15), "");
}

}  // namespace
}  // namespace uuv::vehicle

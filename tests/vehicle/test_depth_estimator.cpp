// uuv::vehicle::DepthEstimator: validity, recovery, and the output gate (non-finite or
// out-of-envelope readings never become states).
#include <gtest/gtest.h>

#include <cmath>

#include "uuv/vehicle/depth_estimator.hpp"

namespace uuv::vehicle {
namespace {

DepthEstimatorParams params() {
  DepthEstimatorParams p;
  p.pressure.max_pa = 1e8;  // a sensor range far beyond the vehicle's envelope (~10 km)
  return p;
}

TEST(DepthEstimator, NonFiniteReadingsNeverBecomeStates) {
  // GIVEN a valid estimator at 2 m
  DepthEstimator e(params(), core::VehicleParams{});
  const PressureParams pp = params().pressure;
  std::uint64_t k = 0;
  for (int i = 0; i < 10; ++i) e.on_reading(0.04 * i, pressure_from_depth(pp, 2.0));
  ASSERT_TRUE(e.tick(k++, 0.4, 400'000'000).has_value());
  // WHEN NaN / inf readings arrive
  for (const double bad : {NAN, INFINITY, -INFINITY}) {
    EXPECT_EQ(e.on_reading(0.41, bad),
              k == 1 ? DepthEstimator::Event::kOutOfRange : DepthEstimator::Event::kNone);
    // THEN no state is produced until recover_readings good readings
    EXPECT_FALSE(e.tick(k, 0.42, 420'000'000).has_value());
    ++k;
  }
  EXPECT_EQ(e.out_of_range(), 3u);
  EXPECT_EQ(e.invalid_events(), 1u);
  for (int i = 0; i < 3; ++i) e.on_reading(0.43 + 0.01 * i, pressure_from_depth(pp, 2.0));
  const auto s = e.tick(k, 0.46, 460'000'000);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->depth_m, 2.0, 1e-6);
}

TEST(DepthEstimator, OutOfEnvelopeReadingsNeverBecomeStates) {
  // GIVEN readings inside the sensor range but 5000 m deep (envelope: max_depth 300 m + 5 %)
  DepthEstimator e(params(), core::VehicleParams{});
  for (int i = 0; i < 10; ++i) e.on_reading(0.04 * i, pressure_from_depth(params().pressure, 5000));
  // THEN the estimate is rejected by the gate, never returned
  EXPECT_FALSE(e.tick(0, 0.4, 400'000'000).has_value());
  EXPECT_EQ(e.event(), DepthEstimator::Event::kRejected);
  EXPECT_EQ(e.verdict().reason, guard::Reason::kEnvelope);
  EXPECT_EQ(e.rejected_states(), 1u);
}

TEST(DepthEstimator, DropoutStopsStates) {
  DepthEstimator e(params(), core::VehicleParams{});
  EXPECT_FALSE(e.tick(0, 0.0, 0).has_value());  // start-up: no reading yet
  for (int i = 0; i < 3; ++i) e.on_reading(0.01 * i, pressure_from_depth(params().pressure, 1.0));
  EXPECT_TRUE(e.tick(1, 0.03, 30'000'000).has_value());
  EXPECT_FALSE(e.tick(2, 0.6, 600'000'000).has_value());  // > 0.5 s without a reading
  EXPECT_EQ(e.dropouts(), 1u);
}

}  // namespace
}  // namespace uuv::vehicle

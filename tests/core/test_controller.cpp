// Sliding-mode controller [Eqs. 94-109, 130].
#include <gtest/gtest.h>

#include <cmath>

#include "uuv/core/controller.hpp"

using namespace uuv::core;

namespace {
VehicleParams seamor() { return VehicleParams{}; }
}  // namespace

TEST(SlidingMode, OnTheTrajectoryTheCommandIsTheDesignedThrust) {
  // GIVEN zero tracking error WHEN updating THEN s = 0 and u = u^ = b v|v| + N + a a_d.
  const SlidingModeController c(seamor());
  Setpoint sp{3.0, 0.7, 0.2, 0, 0};
  const auto o = c.update(3.0, 0.7, sp);
  EXPECT_DOUBLE_EQ(o.s_mps, 0.0);
  EXPECT_NEAR(o.thrust_n, 52 * 0.49 + 6 + 89 * 0.2, 1e-12);
}

TEST(SlidingMode, EquationsTermByTerm) {
  const auto v = seamor();
  const SlidingModeController c(v);
  const double z = 2.0, w = 0.5;
  Setpoint sp{2.01, 0.52, -0.3, 0, 0};
  const auto o = c.update(z, w, sp);
  const double s = (w - 0.52) + 5.0 * (z - 2.01);                                   // Eq. 94
  const double uh = 52 * w * std::fabs(w) + 6 + 89 * -0.3 - 5.0 * 89 * (w - 0.52);  // Eq. 100
  const double K =
      10.4 * w * w + 17.8 * std::fabs(-0.3 - 5.0 * (w - 0.52)) + 0 + 5 + 0.001 * 106.8;  // Eq. 130
  const double sat = std::max(-1.0, std::min(1.0, s / 0.1));
  EXPECT_NEAR(o.s_mps, s, 1e-15);
  EXPECT_NEAR(o.u_hat_n, uh, 1e-12);
  EXPECT_NEAR(o.gain_k_n, K, 1e-12);
  EXPECT_NEAR(o.thrust_n, uh - K * sat, 1e-12);  // Eq. 101 with Eq. 109
}

TEST(SlidingMode, SaturatesToTheThrusterRangeAndNeverOutputsNaN) {
  const SlidingModeController c(seamor());
  Setpoint far{0, 5.0, 0, 0, 0};
  const auto o = c.update(0, 0, far);  // 5 m/s too slow: -lambda a (v - v_d) alone is 2225 N
  EXPECT_DOUBLE_EQ(o.thrust_n, 100.0);
  EXPECT_TRUE(o.saturated);
  const auto n = c.update(NAN, 0, far);
  EXPECT_DOUBLE_EQ(n.thrust_n, 0.0);
}

TEST(SlidingMode, BoundaryLayerIsLinearInside) {
  const SlidingModeController c(seamor());
  Setpoint sp{0, 0, 0, 0, 0};
  const auto a = c.update(0.001, 0, sp);  // s = 0.005 < phi
  const auto b = c.update(0.002, 0, sp);  // s = 0.010
  // Inside the layer the switching term is K s/phi: u(2e)-u(e) = u(e)-u(0).
  const auto z = c.update(0, 0, sp);
  EXPECT_NEAR(b.thrust_n - a.thrust_n, a.thrust_n - z.thrust_n, 1e-12);
}

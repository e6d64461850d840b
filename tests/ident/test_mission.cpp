// configs/missions/identify.yaml: only existing leg types, inside the safe band, and a
// synthetic flight of exactly that file (uuv::core plans + sliding-mode controller +
// DepthPlant, sensor model + depth filter) identifies every test vehicle (test_estimator).
#include <gtest/gtest.h>

#include <algorithm>

#include "ident_fixtures.hpp"

namespace uuv::ident {
namespace {

using namespace uuv::ident::testing;

TEST(IdentMission, UsesOnlyExistingLegTypesInsideTheBand) {
  const config::MissionSpec m = config::load_mission(source("configs/missions/identify.yaml"));
  EXPECT_EQ(m.name, "identify");
  bool to = false, es = false, timed = false;
  for (const auto& l : m.legs) {
    EXPECT_GE(l.depth_m, 1.0);
    EXPECT_LE(l.depth_m, 8.0);
    to |= l.mode == stack::GoalKind::TimeOptimal;
    es |= l.mode == stack::GoalKind::EnergySaving;
    timed |= l.mode == stack::GoalKind::TimedArrival;
  }
  EXPECT_TRUE(to && es && timed);
}

TEST(IdentMission, EveryTestVehicleFliesItCompletelyInsideTheBand) {
  for (const auto& name : vehicle_names()) {
    const core::VehicleParams v = vehicle(name);
    const Dive d = identify_dive(v, SensorModel{});
    ASSERT_TRUE(d.ok) << name << ": " << d.error;
    EXPECT_EQ(d.legs_done, static_cast<int>(identify_legs().size())) << name;
    double zmax = 0, zmin_after_first = 1e9, vmax = 0;
    for (const auto& s : d.samples) {
      zmax = std::max(zmax, s.true_depth_m);
      if (s.leg >= 1) zmin_after_first = std::min(zmin_after_first, s.true_depth_m);
      vmax = std::max(vmax, std::fabs(s.true_velocity_mps));
    }
    EXPECT_LE(zmax, 8.3) << name;              // overshoot of the 8 m legs stays small
    EXPECT_GE(zmin_after_first, 0.7) << name;  // never back to the surface before the end
    EXPECT_GT(vmax, 0.3) << name;
    EXPECT_LT(d.samples.back().t_s, 240.0) << name;
    std::printf("%s: %.1f s, max depth %.3f m, min depth after leg 0 %.3f m, max speed %.2f m/s\n",
                name.c_str(), d.samples.back().t_s, zmax, zmin_after_first, vmax);
  }
}

}  // namespace
}  // namespace uuv::ident

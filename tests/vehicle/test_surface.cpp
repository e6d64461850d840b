// The water surface of the simulated plant (core::SurfaceParams, emerged-hull buoyancy) and
// its vehicle-file section.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "uuv/config/vehicle_config.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/six_dof.hpp"

namespace uuv {
namespace {

const std::string kSeamor = std::string(UUV_SOURCE_DIR) + "/configs/vehicles/seamor.yaml";

struct FloatRun {
  double z_min = 0, z_end = 0, v_end = 0;
};

FloatRun float_up(const core::DepthPlant& plant, double z0, double seconds, double dt = 0.01) {
  core::DepthState x{z0, 0.0};
  FloatRun r{z0, z0, 0};
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < n; ++k) {
    x = plant.step_rk4(k * dt, x, 0.0, dt);  // neutral thrust
    r.z_min = std::min(r.z_min, x.depth_m);
  }
  r.z_end = x.depth_m;
  r.v_end = x.velocity_mps;
  return r;
}

TEST(Surface, NeutralThrustFromFiveMetresFloatsAtTheSurface) {
  // GIVEN the Seamor vehicle file (surface: hull 0.2 m, W = 200.124 N, N = 6 N)
  const config::VehicleFile vf = config::load_vehicle_file(kSeamor);
  ASSERT_TRUE(vf.surface.enabled());
  const core::DepthPlant plant(vf.params.model, {}, vf.params.limits, vf.surface);
  const double z_float = vf.surface.float_depth_m(vf.params.model.N_n);
  EXPECT_NEAR(z_float, -0.2 * 6.0 / 206.124, 1e-12);  // 5.8 mm above z = 0
  // WHEN it is left at neutral thrust at 5 m for 120 s (100 Hz, the simulator's step)
  const FloatRun r = float_up(plant, 5.0, 120.0);
  std::printf(
      "from 5 m at 0 N: highest z %.4f m, after 120 s z = %.6f m (z_float %.6f m), v = %.2e\n",
      r.z_min, r.z_end, z_float, r.v_end);
  // THEN it ends floating a few mm above z = 0, at rest, and never rose above the hull height
  EXPECT_NEAR(r.z_end, z_float, 1e-4);
  EXPECT_LT(r.z_end, 0.0);
  EXPECT_GT(r.z_end, -0.01);  // documented band: within 10 mm above z = 0
  EXPECT_NEAR(r.v_end, 0.0, 1e-4);
  EXPECT_GT(r.z_min, -vf.surface.hull_height_m);
}

TEST(Surface, WithoutSurfaceTheVehicleRisesForever) {
  // The seed's plant (no surface): the regression the surface fixes.
  const core::VehicleParams v = config::load_vehicle(kSeamor);
  const core::DepthPlant plant(v.model, {}, v.limits);
  EXPECT_LT(float_up(plant, 5.0, 120.0).z_end, -19.0);
}

TEST(Surface, BelowTheSurfaceThePlantIsUnchangedExactly) {
  // Seeded property: for z >= 0 the acceleration and the RK4 step are bit-identical.
  const config::VehicleFile vf = config::load_vehicle_file(kSeamor);
  const core::PlantVariation var = core::PlantVariation::seed(vf.params.model, 0.2, 5.0);
  const core::DepthPlant with(vf.params.model, var, vf.params.limits, vf.surface);
  const core::DepthPlant without(vf.params.model, var, vf.params.limits);
  std::uint64_t s = 12345;
  auto uni = [&s] {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 20000; ++i) {
    const core::DepthState x{0.05 + 300 * uni(), -2 + 4 * uni()};
    const double t = 60 * uni(), u = -150 + 300 * uni();
    ASSERT_EQ(with.acceleration(t, x, u), without.acceleration(t, x, u));
    const core::DepthState a = with.step_rk4(t, x, u, 0.01), b = without.step_rk4(t, x, u, 0.01);
    ASSERT_EQ(a.depth_m, b.depth_m);
    ASSERT_EQ(a.velocity_mps, b.velocity_mps);
  }
}

TEST(Surface, FullUpwardThrustStopsAtTheHullHeight) {
  // GIVEN full upward thrust from 2 m
  const config::VehicleFile vf = config::load_vehicle_file(kSeamor);
  const core::DepthPlant plant(vf.params.model, {}, vf.params.limits, vf.surface);
  core::DepthState x{2.0, 0.0};
  double z_min = 2.0;
  for (int k = 0; k < 3000; ++k) {
    x = plant.step_rk4(k * 0.01, x, -100.0, 0.01);
    z_min = std::min(z_min, x.depth_m);
  }
  // THEN the hull never rises above z = -hull_height
  EXPECT_GE(z_min, -vf.surface.hull_height_m);
  EXPECT_TRUE(std::isfinite(x.velocity_mps));
}

TEST(Surface, SixDofFloatsAtTheSameHeight) {
  // The 6-DOF body with the same surface (level attitude, heave only).
  const config::VehicleFile vf = config::load_vehicle_file(kSeamor);
  core::RigidBodyParams body = core::RigidBodyParams::seamor();
  core::SurfaceParams sp = vf.surface;
  sp.weight_n = body.weight_n;
  const core::SixDofModel m(body, sp);
  core::SixDofState st;
  st.eta(2) = 5.0;
  for (int k = 0; k < 12000; ++k) m.step_rk4(st, core::Wrench::Zero(), 0.01);
  EXPECT_NEAR(st.eta(2), -sp.hull_height_m * 6.0 / body.buoyancy_n, 1e-4);
  EXPECT_NEAR(st.nu(2), 0.0, 1e-4);
}

TEST(SurfaceConfig, DefaultsAndErrors) {
  const std::string base = R"(model: {a: 89.0, b: 52.0, N: 6.0}
uncertainty: {delta_a: 17.8, delta_b: 10.4, delta_N: 0.0, D: 5.0}
thrust:
  time_optimal: {u1: -45.0, u2: 58.0}
  energy_saving: {u1: 0.0, u2: 46.0}
  limits: {low: -100.0, high: 100.0}
controller: {lambda: 5.0, phi: 0.1, eta: 0.001}
trajectory: {xi: 0.996, continuity: smooth}
)";
  const config::VehicleFile d = config::parse_vehicle_file(base, "v.yaml");
  EXPECT_EQ(d.surface.hull_height_m, 0.2);
  EXPECT_DOUBLE_EQ(d.surface.weight_n, 9.81 * 89.0);
  const config::VehicleFile off =
      config::parse_vehicle_file(base + "surface: {hull_height: 0}\n", "v.yaml");
  EXPECT_FALSE(off.surface.enabled());
  try {
    config::parse_vehicle_file(base + "surface: {weight: -3}\n", "v.yaml");
    FAIL() << "negative weight accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("v.yaml:9: surface.weight"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(config::parse_vehicle_file(base + "surface: {hull: 1}\n", "v.yaml"),
               config::ConfigError);
}

}  // namespace
}  // namespace uuv

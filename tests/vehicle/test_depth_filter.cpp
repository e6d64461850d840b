// uuv::vehicle::DepthFilter and pressure -> depth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "uuv/vehicle/depth_filter.hpp"
#include "uuv/vehicle/pressure.hpp"

namespace uuv::vehicle {
namespace {

struct Truth {
  double z, v, a;
};

/// The dive of configs/vehicle/dive_*.csv: 0.5 m, min-jerk descent to 4 m over 3..11 s,
/// hold, min-jerk ascent to 1 m over 26..34 s, hold to 50 s.
Truth dive(double t) {
  struct Seg {
    double t0;
    double t1;
    double z0;
    double z1;
  };
  const Seg segs[] = {{3.0, 11.0, 0.5, 4.0}, {26.0, 34.0, 4.0, 1.0}};
  Truth x{0.5, 0, 0};
  for (const auto& s : segs) {
    if (t >= s.t1) {
      x = {s.z1, 0, 0};
    } else if (t >= s.t0) {
      const double T = s.t1 - s.t0, u = (t - s.t0) / T, d = s.z1 - s.z0;
      x.z = s.z0 + d * u * u * u * (10 - 15 * u + 6 * u * u);
      x.v = d * 30 * u * u * (1 - u) * (1 - u) / T;
      x.a = d * 60 * u * (1 - u) * (1 - 2 * u) / (T * T);
    }
  }
  return x;
}

TEST(Pressure, DepthFromPressure) {
  PressureParams p;  // sea water, 101325 Pa
  EXPECT_DOUBLE_EQ(depth_from_pressure(p, 101325.0), 0.0);
  // 10 m of sea water: rho g h = 1025 * 9.80665 * 10 = 100518.1625 Pa
  EXPECT_NEAR(depth_from_pressure(p, 101325.0 + 100518.1625), 10.0, 1e-12);
  EXPECT_NEAR(depth_from_pressure(p, pressure_from_depth(p, 123.456)), 123.456, 1e-9);
  PressureParams fresh;
  fresh.density_kg_m3 = 997.0;
  fresh.surface_pressure_pa = 100000.0;
  EXPECT_NEAR(depth_from_pressure(fresh, 100000.0 + 997.0 * 9.80665), 1.0, 1e-12);
  EXPECT_LT(depth_from_pressure(p, 100000.0), 0.0);  // above the surface: negative
}

TEST(Pressure, RangeAndValidation) {
  PressureParams p;
  EXPECT_TRUE(in_range(p, 101325.0));
  EXPECT_FALSE(in_range(p, 79999.0));
  EXPECT_FALSE(in_range(p, 3'000'001.0));
  EXPECT_FALSE(in_range(p, NAN));
  EXPECT_EQ(p.validate(), "");
  p.density_kg_m3 = 0;
  EXPECT_NE(p.validate(), "");
}

TEST(DepthFilter, ProcessNoiseComposes) {
  // Q(dt1 + dt2) = F(dt2) Q(dt1) F(dt2)^T + Q(dt2): predicting in pieces is exact.
  const double q = 0.3, a = 0.013, b = 0.027;
  const DepthFilter::Mat3 F = DepthFilter::transition(b);
  const DepthFilter::Mat3 lhs = DepthFilter::process_noise(q, a + b);
  const DepthFilter::Mat3 rhs =
      F * DepthFilter::process_noise(q, a) * F.transpose() + DepthFilter::process_noise(q, b);
  EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(DepthFilter, ConstantAccelerationIsTrackedExactlyWithoutNoise) {
  DepthFilter f;
  f.init(0.0, 2.0);
  for (int i = 1; i <= 500; ++i) {
    const double t = i * 0.04;
    f.predict_to(t);
    f.update(2.0 + 0.3 * t + 0.5 * 0.05 * t * t);
  }
  const double t = 20.0;
  EXPECT_NEAR(f.depth_m(), 2.0 + 0.3 * t + 0.025 * t * t, 1e-4);
  EXPECT_NEAR(f.velocity_mps(), 0.3 + 0.05 * t, 1e-3);
  EXPECT_NEAR(f.accel_mps2(), 0.05, 1e-3);
}

// GIVEN the 50 s dive sampled at 25 Hz with seeded Gaussian pressure noise of 30 Pa (~3 mm)
// WHEN the filter (default params: sigma_z 3 mm, q 0.02 m^2/s^5) runs on it and is read at a
//      100 Hz grid between readings (prediction), after the first 1 s
// THEN max |error| z <= 15 mm, v <= 0.08 m/s, a <= 0.30 m/s^2 and
//      RMS      z <= 4 mm,  v <= 0.025 m/s, a <= 0.08 m/s^2
// (the README states the same bounds; offline they come out at ~6 mm / 0.04 / 0.15 max).
TEST(DepthFilter, SyntheticDiveWithinBounds) {
  const PressureParams pp;
  DepthFilter f;
  std::mt19937_64 rng(20240607);
  std::normal_distribution<double> noise(0.0, 30.0);
  const double reading_dt = 0.04, tick_dt = 0.01;
  double max_e[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  int n = 0, next_reading = 0;
  for (int k = 0; k <= 5000; ++k) {
    const double t = k * tick_dt;
    while (next_reading * reading_dt <= t + 1e-12) {
      const double tr = next_reading * reading_dt;
      const double z = depth_from_pressure(pp, pressure_from_depth(pp, dive(tr).z) + noise(rng));
      if (!f.initialised()) {
        f.init(tr, z);
      } else {
        f.predict_to(tr);
        f.update(z);
      }
      ++next_reading;
    }
    f.predict_to(t);
    if (t < 1.0) continue;
    const Truth x = dive(t);
    const double e[3] = {f.depth_m() - x.z, f.velocity_mps() - x.v, f.accel_mps2() - x.a};
    for (int i = 0; i < 3; ++i) {
      max_e[i] = std::max(max_e[i], std::fabs(e[i]));
      sq[i] += e[i] * e[i];
    }
    ++n;
  }
  const double rms[3] = {std::sqrt(sq[0] / n), std::sqrt(sq[1] / n), std::sqrt(sq[2] / n)};
  RecordProperty("max_z_m", std::to_string(max_e[0]));
  std::printf("max |e| z %.4f m, v %.4f m/s, a %.4f m/s^2; rms %.4f, %.4f, %.4f\n", max_e[0],
              max_e[1], max_e[2], rms[0], rms[1], rms[2]);
  EXPECT_LE(max_e[0], 0.015);
  EXPECT_LE(max_e[1], 0.08);
  EXPECT_LE(max_e[2], 0.30);
  EXPECT_LE(rms[0], 0.004);
  EXPECT_LE(rms[1], 0.025);
  EXPECT_LE(rms[2], 0.08);
}

TEST(DepthFilter, ReinitialisationResetsVelocity) {
  DepthFilter f;
  f.init(0.0, 1.0);
  for (int i = 1; i < 100; ++i) {
    f.predict_to(i * 0.04);
    f.update(1.0 + 0.5 * i * 0.04);
  }
  EXPECT_GT(f.velocity_mps(), 0.4);
  f.init(10.0, 3.0);
  EXPECT_DOUBLE_EQ(f.depth_m(), 3.0);
  EXPECT_DOUBLE_EQ(f.velocity_mps(), 0.0);
  EXPECT_DOUBLE_EQ(f.time(), 10.0);
  EXPECT_EQ(DepthFilterParams{}.validate(), "");
  DepthFilterParams bad;
  bad.jerk_psd = -1;
  EXPECT_NE(bad.validate(), "");
}

}  // namespace
}  // namespace uuv::vehicle

// The vehicle configuration files: driver (thruster table, curve) and depth sensor, with
// FILE:LINE: KEY: message errors; and the shipped configs/vehicle/*.yaml load.
#include <gtest/gtest.h>

#include <string>

#include "uuv/config/driver_config.hpp"
#include "uuv/config/sensor_config.hpp"
#include "uuv/config/yaml_util.hpp"

namespace uuv {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DriverConfig, ShippedFileLoads) {
  const auto c = config::load_driver_config(UUV_SOURCE_DIR "/configs/vehicle/driver.yaml");
  ASSERT_EQ(c.thrusters.size(), 2u);
  EXPECT_EQ(c.thrusters[1].direction, -1.0);
  EXPECT_EQ(c.thrusters[0].max_n, c.curve.points.back().force_n);  // default: curve extreme
  EXPECT_EQ(c.i2c_address, 0x40);
  EXPECT_EQ(c.pwm_frequency_hz, 50.0);
  const auto r = vehicle::heave_range(c.thrusters);
  EXPECT_NEAR(r.max_n, 79.82, 0.01);
}

const char* kCurve =
    "thrust_curve:\n"
    "  points: [[1100, -40], [1900, 50]]\n";

TEST(DriverConfig, ErrorsNameFileLineAndKey) {
  const std::string bad_dir = std::string(kCurve) +
                              "thrusters:\n"
                              "  - {name: a, channel: 0, direction: 1}\n"
                              "  - {name: b, channel: 1, direction: 2}\n";
  EXPECT_EQ(error_of([&] { config::parse_driver_config(bad_dir, "d.yaml"); }),
            "d.yaml:5: thrusters[1].direction: must be 1 or -1");
  const std::string dup = std::string(kCurve) +
                          "thrusters:\n"
                          "  - {name: a, channel: 3, direction: 1}\n"
                          "  - {name: b, channel: 3, direction: -1}\n";
  EXPECT_NE(
      error_of([&] { config::parse_driver_config(dup, "d.yaml"); }).find("channel used twice"),
      std::string::npos);
  const std::string over = std::string(kCurve) +
                           "thrusters:\n"
                           "  - {name: a, channel: 0, direction: 1, max_force: 60}\n";
  EXPECT_NE(error_of([&] {
              config::parse_driver_config(over, "d.yaml");
            }).find("d.yaml:4: thrusters[0].max_force: must be in (0, 50]"),
            std::string::npos);
  const std::string in_db =
      "thrust_curve:\n  points: [[1100, -40], [1490, -1], [1900, 50]]\nthrusters: []\n";
  EXPECT_NE(error_of([&] {
              config::parse_driver_config(in_db, "d.yaml");
            }).find("d.yaml:1: thrust_curve: point 1: inside the deadband"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              config::parse_driver_config("thrusters: []\n", "d.yaml");
            }).find("missing required key"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              config::parse_driver_config(std::string(kCurve) + "thrusterz: 1\n", "d.yaml");
            }).find("d.yaml:3"),
            std::string::npos);
}

TEST(SensorConfig, ShippedFileLoadsAndDefaults) {
  const auto c = config::load_sensor_config(UUV_SOURCE_DIR "/configs/vehicle/depth_sensor.yaml");
  EXPECT_EQ(c.pressure.density_kg_m3, 1025.0);
  EXPECT_EQ(c.dropout_timeout_s, 0.5);
  EXPECT_EQ(c.kalman.jerk_psd, 0.02);
  EXPECT_TRUE(c.kalman.model.enabled);
  EXPECT_EQ(c.kalman.model.accel_psd, 0.001);
  EXPECT_EQ(c.kalman.model.bias_psd, 0.01);
  EXPECT_EQ(c.kalman.model.force_timeout_s, 0.5);
  EXPECT_EQ(c.force.status_timeout_s, 0.35);
  const auto d = config::parse_sensor_config("", "empty.yaml");
  EXPECT_EQ(d.recover_readings, 3);
  EXPECT_TRUE(d.kalman.model.enabled) << "the model prediction is the default";
  const auto ca =
      config::parse_sensor_config("kalman:\n  prediction: constant-acceleration\n", "s.yaml");
  EXPECT_FALSE(ca.kalman.model.enabled);
}

TEST(SensorConfig, PredictionKeysAreChecked) {
  EXPECT_EQ(
      error_of([] { config::parse_sensor_config("kalman:\n  prediction: kinematic\n", "s.yaml"); }),
      "s.yaml:2: kalman.prediction: must be model or constant-acceleration (got 'kinematic')");
  EXPECT_EQ(error_of([] { config::parse_sensor_config("kalman:\n  bias_psd: 0\n", "s.yaml"); }),
            "s.yaml:2: kalman.bias_psd: must be > 0 (got 0)");
}

TEST(SensorConfig, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of([] { config::parse_sensor_config("fluid:\n  density: -3\n", "s.yaml"); }),
            "s.yaml:2: fluid.density: must be > 0 (got -3)");
  EXPECT_EQ(error_of([] {
              config::parse_sensor_config(
                  "sensor:\n  min_pressure: 200000\n  max_pressure: 100000\n", "s.yaml");
            }),
            "s.yaml:3: sensor.max_pressure: must be > sensor.min_pressure (200000)");
  EXPECT_NE(error_of([] {
              config::parse_sensor_config("kalman:\n  jerk: 1\n", "s.yaml");
            }).find("s.yaml:2: kalman.jerk"),
            std::string::npos);
  EXPECT_EQ(
      error_of([] { config::parse_sensor_config("sensor:\n  recover_readings: 0\n", "s.yaml"); }),
      "s.yaml:2: sensor.recover_readings: must be in [1, 1000]");
}

}  // namespace
}  // namespace uuv

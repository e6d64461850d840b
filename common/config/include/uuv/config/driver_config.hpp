// --driver-config FILE of uuv_thruster_driver (YAML, errors as "FILE:LINE: KEY: message"):
// the thruster table, the allocation and the thrust curve of the hardware backends.
//
//   thrust_curve:                  # force -> PWM pulse width (uuv/vehicle/thrusters.hpp)
//     neutral: 1500                # [us] stop / arming pulse
//     deadband: [1475, 1525]       # [us] no thrust inside
//     points:                      # [pulse_us, force_n], increasing; < 0 N below the
//       - [1100, -39.9]            #   deadband, > 0 N above it
//       - ...
//   thrusters:                     # the vertical thrusters that make the heave force
//     - name: heave_port
//       channel: 0                 # PCA9685 channel / position in the $PWM sentence
//       direction: 1               # +1: forward thrust pushes DOWN (+z); -1: pushes up
//       weight: 1.0                # share of the heave force (optional, default 1)
//       min_force: -39.9           # own-force limits [N] (optional: the curve's extremes)
//       max_force: 51.5
//   pwm:
//     frequency: 50                # [Hz] PCA9685 output frequency (serial: informational)
//   serial:                        # defaults of --device / --baud for --backend serial
//     device: /dev/ttyUSB0
//     baud: 115200
//   pca9685:                       # defaults for --backend pca9685
//     device: /dev/i2c-1
//     address: 0x40
//     oscillator: 25000000         # [Hz] (calibrate: real chips run ~25-27 MHz)
// thrust_curve and thrusters are required; the other sections optional.
#pragma once

#include <string>
#include <vector>

#include "uuv/vehicle/thrusters.hpp"

namespace uuv::config {

struct DriverConfig {
  vehicle::ThrustCurveParams curve;
  std::vector<vehicle::ThrusterSpec> thrusters;
  double pwm_frequency_hz = 50.0;
  std::string serial_device;
  int serial_baud = 115200;
  std::string i2c_device = "/dev/i2c-1";
  int i2c_address = 0x40;
  double oscillator_hz = 25'000'000.0;
};

/// Throws config::ConfigError.
DriverConfig load_driver_config(const std::string& path);
DriverConfig parse_driver_config(const std::string& yaml_text, const std::string& name);

}  // namespace uuv::config

// --sensor-config FILE of uuv_depth_sensor (YAML, errors as "FILE:LINE: KEY: message").
//
//   fluid:
//     density: 1025.0            # rho [kg/m^3] (sea water; fresh water ~997)
//     gravity: 9.80665           # g [m/s^2]
//     surface_pressure: 101325   # atmospheric pressure at the surface [Pa, absolute]
//   sensor:
//     min_pressure: 80000        # valid range [Pa]; readings outside are out of range
//     max_pressure: 3000000
//     dropout_timeout: 0.5       # no valid reading for this long = dropout [s]
//     recover_readings: 3        # consecutive valid readings that end a dropout/out-of-range
//   kalman:                      # uuv::vehicle::DepthFilter
//     measurement_sigma: 0.003   # sigma of one depth reading [m]
//     jerk_psd: 0.02             # white-jerk PSD q [m^2/s^5]
//     initial_velocity_sigma: 0.5  # [m/s]
//     initial_accel_sigma: 0.5     # [m/s^2]
//     prediction: model          # model: the vehicle file's a z'' + b z'|z'| + N = u + d
//                                #   [Eq. 88] with the applied force while it is known,
//                                #   constant acceleration otherwise; constant-acceleration: never
//     accel_psd: 0.001           # model: white acceleration PSD [m^2/s^3]
//     bias_psd: 0.01             # model: random-walk PSD of the unmodelled acceleration [m^2/s^5]
//     force_timeout: 0.5         # model: a force not renewed for this long is unknown [s]
//     status_timeout: 0.35       # no uuv/thruster_status for this long: force unknown [s]
// Every section and key is optional (defaults as above); unknown keys are errors.
#pragma once

#include <string>

#include "uuv/vehicle/applied_force.hpp"
#include "uuv/vehicle/depth_filter.hpp"
#include "uuv/vehicle/pressure.hpp"

namespace uuv::config {

struct SensorConfig {
  vehicle::PressureParams pressure;
  vehicle::DepthFilterParams kalman = model_prediction();
  vehicle::AppliedForceParams force;
  double dropout_timeout_s = 0.5;

  /// The default filter: model prediction on (a, b, N come from the vehicle file: main).
  static vehicle::DepthFilterParams model_prediction() {
    vehicle::DepthFilterParams p;
    p.model.enabled = true;
    return p;
  }
  int recover_readings = 3;
};

/// Throws config::ConfigError.
SensorConfig load_sensor_config(const std::string& path);
SensorConfig parse_sensor_config(const std::string& yaml_text, const std::string& name);

}  // namespace uuv::config

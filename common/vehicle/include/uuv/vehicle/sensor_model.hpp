// Depth-sensor model for simulations: what a real vehicle's pressure sensor gives instead of
// the plant's true depth, followed by the depth-sensor service's Kalman filter. Used by the
// simulator (SimVehicle::set_sensor, uuv_plant_simulator --sensor) and by uuv::ident's
// synthetic dives.
//
//   reading_i = Q( z(tau_i) + n_i ),  n_i ~ N(0, sigma^2) (seeded),  Q = round to `quantisation`
//   tau_i = t_first + i / rate        (the sampling instants)
//   the reading reaches the filter at tau_i + latency (it is stamped on arrival, as
//   uuv_depth_sensor stamps readings when it receives them: the filter does not know the lag)
//
// Defaults match a Bar30-class sensor (MS5837-30BA: ~0.2 mbar = 2 mm RMS at OSR 8192,
// 1 mm resolution of the depth output, ~80 Hz with one conversion pair per sample). The
// filter side is uuv::vehicle::DepthFilter driven exactly like services/depth_sensor/main.cpp:
// init() at the first reading, predict_to(t_reading) + update(z) per reading, set_force(t, u)
// when the applied force is given (on_force: the vehicle-model prediction of the service's
// default `prediction: model`), and predict_to(t_tick) to publish between readings. Nothing
// allocates per call except the reading queue (bounded by rate x latency).
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <utility>

#include "uuv/core/params.hpp"
#include "uuv/vehicle/depth_filter.hpp"

namespace uuv::vehicle {

struct DepthSensorModel {
  double noise_sigma_m = 0.002;   ///< white noise of one reading [m] (Bar30: ~2 mm)
  double quantisation_m = 0.001;  ///< resolution of the reading [m]; 0 = none
  double rate_hz = 80.0;          ///< readings per second
  double latency_s = 0.0;         ///< sampling instant -> arrival at the filter [s]
  std::uint64_t seed = 1;         ///< noise seed (same seed, same readings)

  /// Empty if valid, else a message naming the field.
  std::string validate() const;
  /// sigma of one reading including the quantisation error (q^2/12): what the filter's
  /// measurement_sigma should be.
  double effective_sigma_m() const;
  /// One line for logs: "noise 2 mm, quantisation 1 mm, 80 Hz, latency 0 ms, seed 1".
  std::string describe() const;
};

/// Parses the simulator's --sensor value: "bar30" (the defaults above) and/or comma-separated
/// key=value overrides, e.g. "bar30,seed=7", "noise=0.005,rate=50,latency=0.02".
/// Keys: noise [m], quantisation [m], rate [Hz], latency [s], seed (unsigned integer).
/// Returns an empty string and sets `out` when valid, else a message naming the item.
std::string parse_sensor_spec(const std::string& spec, DepthSensorModel& out);

/// The depth filter parameters the depth-sensor service would use with this sensor: the
/// service's defaults (configs/vehicle/depth_sensor.yaml) with measurement_sigma =
/// effective_sigma_m().
DepthFilterParams filter_params_for(const DepthSensorModel& s);
/// The same with the vehicle-model prediction of `model` (a^, b^, N^) enabled, as the service
/// runs it by default (kalman.prediction: model; psds and force timeout: the defaults).
DepthFilterParams filter_params_for(const DepthSensorModel& s, const core::DepthModel& model);

/// The sensor alone: noise + quantisation of a true depth (advances the seeded generator).
class NoisyDepthSensor {
 public:
  explicit NoisyDepthSensor(const DepthSensorModel& m) : m_(m), rng_(m.seed) {}
  double measure(double true_depth_m);
  const DepthSensorModel& model() const { return m_; }

 private:
  DepthSensorModel m_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// Estimated state as the depth-sensor service publishes it (uuv/vehicle_state fields).
struct DepthEstimate {
  double depth_m = 0, velocity_mps = 0, accel_mps2 = 0;
  bool valid = false;  ///< false before the first reading reached the filter
};

/// Sensor + DepthFilter: feed the plant's truth as it is integrated, ask for the state at
/// each control tick. Times must not decrease.
class SensedDepthPath {
 public:
  SensedDepthPath(const DepthSensorModel& m, const DepthFilterParams& f) : sensor_(m), filter_(f) {}
  explicit SensedDepthPath(const DepthSensorModel& m) : SensedDepthPath(m, filter_params_for(m)) {}

  /// The plant's true depth at t (call at every integration step, t increasing). Takes the
  /// readings whose sampling instants are <= t (linear interpolation between truth points).
  void on_truth(double t_s, double depth_m);
  /// The filter's state at t: readings that arrived by t are applied, then predict_to(t).
  /// Asking twice for the same t gives the same state.
  DepthEstimate state_at(double t_s);
  /// The heave force applied from t_s on [N] (readings that arrived by t_s are applied first).
  /// Used only by a filter with the model enabled.
  void on_force(double t_s, double force_n);
  const DepthFilter& filter() const { return filter_; }
  std::uint64_t readings() const { return readings_; }
  const DepthSensorModel& model() const { return sensor_.model(); }

 private:
  void apply_readings(double t_s);

  NoisyDepthSensor sensor_;
  DepthFilter filter_;
  bool have_truth_ = false;
  double last_t_ = 0, last_z_ = 0;
  double next_sample_t_ = 0;
  std::uint64_t sample_index_ = 0, readings_ = 0;
  double first_t_ = 0;
  std::deque<std::pair<double, double>> pending_;  ///< (arrival time, reading)
};

}  // namespace uuv::vehicle

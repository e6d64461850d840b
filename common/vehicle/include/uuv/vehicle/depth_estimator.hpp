// The depth sensor's estimator (pure; uuv_depth_sensor moves readings in and states out):
// range check -> z = (p - p_surface) / (rho g) -> Kalman filter -> a state per tick, only
// while the depth is VALID:
//  - out of range: a reading outside [min_pa, max_pa] (or not finite) makes it invalid at once;
//  - dropout: no valid reading for dropout_timeout_s;  - start-up: no reading yet.
// Valid again after recover_readings consecutive in-range readings (the filter re-initialised
// at the first of them). Last gate (uuv::guard::StateGuard, no innovation gate: the filter is
// the track): a non-finite or out-of-envelope estimate (vehicle file) is never returned.
// The applied heave force (on_force, optional) lets the filter predict with the vehicle model
// [Eq. 88] (depth_filter.hpp); without it, or after on_force_lost(), constant acceleration.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "uuv/core/params.hpp"
#include "uuv/guard/input_guard.hpp"
#include "uuv/stack/types.hpp"
#include "uuv/vehicle/depth_filter.hpp"
#include "uuv/vehicle/pressure.hpp"

namespace uuv::vehicle {

struct DepthEstimatorParams {
  PressureParams pressure;
  DepthFilterParams kalman;
  double dropout_timeout_s = 0.5;
  int recover_readings = 3;
};

class DepthEstimator {
 public:
  enum class Invalid { kNone, kStartup, kDropout, kOutOfRange };
  /// What changed (for the caller's log line).
  enum class Event { kNone, kOutOfRange, kDropout, kValid, kRejected };

  DepthEstimator(const DepthEstimatorParams& p, const core::VehicleParams& v)
      : p_(p),
        filter_(p.kalman),
        guard_(guard::Envelope::from_vehicle(v), guard::TimeRules{},
               guard::InnovationGate{false, 0.10, 0.30}) {}

  /// One reading at t_s (host monotonic time base) [s].
  Event on_reading(double t_s, double pressure_pa);
  /// The heave force applied from t_s on [N] (e.g. vehicle::AppliedForce); no-op unless the
  /// filter's model is enabled. Times of readings and forces must not decrease.
  void on_force(double t_s, double force_n) { filter_.set_force(t_s, force_n); }
  /// The applied force is no longer known from t_s on: constant-acceleration prediction.
  void on_force_lost(double t_s) { filter_.clear_force(t_s); }
  /// The filter (prediction mode, model switches).
  const DepthFilter& filter() const { return filter_; }
  /// The state of tick time t_s stamped `stamp_ns` (seq = k + 1, step_k = k), or nothing while
  /// invalid / when the gate rejects it (event() == kRejected, verdict()).
  std::optional<stack::StateSample> tick(std::uint64_t k, double t_s, stack::Nanos stamp_ns);

  Event event() const { return event_; }
  const guard::Verdict& verdict() const { return verdict_; }
  Invalid invalid() const { return invalid_; }
  double last_bad_pa() const { return last_bad_pa_; }
  double last_depth_m() const { return last_z_; }
  std::uint64_t readings() const { return readings_; }
  std::uint64_t out_of_range() const { return out_of_range_; }
  std::uint64_t dropouts() const { return dropouts_; }
  std::uint64_t invalid_events() const { return invalid_events_; }
  std::uint64_t invalid_ticks() const { return invalid_ticks_; }
  std::uint64_t rejected_states() const { return guard_.counters().total(); }

 private:
  void set_invalid(Invalid why);

  DepthEstimatorParams p_;
  DepthFilter filter_;
  guard::StateGuard guard_;
  guard::Verdict verdict_{};
  Event event_ = Event::kNone;
  Invalid invalid_ = Invalid::kStartup;
  int good_streak_ = 0;
  double last_good_s_ = -INFINITY, last_bad_pa_ = NAN, last_z_ = NAN;
  std::uint64_t readings_ = 0;
  std::uint64_t out_of_range_ = 0;
  std::uint64_t dropouts_ = 0;
  std::uint64_t invalid_events_ = 0;
  std::uint64_t invalid_ticks_ = 0;
};

}  // namespace uuv::vehicle

// The depth sensor's log lines for the estimator's events (vehicle::DepthEstimator::Event):
// each validity change once (dropout and out of range: warn, depth valid: info), and the
// estimates the output gate rejected, rate limited (one line per reason per second, with
// the number suppressed since the previous one).
#pragma once

#include <spdlog/logger.h>

#include "uuv/config/sensor_config.hpp"
#include "uuv/guard/input_guard.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/vehicle/depth_estimator.hpp"

namespace uuv::depth_sensor {

using config::SensorConfig;

class EventLog {
 public:
  using Est = vehicle::DepthEstimator;
  EventLog(spdlog::logger& log, const SensorConfig& cfg) : log_(log), cfg_(cfg) {}

  /// Logs event `e` of `est` at tick/reading time t_s [s].
  void log(Est::Event e, const Est& est, double t_s) {
    switch (e) {
      case Est::Event::kDropout:
        log_.warn(
            "sensor dropout: no valid reading for {:.3g} s (t = {:.3f} s): depth "
            "invalid, states stopped",
            cfg_.dropout_timeout_s, t_s);
        break;
      case Est::Event::kOutOfRange:
        log_.warn(
            "pressure reading {:.6g} Pa outside the sensor range [{:.6g}, {:.6g}] Pa "
            "(t = {:.3f} s): depth invalid, states stopped",
            est.last_bad_pa(), cfg_.pressure.min_pa, cfg_.pressure.max_pa, t_s);
        break;
      case Est::Event::kValid:
        log_.info("{}: depth {:.3f} m, publishing states",
                  est.invalid_events() == 0 ? "first valid readings"
                                            : "valid readings back, filter re-initialised",
                  est.last_depth_m());
        break;
      case Est::Event::kRejected:
        if (reject_log_.should_log(est.verdict().reason, service::wall_ns())) {
          log_.warn("state not published: {} ({}; {} more since the last line)",
                    guard::to_string(est.verdict().reason), est.verdict().detail,
                    reject_log_.suppressed(est.verdict().reason));
        }
        break;
      case Est::Event::kNone:
        break;
    }
  }

 private:
  spdlog::logger& log_;
  SensorConfig cfg_;
  guard::RejectLog reject_log_{1'000'000'000};
};

}  // namespace uuv::depth_sensor

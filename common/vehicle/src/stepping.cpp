#include "uuv/vehicle/stepping.hpp"

#include <algorithm>
#include <cmath>

namespace uuv::vehicle {

std::optional<std::uint64_t> step_limit(double duration_s, double rate_hz) {
  if (!(duration_s > 0)) return std::nullopt;
  return static_cast<std::uint64_t>(std::floor(duration_s * rate_hz + 1e-9));
}

void LockstepWait::begin(std::uint64_t k, Nanos now_ns) {
  k_ = k;
  answered_ = false;
  next_republish_ = now_ns + (k == 0 && fast_left_ > 0 ? fast_period_ : republish_period_);
}

LockstepWait::Action LockstepWait::poll(Nanos now_ns) {
  if (answered_ || k_ != 0) return Action::kWait;
  if (now_ns >= startup_end_) return Action::kStartupTimeout;
  if (now_ns < next_republish_) return Action::kWait;
  next_republish_ = now_ns + (--fast_left_ > 0 ? fast_period_ : republish_period_);
  return Action::kRepublish;
}

Nanos LockstepWait::wait_ns(Nanos now_ns) const {
  if (k_ != 0) return republish_period_;
  const Nanos period = fast_left_ > 0 ? fast_period_ : republish_period_;  // as poll() schedules
  return std::max<Nanos>(0, std::min(period, startup_end_ - now_ns));
}

std::uint64_t SensorGrid::reached(std::uint64_t k, Nanos elapsed_ns) {
  if (elapsed_ns <= due(k) + period_) return k;
  const auto now_k = static_cast<std::uint64_t>(elapsed_ns / period_);
  overruns_ += now_k - k;
  return now_k;
}

std::string check_sensor_options(const SensorSourceOptions& o, bool lockstep, bool baud_supported,
                                 const std::string& supported_bauds) {
  if (lockstep) {
    return "--clock lockstep is not supported (a real sensor runs in real time; use "
           "uuv_plant_simulator for lockstep)";
  }
  if (o.backend == "serial" && o.device.empty()) return "--backend serial needs --device";
  if (o.backend == "serial" && !baud_supported)
    return "--baud " + std::to_string(o.baud) + ": supported: " + supported_bauds;
  if (o.backend == "file" && o.csv.empty()) return "--backend file needs --csv";
  return {};
}

}  // namespace uuv::vehicle

// The depth sensor's applied-force input for the model-based filter (kalman.prediction:
// model): uuv/thrust_command of this vehicle through the trust boundary
// (service::CommandInput) and uuv/thruster_status, each at its DDS reception time, kept in
// time order; vehicle::AppliedForce turns them into the force the thrusters apply (neutral or
// not armed = 0 N, saturated = the status's applied force, no status for
// kalman.status_timeout = unknown), which the estimator takes at the event's time. Also the
// log line of every switch between the model and the constant-acceleration prediction.
#pragma once

#include <spdlog/logger.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "uuv/config/sensor_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/guarded.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/vehicle/applied_force.hpp"
#include "uuv/vehicle/depth_estimator.hpp"

namespace uuv::depth_sensor {

using config::SensorConfig;

/// The depth filter of `cfg` with the vehicle file's a^, b^, N^ [Eqs. 89-92] and water surface as
/// its model.
inline vehicle::DepthFilterParams filter_params(const SensorConfig& cfg,
                                                const service::Context& ctx) {
  vehicle::DepthFilterParams p = cfg.kalman;
  p.model.a_kg = ctx.vehicle.model.a_kg;
  p.model.b_kg_per_m = ctx.vehicle.model.b_kg_per_m;
  p.model.N_n = ctx.vehicle.model.N_n;
  if (!ctx.vehicle_file.empty())
    p.model.surface = config::load_vehicle_file(ctx.vehicle_file).surface;
  return p;
}

class ForceInput {
 public:
  using Est = vehicle::DepthEstimator;

  /// Subscribes only when the filter predicts with the model.
  ForceInput(dds::Participant& p, service::Context& ctx, const SensorConfig& cfg)
      : ctx_(ctx), cfg_(cfg), force_(cfg.force), cmd_in_(service::command_input(ctx)) {
    if (!cfg.kalman.model.enabled) return;
    cmd_sub_.emplace(p, service::monitor_endpoint(ctx));
    dds::EndpointOptions st;  // status class (reliable, transient local), only watched
    st.deadline = dds::kNoDeadline;
    st.history_depth = 64;
    status_sub_.emplace(p, service::vehicle_reader(ctx, st));
    cmd_buf_.reserve(256);
    status_buf_.reserve(64);
    meta_.reserve(256);
    events_.reserve(320);
  }

  bool enabled() const { return cmd_sub_.has_value(); }
  /// The start-up log line of the prediction `est` uses.
  void describe(const Est& est) const {
    const auto& m = est.filter().params().model;
    if (!m.enabled) {
      ctx_.log->info("prediction: constant acceleration (jerk PSD {:.3g}); no force input",
                     cfg_.kalman.jerk_psd);
      return;
    }
    ctx_.log->info(
        "prediction: vehicle model a {:.6g} kg, b {:.6g} kg/m, N {:.6g} N [Eq. 88] with the "
        "applied "
        "force (uuv/thrust_command gated by uuv/thruster_status), {}, accel PSD {:.3g}, bias PSD "
        "{:.3g}; "
        "constant acceleration (jerk PSD {:.3g}) while no force is known",
        m.a_kg, m.b_kg_per_m, m.N_n,
        m.surface.enabled() ? fmt::format("water surface (hull {:.3g} m)", m.surface.hull_height_m)
                            : "no water surface",
        m.accel_psd, m.bias_psd, cfg_.kalman.jerk_psd);
  }
  /// Run time [s] of the wall clock at the start (the readings' time base).
  void set_start(std::int64_t wall_at_start_ns) { wall_at_start_ = wall_at_start_ns; }

  /// Appends the accepted commands and the statuses since the last call (both readers take
  /// only this vehicle's samples).
  void take() {
    if (!cmd_sub_) return;
    cmd_buf_.clear();
    meta_.clear();
    cmd_sub_->take_all(cmd_buf_, meta_);
    for (std::size_t i = 0; i < cmd_buf_.size(); ++i) {
      const stack::ThrustSample c = dds::from_msg(cmd_buf_[i]);
      if (cmd_in_.check(c, meta_[i], service::wall_ns(), *ctx_.log) != service::Input::kAccepted)
        continue;
      events_.push_back({received(meta_[i]), false, {}, c.heave_force_n});
    }
    status_buf_.clear();
    meta_.clear();
    status_sub_->take_all(status_buf_, meta_);
    for (std::size_t i = 0; i < status_buf_.size(); ++i) {
      events_.push_back({received(meta_[i]), true, dds::from_msg(status_buf_[i]), 0.0});
    }
    std::stable_sort(events_.begin() + static_cast<std::ptrdiff_t>(next_), events_.end(),
                     [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  }

  /// Gives `est` every force change up to time t_s [s], in time order.
  void apply_until(double t_s, Est& est) {
    for (; next_ < events_.size() && events_[next_].t_s <= t_s; ++next_) {
      const Event& e = events_[next_];
      if (e.status) {
        force_.on_status(e.t_s, e.st.armed, e.st.neutral, e.st.saturated, e.st.applied_force_n);
        ++statuses_;
      } else {
        force_.on_command(e.command_n);
        ++commands_;
      }
      if (const auto u = force_.at(e.t_s))
        est.on_force(e.t_s, *u);
      else
        est.on_force_lost(e.t_s);
    }
  }

  /// End of tick t_s: drops the applied events, tells `est` when the driver went silent, logs
  /// a switch of the prediction.
  void end_tick(double t_s, Est& est) {
    events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(next_));
    next_ = 0;
    if (cmd_sub_ && !force_.at(t_s)) est.on_force_lost(t_s);
    const bool model = est.filter().model_active();
    if (model) ++model_ticks_;
    if (model == model_logged_) return;
    model_logged_ = model;
    if (model) {
      ctx_.log->info("applied force known (t = {:.3f} s): vehicle-model prediction", t_s);
    } else {
      ctx_.log->warn(
          "applied force unknown (t = {:.3f} s: no uuv/thruster_status for {:.3g} s, or no force "
          "for {:.3g} s): constant-acceleration prediction",
          t_s, cfg_.force.status_timeout_s, cfg_.kalman.model.force_timeout_s);
    }
  }

  void report(service::Report& rep, const Est& est) const {
    const vehicle::DepthFilter& f = est.filter();
    rep["prediction"] = f.params().model.enabled ? "model" : "constant-acceleration";
    rep["model_entries"] = f.model_entries();
    rep["model_exits"] = f.model_exits();
    rep["model_ticks"] = model_ticks_;
    rep["force_commands"] = commands_;
    rep["force_statuses"] = statuses_;
    if (cmd_sub_) cmd_in_.report(rep);
  }
  std::uint64_t model_ticks() const { return model_ticks_; }
  std::uint64_t commands() const { return commands_; }
  std::uint64_t statuses() const { return statuses_; }

 private:
  struct Event {
    double t_s;
    bool status;
    stack::ThrusterStatusSample st;
    double command_n;
  };
  double received(const dds::SampleMeta& m) const {
    return 1e-9 *
           static_cast<double>(service::realtime_guard_now(m, service::wall_ns()) - wall_at_start_);
  }

  service::Context& ctx_;
  const SensorConfig& cfg_;
  vehicle::AppliedForce force_;
  service::CommandInput cmd_in_;
  std::optional<dds::Subscriber<msg::ThrustCommand>> cmd_sub_;
  std::optional<dds::Subscriber<msg::ThrusterStatus>> status_sub_;
  std::vector<msg::ThrustCommand> cmd_buf_;
  std::vector<msg::ThrusterStatus> status_buf_;
  std::vector<dds::SampleMeta> meta_;
  std::vector<Event> events_;  ///< sorted by reception time from next_ on
  std::size_t next_ = 0;
  std::int64_t wall_at_start_ = 0;
  std::uint64_t commands_ = 0, statuses_ = 0, model_ticks_ = 0;
  bool model_logged_ = false;
};

}  // namespace uuv::depth_sensor

// uuv_depth_sensor — the vehicle's depth state publisher: replaces uuv_plant_simulator's
// sensor side on the vehicle (docs/hardware-in-the-loop.md, docs/services.md).
//
// Pipeline: pressure source (--backend serial | file, sources.hpp) -> range check ->
// z = (p - p_surface) / (rho g) (uuv/vehicle/pressure.hpp) -> Kalman filter
// (uuv/vehicle/depth_filter.hpp) -> uuv/vehicle_state on the
// nominal grid at the control rate, exactly like the simulator publishes it: same topic and
// QoS class, deadline = deadline_periods x period (EndpointOptions::deadline), state k
// stamped t0 + k x period (t0 = wall clock at start), step_k = k, seq = k + 1; between
// readings the filter predicts to the tick time. Realtime clock only (--clock lockstep is
// refused: a real sensor cannot be stepped).
//
// Prediction (kalman.prediction, sensor_config.hpp): `model` (default) predicts with the
// vehicle file's model [Eq. 88] and the force the thrusters apply (force_input.hpp: from
// uuv/thrust_command and uuv/thruster_status), constant acceleration while that is unknown;
// `constant-acceleration`, and --backend file (a recording did not feel the live thrust), never
// subscribe.
//
// Validity (a state is published only while the depth is valid):
//  - out of range: a reading outside [sensor.min_pressure, sensor.max_pressure] (or not
//    finite) makes the depth invalid at once;
//  - dropout: no valid reading for sensor.dropout_timeout seconds;
//  - start-up: no reading yet.
// While invalid NO state is published, so the controller's FAILSAFE_NO_STATE (0 N) and the
// driver's neutral take over; each episode is logged once (warn) and counted. The depth is
// valid again after sensor.recover_readings consecutive in-range readings: the filter is
// re-initialised at the first of them (v = a = 0 with the initial sigmas) and updated with
// the others. The grid index k keeps counting while invalid (stamps stay on the grid; the
// skipped states simply do not exist).
//
// Outputs, written on every exit path (SIGINT/SIGTERM, --duration, --exit-at-end):
//  --trace CSV `k,stamp_ns,t_s,z,v,a` (%.17g) one row per published state; t_s = the
//    source's time of the tick (file: recording time of the CSV, serial: run time).
//  --report (service::Report): states, readings, dropped (garbled lines), out_of_range,
//    dropouts, invalid_events, invalid_ticks, overruns, rejected_states (estimates not
//    published: non-finite or outside the vehicle's envelope, uuv::guard),
//    deadline_missed_offered, backend. A one-line summary log with the same numbers.
// The estimator (validity, filter, output gate) is vehicle::DepthEstimator, the tick grid and
// the start-up checks are in uuv/vehicle/stepping.hpp (pure, tested); options and the log
// lines of the estimator's events: sensor_options.hpp, sensor_log.hpp.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "force_input.hpp"
#include "sensor_log.hpp"
#include "sensor_options.hpp"
#include "sources.hpp"
#include "uuv/config/sensor_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/guarded.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/vehicle/applied_force.hpp"
#include "uuv/vehicle/depth_estimator.hpp"
#include "uuv/vehicle/stepping.hpp"

namespace uuv::depth_sensor {
namespace {

using service::Context;
using stack::Nanos;
using Est = vehicle::DepthEstimator;

class DepthSensor {
 public:
  DepthSensor(Context& ctx, const Options& o, const SensorConfig& cfg)
      : ctx_(ctx),
        o_(o),
        cfg_(cfg),
        est_({cfg.pressure, filter_params(cfg, ctx), cfg.dropout_timeout_s, cfg.recover_readings},
             ctx.vehicle),
        participant_(service::participant_options(ctx)),
        state_pub_(participant_, service::periodic_endpoint(ctx, dds::Role::kWriter)),
        forces_(participant_, ctx, cfg_),
        report_(ctx) {
    report_.count_offered(state_pub_);
  }

  bool open_outputs() {
    if (o_.trace_file.empty()) return true;
    trace_ = std::fopen(o_.trace_file.c_str(), "w");
    if (trace_ == nullptr) {
      std::fprintf(stderr, "%s: --trace %s: cannot be written\n", ctx_.name.c_str(),
                   o_.trace_file.c_str());
      return false;
    }
    std::setvbuf(trace_, nullptr, _IOFBF, 1 << 20);
    std::fputs("k,stamp_ns,t_s,z,v,a\n", trace_);
    return true;
  }

  int run(std::unique_ptr<PressureSource> src, SteadyClock::time_point start) {
    src_ = std::move(src);
    const Nanos start_wall = service::wall_ns();
    ctx_.log->info(
        "{} backend, {:.6g} Hz, deadline {:.1f} ms, rho {:.6g} kg/m^3, g {:.6g} m/s^2, "
        "p_surface {:.6g} Pa, range [{:.6g}, {:.6g}] Pa, dropout {:.3g} s, vehicle '{}' on "
        "domain {}; no state until {} valid reading(s)",
        src_->name(), ctx_.rate_hz, 1e-6 * static_cast<double>(ctx_.deadline_ns()),
        cfg_.pressure.density_kg_m3, cfg_.pressure.gravity_mps2, cfg_.pressure.surface_pressure_pa,
        cfg_.pressure.min_pa, cfg_.pressure.max_pa, cfg_.dropout_timeout_s, ctx_.vehicle_id,
        ctx_.domain_id, cfg_.recover_readings);
    forces_.describe(est_);
    // Run time of a wall-clock (DDS reception) stamp: the readings' time base.
    forces_.set_start(service::wall_ns() -
                      std::chrono::nanoseconds(SteadyClock::now() - start).count());
    const std::optional<std::uint64_t> ticks_limit =
        vehicle::step_limit(o_.duration_s, ctx_.rate_hz);
    std::vector<Reading> readings;
    readings.reserve(256);
    for (std::uint64_t k = 0;; ++k) {
      src_->wait(start + std::chrono::nanoseconds(grid_.due(k)), readings);
      forces_.take();
      if (dds::shutdown_requested()) break;
      // Late by more than a period: skip to the current grid point (vehicle::SensorGrid).
      k = grid_.reached(k, std::chrono::nanoseconds(SteadyClock::now() - start).count());
      const double t_s = static_cast<double>(k) / ctx_.rate_hz;
      // Readings and force changes up to the tick time, in time order (each batch is time
      // ordered); later ones (this loop ran late) wait for the next tick, so that the state
      // of tick k is the estimate AT its time, never ahead of its stamp.
      std::size_t n = 0;
      for (; n < readings.size() && readings[n].t_s <= t_s; ++n) {
        forces_.apply_until(readings[n].t_s, est_);
        events_.log(est_.on_reading(readings[n].t_s, readings[n].pressure_pa), est_,
                    readings[n].t_s);
      }
      forces_.apply_until(t_s, est_);
      readings.erase(readings.begin(), readings.begin() + static_cast<std::ptrdiff_t>(n));
      forces_.end_tick(t_s, est_);  // also: the driver went silent, the prediction's log line
      if (const auto s = est_.tick(k, t_s, start_wall + static_cast<Nanos>(k) * ctx_.period_ns)) {
        publish(*s, t_s);
      } else {
        events_.log(est_.event(), est_, t_s);
      }
      if (ticks_limit && k >= *ticks_limit) break;
      if (o_.exit_at_end && src_->finished() && est_.invalid() != Est::Invalid::kNone &&
          est_.invalid() != Est::Invalid::kStartup) {
        ctx_.log->info("end of the recording: exiting (--exit-at-end)");
        break;
      }
    }
    finish();
    return 0;
  }

 private:
  void publish(const stack::StateSample& s, double t_s) {
    if (!state_pub_.write(dds::to_msg(s, ctx_.vehicle_id))) {
      ctx_.log->warn("VehicleState {} was not written", s.step_k);
    }
    ++states_;
    if (trace_ != nullptr) {
      std::fprintf(trace_, "%llu,%lld,%.17g,%.17g,%.17g,%.17g\n",
                   static_cast<unsigned long long>(s.step_k), static_cast<long long>(s.stamp_ns),
                   src_->source_time(t_s), s.depth_m, s.velocity_mps, s.accel_mps2);
    }
  }

  void finish() {
    if (trace_ != nullptr) std::fclose(trace_);
    trace_ = nullptr;
    report_.stop_clock();
    report_["states"] = states_;
    report_["readings"] = est_.readings();
    report_["dropped"] = src_ ? src_->dropped() : 0;
    report_["out_of_range"] = est_.out_of_range();
    report_["dropouts"] = est_.dropouts();
    report_["invalid_events"] = est_.invalid_events();
    report_["invalid_ticks"] = est_.invalid_ticks();
    report_["overruns"] = grid_.overruns();
    report_["rejected_states"] = est_.rejected_states();
    report_["backend"] = src_ ? src_->name() : "";
    forces_.report(report_, est_);
    const vehicle::DepthFilter& f = est_.filter();
    report_.write(ctx_.report_file, *ctx_.log);
    ctx_.log->info(
        "summary: {} states, {} readings, {} dropped, {} out of range, {} dropouts, {} "
        "invalid episodes ({} ticks), {} rejected estimates, overruns {}, deadline "
        "missed offered {}; model prediction on {} of the ticks ({} entries, {} exits; {} "
        "commands, "
        "{} statuses)",
        states_, est_.readings(), src_ ? src_->dropped() : 0, est_.out_of_range(), est_.dropouts(),
        est_.invalid_events(), est_.invalid_ticks(), est_.rejected_states(), grid_.overruns(),
        state_pub_.offered_deadline_missed(), forces_.model_ticks(), f.model_entries(),
        f.model_exits(), forces_.commands(), forces_.statuses());
  }

  Context& ctx_;
  Options o_;
  SensorConfig cfg_;
  Est est_;
  dds::Participant participant_;
  dds::Publisher<msg::VehicleState> state_pub_;
  ForceInput forces_;
  service::Report report_;
  EventLog events_{*ctx_.log, cfg_};
  std::unique_ptr<PressureSource> src_;
  std::FILE* trace_ = nullptr;
  vehicle::SensorGrid grid_{ctx_.period_ns};
  std::uint64_t states_ = 0;
};

}  // namespace
}  // namespace uuv::depth_sensor

int main(int argc, char** argv) {
  using namespace uuv;
  depth_sensor::Options o;
  return service::run(
      argc, argv, "depth_sensor", [&](CLI::App& app) { depth_sensor::add_options(app, o); },
      [&](service::Context& ctx) -> int {
        const std::string bad =
            vehicle::check_sensor_options(o, ctx.clock != service::Clock::Realtime,
                                          io::is_supported_baud(o.baud), io::supported_bauds());
        if (!bad.empty()) {
          std::fprintf(stderr, "%s: %s\n", ctx.name.c_str(), bad.c_str());
          return 2;
        }
        config::SensorConfig cfg =
            o.sensor_config.empty()
                ? config::SensorConfig{}
                : config::load_sensor_config(o.sensor_config);  // ConfigError -> 2
        if (o.backend == "file" && cfg.kalman.model.enabled) {
          // A recorded dive did not feel the live thrust on the bus: no force input.
          cfg.kalman.model.enabled = false;
          ctx.log->info(
              "file backend: the recording does not respond to the live thrust, so the "
              "filter predicts with constant acceleration (kalman.prediction: model ignored)");
        }
        depth_sensor::DepthSensor sensor(ctx, o, cfg);
        if (!sensor.open_outputs()) return 2;
        const auto start = depth_sensor::SteadyClock::now();
        auto src = depth_sensor::open_source(o, start, ctx.log);  // file: ConfigError -> exit 2
        if (!src) return 1;
        return sensor.run(std::move(src), start);
      },
      service::kReportOption);
}

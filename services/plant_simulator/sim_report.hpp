// The simulator's exit outputs, written by ~Simulator on every exit path: the --report fields
// (service::Report: steps, sim_time_s, latency_us, deadline_missed_offered/requested,
// neutral_events/steps, saturated_steps, commands, stalls, armed, overruns, model,
// rejected_inputs; tests/ and bench/ read these keys) and the one-line summary log.
#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <optional>
#include <string>

#include "latency.hpp"
#include "sim_options.hpp"
#include "uuv/service/rate.hpp"
#include "uuv/service/report.hpp"
#include "uuv/vehicle/sim_vehicle.hpp"

namespace uuv::sim {

/// What the service counted besides the vehicle's own counters.
struct RunCounts {
  std::uint64_t commands = 0;
  std::uint64_t stalls = 0;
  std::uint64_t overruns = 0;
};

inline void write_outputs(service::Report& rep, spdlog::logger& log, const std::string& path,
                          const vehicle::SimVehicle& veh, double rate_hz,
                          const AnswerLatency& latency, const RunCounts& c,
                          const std::string& model, const StepTimes* steps = nullptr) {
  const vehicle::ContractCounters& n = veh.thrust().contract().counters();
  rep.stop_clock();
  rep["steps"] = veh.k();
  rep["sim_time_s"] = static_cast<double>(veh.k()) / rate_hz;
  rep["latency_us"] = latency.to_json();
  if (steps != nullptr) {
    rep["step_us"] = steps->step_json();
    rep["state_write_us"] = steps->write_json();
  }
  rep["neutral_events"] = n.neutral_events;
  rep["neutral_steps"] = veh.neutral_steps();
  rep["saturated_steps"] = n.saturated_ticks;
  rep["commands"] = c.commands;
  rep["stalls"] = c.stalls;
  rep["armed"] = veh.thrust().contract().armed();
  rep["overruns"] = c.overruns;
  rep["model"] = model;
  const guard::Counters& rej =
      veh.thrust().intake().counters();  // reported by service::ThrustInput
  rep.write(path, log);
  const nlohmann::json shared = rep.to_json();
  log.info(
      "summary: {} steps, latency p50 {:.0f} us p99 {:.0f} us max {:.0f} us ({} samples), "
      "neutral events {} ({} steps), stalls {}, overruns {}, rejected commands {}, deadline "
      "missed offered {} / requested {}",
      veh.k(), latency.percentile(0.50), latency.percentile(0.99), latency.max_us(),
      latency.count(), n.neutral_events, veh.neutral_steps(), c.stalls, c.overruns, rej.total(),
      shared["deadline_missed_offered"].get<std::uint64_t>(),
      shared["deadline_missed_requested"].get<std::uint64_t>());
}

/// The start line: clock, plant, rate, vehicle, run length, arming.
inline void log_start(const service::Context& ctx, const Options& o,
                      const std::optional<std::uint64_t>& limit) {
  ctx.log->info("{}: {} plant, {:.6g} Hz, vehicle '{}' on domain {}, {}; arming: {}",
                to_string(ctx.clock), o.plant.model, ctx.rate_hz, ctx.vehicle_id, ctx.domain_id,
                limit ? fmt::format("{} steps", *limit) : std::string("until stopped"),
                o.arming.arm
                    ? fmt::format("neutral for {:.3g} s, then armed", o.arming.arm_delay_s)
                    : std::string("never armed (no --arm): neutral thrust for the whole run"));
}

/// Lockstep: nobody answered state 0 within --startup-timeout (the service exits 1).
inline void log_startup_timeout(spdlog::logger& log, double timeout_s,
                                const std::string& vehicle_id, std::uint32_t domain) {
  log.error(
      "no thrust command answered state 0 within {:.3g} s (--startup-timeout): is a controller "
      "running with --clock lockstep, --vehicle-id {} on domain {}?",
      timeout_s, vehicle_id, domain);
}

/// Lockstep stall detector verdict for the command of step k (Fail: the service exits 1).
inline void log_stall(spdlog::logger& log, bool fail, std::uint64_t k, double stalled_s,
                      double timeout_s) {
  if (fail)
    log.error(
        "stalled: no thrust command for step {} within {:.3g} s (--step-timeout); a lockstep run "
        "never "
        "substitutes a step",
        k, timeout_s);
  else
    log.warn("stall: waiting {:.1f} s for the thrust command of step {}", stalled_s, k);
}

/// Lockstep stall check: logs a warning or the failure; true when the run must stop (exit 1).
inline bool stalled(spdlog::logger& log, service::StallDetector& stall, stack::Nanos now,
                    std::uint64_t k, double timeout_s) {
  const auto v = stall.check(now);
  if (v != service::StallDetector::Verdict::Ok)
    log_stall(log, v == service::StallDetector::Verdict::Fail, k,
              stack::to_s(stall.stalled_for(now)), timeout_s);
  return v == service::StallDetector::Verdict::Fail;
}

}  // namespace uuv::sim

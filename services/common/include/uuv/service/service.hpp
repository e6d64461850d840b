// The common shell of every service: command line (CLI11), vehicle file, logging (spdlog),
// clean shutdown on SIGINT/SIGTERM. The rest of the runtime: clock.hpp (stack clock),
// rate.hpp (periodic loop, stall detector), endpoints.hpp (periodic QoS rule, dispatch),
// report.hpp (JSON report); runtime.hpp includes them all.
//
//   int main(int argc, char** argv) {
//     MyArgs a;
//     return uuv::service::run(argc, argv, "controller",
//         [&](CLI::App& app) { app.add_option("--foo", a.foo); },
//         [&](uuv::service::Context& ctx) { ...; return 0; });
//   }
// Exit codes: 0 done, 1 runtime failure (e.g. DDS could not start), 2 bad command line or
// configuration (the message names the option or file:line: key).
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "uuv/core/params.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/service/rate.hpp"
#include "uuv/service/report.hpp"
#include "uuv/stack/stack.hpp"  // the plain types and cores every service shell uses

namespace uuv::service {

struct Context {
  std::string name;
  std::uint32_t domain_id = 0;
  std::string vehicle_id = "uuv";
  std::string vehicle_file;
  std::string profiles_file;
  Clock clock = Clock::Realtime;
  double rate_hz = 100.0;
  Nanos period_ns = 10'000'000;
  double deadline_periods = 2.5;  ///< deadline of the periodic streams = this x period
  std::string security_dir;       ///< --security: DDS-Security keystore (empty: $UUV_SECURITY)
  std::string identity;  ///< --identity: identity in it (empty: $UUV_SECURITY_IDENTITY, name)
  int ownership_strength = -1;  ///< --ownership-strength (-1: $UUV_OWNERSHIP_STRENGTH, 0)
  core::VehicleParams vehicle;
  std::shared_ptr<spdlog::logger> log;
  Nanos started_mono_ns = 0;      ///< mono_ns() when run() started (reports' duration_s)
  std::string report_file;        ///< --report FILE (kReportOption): the JSON report, "" = none
  bool listener_dispatch = true;  ///< --dispatch listener|loop (kDispatchOption), see endpoints.hpp

  bool lockstep() const { return clock == Clock::Lockstep; }

  Nanos deadline_ns() const {
    return static_cast<Nanos>(deadline_periods * static_cast<double>(period_ns));
  }
};

using AddOptions = std::function<void(CLI::App&)>;
using Body = std::function<int(Context&)>;

/// Options of the runtime a service may ask for (run()'s `extra`, a bit set):
///  - kReportOption: --report FILE -> ctx.report_file (service::Report::write);
///  - kDispatchOption: --dispatch listener|loop -> ctx.listener_dispatch (service::dispatch).
enum RuntimeOption : unsigned { kReportOption = 1u, kDispatchOption = 2u };

/// Parses the common options (--domain, --vehicle-id, --vehicle, --profiles, --clock, --rate,
/// --deadline-periods, --log-level, --rt-priority, and those of `extra`) plus the service's
/// own, loads the vehicle file, sets up logging and the shutdown handlers, and runs `body`.
/// Exceptions become exit code 1.
int run(int argc, char** argv, const std::string& name, const AddOptions& add, const Body& body,
        unsigned extra = 0);

/// Signal handling (SIGINT/SIGTERM, installed by run()): true once a shutdown was requested.
bool stop_requested() noexcept;
/// Requests the shutdown from normal code (same effect as a signal).
void request_stop() noexcept;
/// Blocks until a shutdown is requested or `timeout` passed; returns stop_requested().
bool wait_stop(std::chrono::milliseconds timeout) noexcept;

}  // namespace uuv::service

#include "uuv/service/service.hpp"

#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdio>

#include "uuv/config/default_files.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/service/realtime.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv::service {

bool stop_requested() noexcept { return dds::shutdown_requested(); }
void request_stop() noexcept { dds::request_shutdown(); }
bool wait_stop(std::chrono::milliseconds timeout) noexcept {
  return dds::wait_for_shutdown(timeout);
}

dds::ParticipantOptions participant_options(const Context& ctx) {
  dds::ParticipantOptions o{ctx.domain_id, ctx.profiles_file, std::string(dds::kParticipantProfile),
                            ctx.name};
  o.security_dir = ctx.security_dir;
  o.identity = ctx.identity;
  o.ownership_strength = ctx.ownership_strength;
  return o;
}

int run(int argc, char** argv, const std::string& name, const AddOptions& add, const Body& body,
        unsigned extra) {
  Context ctx;
  ctx.name = name;
  ctx.started_mono_ns = mono_ns();
  std::string clock = "realtime", level = "info";
  int rt_priority = 0;
  CLI::App app{"uuv " + name};
  if ((extra & kReportOption) != 0u)
    app.add_option("--report", ctx.report_file, "JSON report (service::Report), written at exit");
  std::string dispatch = "listener";
  if ((extra & kDispatchOption) != 0u)
    app.add_option(
           "--dispatch", dispatch,
           "handle samples in the readers' DDS listeners (default: one thread hand-off less) "
           "or in the main loop")
        ->check(CLI::IsMember({"listener", "loop"}));
  app.add_option("--domain", ctx.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--vehicle-id", ctx.vehicle_id, "vehicle id (the DDS instance key)");
  app.add_option("--vehicle", ctx.vehicle_file, "vehicle YAML file")->check(CLI::ExistingFile);
  app.add_option("--profiles", ctx.profiles_file, "Fast DDS XML profiles file")
      ->check(CLI::ExistingFile);
  app.add_option("--clock", clock, "realtime | lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--rate", ctx.rate_hz, "control rate [Hz]")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--deadline-periods", ctx.deadline_periods,
                 "deadline of the periodic topics in control periods")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--log-level", level, "trace | debug | info | warn | error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the service and its DDS threads, 1..99 (0 = normal "
                 "scheduling); needs root or CAP_SYS_NICE, otherwise a warning")
      ->check(CLI::Range(0, 99));
  app.add_option("--security", ctx.security_dir,
                 "DDS-Security keystore made by uuv_keys (default: $UUV_SECURITY; none: open)")
      ->check(CLI::ExistingDirectory);
  app.add_option(
      "--identity", ctx.identity,
      "identity in the keystore (default: $UUV_SECURITY_IDENTITY, else the service name)");
  app.add_option("--ownership-strength", ctx.ownership_strength,
                 "ownership strength of its uuv/thrust_command writers (default: "
                 "$UUV_OWNERSHIP_STRENGTH, else 0)")
      ->check(CLI::Range(0, 1000000));
  if (add) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  // Defaults relative to the running executable: <exe_dir>/../share/uuv
  // (uuv/config/default_files.hpp).
  if (std::string why;
      !config::resolve_default(ctx.vehicle_file, "vehicles/seamor.yaml", "--vehicle", why) ||
      !config::resolve_default(ctx.profiles_file, "dds/profiles.xml", "--profiles", why)) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), why.c_str());
    return 2;
  }
  ctx.clock = clock == "lockstep" ? Clock::Lockstep : Clock::Realtime;
  ctx.listener_dispatch = dispatch == "listener";
  ctx.period_ns = static_cast<Nanos>(1e9 / ctx.rate_hz + 0.5);
  ctx.log = spdlog::stderr_color_mt(name);
  ctx.log->set_pattern("[%H:%M:%S.%e] [" + name + "] [%^%l%$] %v");
  ctx.log->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(ctx.log);
  if (!dds::is_valid_vehicle_id(ctx.vehicle_id)) {
    std::fprintf(stderr, "%s: --vehicle-id '%s' must be 1..%zu characters\n", name.c_str(),
                 ctx.vehicle_id.c_str(), dds::kMaxVehicleIdLength);
    return 2;
  }
  try {
    ctx.vehicle = config::load_vehicle(ctx.vehicle_file);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  }
  if (rt_priority > 0) {
    // Before the body creates its participant: the DDS threads inherit the policy.
    if (const std::string why = apply_realtime(rt_priority); why.empty())
      ctx.log->info("real-time scheduling: SCHED_FIFO priority {}", rt_priority);
    else
      ctx.log->warn("--rt-priority {}: {}; running with normal scheduling", rt_priority, why);
  }
  try {
    dds::install_shutdown_handlers();
    // A parent may have started us with SIGINT/SIGTERM blocked (tests/e2e/e2e_vehicle.py
    // depth_sensor_start_stop does, to signal us at any moment from the exec on): unblock
    // them, so a pending or later signal always reaches the handler (clean exit, outputs
    // written) instead of staying blocked for good. Every service, not only the sensor.
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_UNBLOCK, &stop, nullptr);
    return body(ctx);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    ctx.log->critical("{}", e.what());
    return 1;
  }
}

}  // namespace uuv::service

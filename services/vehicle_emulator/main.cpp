// uuv_vehicle_emulator — the vehicle's devices in place of the water, for hardware-in-the-loop
// runs of the unchanged vehicle side (thruster driver with --backend serial and arming, depth
// sensor with --backend serial and its Kalman filter, controller). No DDS: the emulator only
// talks through two pseudo-terminals (pty_device.hpp), like the vehicle's microcontrollers:
//
//   ESC bridge   <- $PWM sentences of uuv_thruster_driver --backend serial --device ESC
//                   pulse widths -> forces through the driver config's thrust curve and
//                   thruster table (vehicle::EscBridgeEmulation); neutral after --esc-timeout
//                   of silence (a killed driver, a pulled cable), like a real ESC.
//   pressure     -> $PRS sentences for uuv_depth_sensor --backend serial --device SENSOR
//                   from the plant's depth through the sensor model of uuv::ident (noise,
//                   quantisation) at --sensor-rate with --sensor-latency
//                   (vehicle::PressureEmulation), with the fluid of --sensor-config.
//   plant        the same plant as uuv_plant_simulator (vehicle::make_plant: depth-plane
//                Eq. 88 or 6-DOF, the vehicle file's water surface), integrated with RK4 at
//                --step-rate on the monotonic clock (zero-order hold of the ESC force).
//
// Prints "esc_bridge: PATH" and "pressure_sensor: PATH" on stdout once the devices exist
// (also the --esc-link / --sensor-link symlinks). Options as `uuv_vehicle_emulator --help`;
// of the common service options --vehicle, --log-level and --rt-priority apply (the emulator
// has no DDS participant; it takes --domain etc. so a launch file can pass the usual set).
// Outputs: --pwm-log CSV (every valid $PWM sentence as it arrived: the driver's output log),
// --trace CSV (every plant step), a summary line at exit. Exit 0 on SIGINT/SIGTERM or after
// --duration; 2 for bad options or config files (the message names the option / FILE:LINE).
#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "pty_device.hpp"
#include "uuv/config/default_files.hpp"
#include "uuv/config/driver_config.hpp"
#include "uuv/config/sensor_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/ident/sensor.hpp"
#include "uuv/service/service.hpp"
#include "uuv/vehicle/esc_bridge_emulation.hpp"
#include "uuv/vehicle/sim_vehicle.hpp"

namespace uuv::emulator {
namespace {

using SteadyClock = std::chrono::steady_clock;

struct Options {
  std::string driver_config, sensor_config;
  std::string esc_link, sensor_link, ptmx = "/dev/ptmx";
  double esc_timeout_s = 0.1;  ///< the bridge's neutral-on-silence (line_protocol.hpp: ~100 ms)
  double step_rate_hz = 1000.0;
  ident::SensorModel sensor;
  double temperature_c = 12.0;
  vehicle::PlantOptions plant;
  double duration_s = 0;
  std::string pwm_log, trace;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--driver-config", o.driver_config,
                 "the thruster driver's YAML (thrust curve, thruster table) "
                 "[default: " +
                     config::default_file_hint("vehicle/driver.yaml") + "]")
      ->check(CLI::ExistingFile);
  app.add_option("--sensor-config", o.sensor_config,
                 "the depth sensor's YAML (fluid: density, gravity, surface pressure) "
                 "[default: " +
                     config::default_file_hint("vehicle/depth_sensor.yaml") + "]")
      ->check(CLI::ExistingFile);
  app.add_option("--esc-link", o.esc_link, "symlink to the ESC bridge's pty (e.g. /tmp/uuv-esc)");
  app.add_option("--sensor-link", o.sensor_link, "symlink to the pressure sensor's pty");
  app.add_option("--ptmx", o.ptmx,
                 "pty multiplexer to open (the slaves are the pts/N next to it; containers: the "
                 "host's /dev/ptmx mapped in, with the host's /dev/pts mounted)");
  app.add_option("--esc-timeout", o.esc_timeout_s,
                 "silence on the ESC line -> neutral after this long [s] (a real bridge: ~0.1 s; "
                 "shorter than the driver's tick jitter makes spurious neutral pulses)")
      ->check(CLI::PositiveNumber);
  app.add_option("--step-rate", o.step_rate_hz, "plant integration rate [Hz]")
      ->check(CLI::Range(10.0, 10000.0));
  app.add_option("--sensor-rate", o.sensor.rate_hz, "pressure readings per second [Hz]")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--sensor-noise", o.sensor.noise_sigma_m, "white noise of a reading, sigma [m]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--sensor-quantisation", o.sensor.quantisation_m,
                 "resolution of a reading [m] (0: none)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--sensor-latency", o.sensor.latency_s,
                 "sampling instant -> sentence on the line [s]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--sensor-seed", o.sensor.seed, "noise seed (same seed, same noise)");
  app.add_option("--water-temperature", o.temperature_c, "temperature field of $PRS [deg C]")
      ->check(CLI::Range(-5.0, 40.0));
  app.add_option("--model", o.plant.model, "plant: depth | six-dof")
      ->check(CLI::IsMember({"depth", "six-dof"}));
  app.add_option("--uncertainty", o.plant.uncertainty,
                 "plant variation fraction of a and b (depth model)")
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--disturbance", o.plant.disturbance, "disturbance amplitude D [N]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--start-depth", o.plant.start_depth_m, "initial depth [m]")
      ->check(CLI::Range(-10.0, 1000.0));
  app.add_option("--duration", o.duration_s, "run length [s]; 0 = until stopped")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pwm-log", o.pwm_log,
                 "CSV of every valid $PWM sentence: t_s,wall_ns,seq,heave_n,us_1..us_n");
  app.add_option("--trace", o.trace,
                 "CSV of every plant step: k,t_s,z,v,u,neutral,timed_out,age_s");
}

long long wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

class CsvFile {
 public:
  bool open(const std::string& path, const std::string& header) {
    if (path.empty()) return true;
    f_ = std::fopen(path.c_str(), "w");
    if (f_ == nullptr) return false;
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
    std::fputs(header.c_str(), f_);
    return true;
  }
  std::FILE* get() const { return f_; }
  void flush() {
    if (f_ != nullptr) std::fflush(f_);
  }
  ~CsvFile() {
    if (f_ != nullptr) std::fclose(f_);
  }

 private:
  std::FILE* f_ = nullptr;
};

int run(service::Context& ctx, Options o) {
  std::string why;
  if (!config::resolve_default(o.driver_config, "vehicle/driver.yaml", "--driver-config", why) ||
      !config::resolve_default(o.sensor_config, "vehicle/depth_sensor.yaml", "--sensor-config",
                               why)) {
    std::fprintf(stderr, "vehicle_emulator: %s\n", why.c_str());
    return 2;
  }
  if (std::string bad = o.sensor.validate(); !bad.empty()) {
    // uuv::ident names its fields; say the option instead.
    for (const auto& [field, option] :
         {std::pair<std::string, std::string>{"sensor.noise_sigma", "--sensor-noise"},
          {"sensor.quantisation", "--sensor-quantisation"},
          {"sensor.rate", "--sensor-rate"},
          {"sensor.latency", "--sensor-latency"}}) {
      for (auto at = bad.find(field); at != std::string::npos; at = bad.find(field))
        bad.replace(at, field.size(), option);
    }
    std::fprintf(stderr, "vehicle_emulator: %s\n", bad.c_str());
    return 2;
  }
  // Config errors (FILE:LINE: KEY: message) are reported by service::run (exit 2).
  const config::DriverConfig dc = config::load_driver_config(o.driver_config);
  const config::SensorConfig sc = config::load_sensor_config(o.sensor_config);
  vehicle::EscBridgeParams ep;
  ep.curve = dc.curve;
  ep.thrusters = dc.thrusters;
  ep.timeout_s = o.esc_timeout_s;
  vehicle::PressureEmulationParams pp;
  pp.fluid = sc.pressure;
  pp.rate_hz = o.sensor.rate_hz;
  pp.latency_s = o.sensor.latency_s;
  pp.temperature_c = o.temperature_c;
  std::unique_ptr<vehicle::SimPlant> plant;
  try {
    const config::VehicleFile vf = config::load_vehicle_file(ctx.vehicle_file);
    plant = vehicle::make_plant(vf.params, vf.rigid_body, vf.surface, o.plant,
                                [&](const std::string& line) { ctx.log->info("{}", line); });
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "vehicle_emulator: %s\n", e.what());
    return 2;
  }
  vehicle::EscBridgeEmulation esc(ep);
  ident::DepthSensor sensor(o.sensor);
  vehicle::PressureEmulation prs(pp, [&](double z) { return sensor.measure(z); });

  CsvFile pwm_log, trace;
  std::string pwm_header = "t_s,wall_ns,seq,heave_n";
  for (std::size_t i = 0; i < dc.thrusters.size(); ++i) pwm_header += ",us_" + dc.thrusters[i].name;
  if (!pwm_log.open(o.pwm_log, pwm_header + "\n")) {
    std::fprintf(stderr, "vehicle_emulator: --pwm-log %s: %s\n", o.pwm_log.c_str(),
                 std::strerror(errno));
    return 2;
  }
  if (!trace.open(o.trace, "k,t_s,z,v,u,neutral,timed_out,age_s\n")) {
    std::fprintf(stderr, "vehicle_emulator: --trace %s: %s\n", o.trace.c_str(),
                 std::strerror(errno));
    return 2;
  }

  std::optional<PtyDevice> esc_pty, prs_pty;
  try {
    esc_pty.emplace("ESC bridge", o.esc_link, o.ptmx);
    prs_pty.emplace("pressure sensor", o.sensor_link, o.ptmx);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "vehicle_emulator: %s\n", e.what());
    return 1;
  }
  const auto shown = [](const PtyDevice& d) {
    return d.link().empty() ? d.path() : d.link() + " -> " + d.path();
  };
  std::printf("esc_bridge: %s\npressure_sensor: %s\n", esc_pty->path().c_str(),
              prs_pty->path().c_str());
  std::fflush(stdout);
  ctx.log->info(
      "ESC bridge on {} ({} thruster(s) from {}, neutral after {:.0f} ms of silence); pressure "
      "sensor on {} ({:.4g} Hz, noise {:.2g} m, quantisation {:.2g} m, latency {:.3g} s, seed {}); "
      "plant {} at {:.6g} Hz",
      shown(*esc_pty), dc.thrusters.size(), o.driver_config, 1e3 * ep.timeout_s, shown(*prs_pty),
      pp.rate_hz, o.sensor.noise_sigma_m, o.sensor.quantisation_m, pp.latency_s, o.sensor.seed,
      o.plant.model, o.step_rate_hz);

  const double dt = 1.0 / o.step_rate_hz;
  const auto period =
      std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(dt));
  const auto start = SteadyClock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(SteadyClock::now() - start).count();
  };
  const std::uint64_t limit =
      o.duration_s > 0
          ? static_cast<std::uint64_t>(std::floor(o.duration_s * o.step_rate_hz + 1e-9))
          : 0;
  std::uint64_t k = 0;
  std::uint64_t sentences = 0;
  std::uint64_t dropped = 0;
  std::uint64_t overruns = 0;
  std::uint64_t neutral_steps = 0;
  bool was_timed_out = false;
  double max_depth = plant->depth_m();
  char buf[1024];
  prs.on_truth(0.0, plant->depth_m());
  for (; !dds::shutdown_requested() && (limit == 0 || k < limit); ++k) {
    const auto due = start + period * static_cast<long long>(k + 1);
    // Between steps: read the ESC line as it arrives (sentences stamped on arrival).
    for (auto now = SteadyClock::now(); now < due; now = SteadyClock::now()) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(due - now).count();
      pollfd p{esc_pty->fd(), POLLIN, 0};
      const timespec ts{0, static_cast<long>(std::min<long long>(left, 100'000) * 1000)};
      if (::ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & POLLIN) != 0) {
        const ssize_t n = esc_pty->read_some(buf, sizeof buf);
        if (n > 0) {
          const double t = elapsed();
          esc.feed(buf, static_cast<std::size_t>(n), t,
                   [&](const vehicle::proto::PwmFrame& f, double heave) {
                     if (pwm_log.get() == nullptr) return;
                     std::fprintf(pwm_log.get(), "%.6f,%lld,%u,%.6g", t, wall_ns(),
                                  static_cast<unsigned>(f.seq), heave);
                     for (std::size_t i = 0; i < f.count; ++i)
                       std::fprintf(pwm_log.get(), ",%u", f.pulse_us[i]);
                     std::fputc('\n', pwm_log.get());
                   });
        } else if (n == 0) {
          std::this_thread::sleep_for(std::chrono::microseconds(200));  // hang-up: do not spin
        }
      } else if (p.revents & (POLLHUP | POLLERR)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (dds::shutdown_requested()) break;
    }
    if (SteadyClock::now() - due > period * 10) ++overruns;
    const double t_now = elapsed();
    const auto& out = esc.output(t_now);
    if (out.timed_out && !was_timed_out) {
      ctx.log->warn(
          "ESC bridge: no valid $PWM sentence for {:.0f} ms: neutral (step {}, t {:.3f} s)",
          1e3 * (t_now - esc.last_frame_s()), k, t_now);
    } else if (!out.timed_out && was_timed_out) {
      ctx.log->info("ESC bridge: $PWM sentences again (t {:.3f} s)", t_now);
    }
    was_timed_out = out.timed_out;
    if (out.neutral) ++neutral_steps;
    const double tk = static_cast<double>(k) * dt;
    if (trace.get() != nullptr) {
      std::fprintf(trace.get(), "%llu,%.6f,%.9g,%.9g,%.6g,%d,%d,%.6f\n",
                   static_cast<unsigned long long>(k), t_now, plant->depth_m(),
                   plant->velocity_mps(), out.heave_n, out.neutral ? 1 : 0, out.timed_out ? 1 : 0,
                   std::isfinite(esc.last_frame_s()) ? t_now - esc.last_frame_s() : -1.0);
    }
    plant->step(tk, out.heave_n, dt);  // zero-order hold over the step
    max_depth = std::max(max_depth, plant->depth_m());
    prs.on_truth(tk + dt, plant->depth_m());
    prs.release(tk + dt, [&](const vehicle::proto::PressureReading& r) {
      if (prs_pty->write_all(vehicle::proto::encode_pressure(r)))
        ++sentences;
      else
        ++dropped;
    });
  }
  pwm_log.flush();
  trace.flush();
  const auto& c = esc.counters();
  ctx.log->info(
      "summary: {} steps ({:.1f} s), $PWM frames {} (rejected {}, seq gaps {}, silences {}), "
      "neutral steps {}, $PRS sentences {} (dropped {}: nobody reading), max depth {:.3f} m, "
      "overruns {}",
      k, static_cast<double>(k) * dt, c.frames, c.rejected, c.seq_gaps, c.timeouts, neutral_steps,
      sentences, dropped, max_depth, overruns);
  return 0;
}

}  // namespace
}  // namespace uuv::emulator

int main(int argc, char** argv) {
  using namespace uuv;
  emulator::Options o;
  return service::run(
      argc, argv, "vehicle_emulator", [&](CLI::App& app) { emulator::add_options(app, o); },
      [&](service::Context& ctx) { return emulator::run(ctx, o); });
}

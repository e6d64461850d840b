// Command line of uuv_plant_simulator (besides the common service options) and the thruster
// contract it implies: the thruster driver's own arming options (service::add_arming_options,
// vehicle::contract_params), the plant, the run length and the lockstep start-up / stall
// bounds.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "uuv/config/driver_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/service/thrust_input.hpp"
#include "uuv/vehicle/sim_vehicle.hpp"

namespace uuv::sim {

struct Options {
  vehicle::PlantOptions plant;
  double duration_s = 0.0;  ///< 0: until stopped
  std::string trace_file;
  double startup_timeout_s = 30.0, step_timeout_s = 30.0;
  int min_state_readers = 1;
  vehicle::ArmingOptions arming;  ///< --arm, --arm-delay, --command-watchdog (as the driver)
  std::string driver_config;      ///< --driver-config: the driver's allocation table (optional)
  std::string sensor;  ///< --sensor SPEC (uuv/vehicle/sensor_model.hpp); empty = true depth
};

/// --sensor: publish the depth filter's estimate from modelled readings instead of the truth.
inline void apply_sensor(const service::Context& ctx, const Options& o, vehicle::SimVehicle& v) {
  vehicle::DepthSensorModel m;
  if (o.sensor.empty() || !vehicle::parse_sensor_spec(o.sensor, m).empty()) return;
  v.set_sensor(m);
  ctx.log->info("sensor model: {} -> depth filter (as uuv_depth_sensor)", m.describe());
}

/// The contract of the simulated thrusters, built exactly as the driver builds its own
/// (vehicle::contract_params): the vehicle limits, the arming options, the watchdog rule and,
/// with --driver-config, the driver's allocation table (the same status and applied force
/// as the driver with that file). Its clock: the monotonic clock in realtime, simulated
/// time in lockstep. Throws config::ConfigError for a bad --driver-config.
inline vehicle::ContractParams contract_params(const service::Context& ctx, const Options& o) {
  const vehicle::ContractClock clock = ctx.clock == service::Clock::Lockstep
                                           ? vehicle::ContractClock::kSimulated
                                           : vehicle::ContractClock::kWall;
  std::vector<vehicle::ThrusterSpec> thrusters;
  if (!o.driver_config.empty()) thrusters = config::load_driver_config(o.driver_config).thrusters;
  return vehicle::contract_params(ctx.vehicle.limits.low_n, ctx.vehicle.limits.high_n, o.arming,
                                  service::contract_timing(ctx, clock), std::move(thrusters));
}

/// Lockstep: the command reader's own participant (its listener steps the plant and writes
/// the state, which may block on back-pressure: never on the thread of the state writer's
/// acknowledgements, which arrive at the main participant).
inline dds::ParticipantOptions command_participant(const service::Context& ctx) {
  dds::ParticipantOptions p = service::participant_options(ctx);
  p.name += "_commands";
  return p;
}

/// The plant of the vehicle file (--vehicle) and the options, each choice logged; nullptr
/// after logging the error naming the option or file:line (the service exits 2).
inline std::unique_ptr<vehicle::SimPlant> load_plant(const service::Context& ctx,
                                                     const Options& o) {
  try {
    const config::VehicleFile vf = config::load_vehicle_file(ctx.vehicle_file);
    return vehicle::make_plant(vf.params, vf.rigid_body, vf.surface, o.plant,
                               [&](const std::string& line) { ctx.log->info("{}", line); });
  } catch (const std::invalid_argument& e) {
    ctx.log->error("{}", e.what());
    return nullptr;
  }
}

inline void add_options(CLI::App& app, Options& o) {
  const auto finite = CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          return std::isfinite(std::stod(s)) ? std::string{} : "must be a finite number";
        } catch (...) {
          return "must be a number";
        }
      },
      "FINITE");
  app.add_option("--model", o.plant.model, "depth | six-dof")
      ->check(CLI::IsMember({"depth", "six-dof"}));
  app.add_option("--uncertainty", o.plant.uncertainty,
                 "plant variation fraction of a and b (0.2 = Simulation 3; depth model)")
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--disturbance", o.plant.disturbance,
                 "disturbance amplitude D [N] (default: uncertainty.D of the vehicle when "
                 "--uncertainty > 0, else 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--start-depth", o.plant.start_depth_m, "initial depth z0 [m]")->check(finite);
  app.add_option("--start-velocity", o.plant.start_velocity_mps, "initial heave velocity [m/s]")
      ->check(finite);
  app.add_option("--duration", o.duration_s,
                 "run length [s]; 0 = until stopped (floor(S * rate + 1e-9) steps)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--trace", o.trace_file, "trace CSV: k,t,z,v,a,u,neutral");
  service::add_arming_options(app, o.arming);
  app.add_option("--driver-config", o.driver_config,
                 "the thruster driver's YAML: its allocation table makes the simulated "
                 "thrusters saturate and report exactly as the driver's (default: no table)")
      ->check(CLI::ExistingFile);
  app.add_option("--sensor", o.sensor,
                 "depth sensor model: bar30 (2 mm noise, 1 mm quantisation, 80 Hz) and/or "
                 "noise=M,quantisation=M,rate=HZ,latency=S,seed=N; states = the depth filter's "
                 "estimate (default: true depth)")
      ->check(CLI::Validator(
          [](std::string& spec) {
            vehicle::DepthSensorModel m;
            return vehicle::parse_sensor_spec(spec, m);
          },
          "SPEC"));
  app.add_option("--min-state-readers", o.min_state_readers,
                 "state 0 goes out once this many vehicle_state readers are matched (e.g. 4 with a "
                 "recorder)")
      ->check(CLI::Range(1, 64));
  app.add_option("--startup-timeout", o.startup_timeout_s,
                 "wait this long for the readers / the answer to state 0 [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--step-timeout", o.step_timeout_s,
                 "lockstep stall bound: no command for a step within this wall time -> exit 1 [s]")
      ->check(CLI::PositiveNumber);
}

}  // namespace uuv::sim

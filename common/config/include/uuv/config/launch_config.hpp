// Loading of launch files (configs/launch/*.yaml): which services to start, with which
// shared settings.
//
// Schema:
//   domain_id:       INTEGER      required, 0..232 (DDS domain)
//   vehicle_id:      TEXT         required, 1..31 characters of [A-Za-z0-9_-]
//   vehicle:         PATH         required, an existing file
//   profiles:        PATH         required, an existing file (DDS XML profiles)
//   mission:         PATH         optional, an existing file (a vehicle-side launch has none)
//   clock:           realtime | lockstep                               required
//   control_rate_hz: NUMBER       required, in (0, 10000]
//   stop_when:       NAME         optional: the service whose exit ends the launch
//   env:             {VAR: value} optional: extra environment for every service; VAR is
//                                 [A-Za-z_][A-Za-z0-9_]*
//   security:                     DDS-Security of the launch's domain. Optional, except in a
//                                 VEHICLE launch (one that starts uuv_thruster_driver, as exec
//                                 or as an argument, e.g. of uuv_wait_device): there it is
//                                 required, so that an open domain is always a written choice.
//                                 Without the key a launch is open (the simulations).
//     mode:      required | open  required: every service authenticates as its `name`
//                                 (KEYSTORE/enclaves/NAME); uuv_launch makes or checks the
//                                 keystore first and does not start open. open: no
//                                 DDS-Security; uuv_launch logs a WARNING at every start of a
//                                 vehicle launch (any participant can command the thrusters)
//     keystore:  PATH             the keystore directory (uuv_keys); required with `required`,
//                                 allowed with `open` (unused, so that switching back is one
//                                 word); need not exist yet
//     create:    BOOL             optional, default true: uuv_launch makes a missing keystore
//                                 and missing identities of the launch's services with
//                                 uuv_keys; false: a missing keystore is an error
//   security:        PATH         shorthand for {mode: required, keystore: PATH, create: false}
//   services:                     required, at least one
//     - name:     NAME            required, unique, [A-Za-z0-9_-]+
//       exec:     PROGRAM         required, non-empty: a program name (the launcher looks it
//                                 up in the build's bin dir or PATH) or a path; stored as is
//       args:     [TEXT, ...]     optional (scalars; numbers are kept as written)
//       required: BOOL            optional, default true
//       ownership_strength: N     optional, 0..1000000: strength of its uuv/thrust_command
//                                 writers (EXCLUSIVE ownership; default 0)
//       restart:  BOOL            optional, default false: uuv_launch starts the service
//                                 again when it dies (signal or non-zero exit), at most
//                                 uuv_launch --max-restarts times; a restartable service's
//                                 death does not end the launch while restarts remain
// PATHs are relative to the directory of the launch file and are resolved to absolute,
// lexically normalised paths.
//
// Substitution: in services[*].args and env values, "${NAME}" is replaced by the resolved
// value of one of: vehicle, profiles, mission, domain_id, vehicle_id, clock,
// control_rate_hz, launch_dir. "$$" stands for a literal "$"; any other "$" is kept. An
// unknown name, an unterminated "${", or ${mission} in a launch without a mission is an
// error at the line of that argument.
//
// Every problem throws ConfigError ("FILE:LINE: KEY: message"), e.g.
// "sim.yaml:14: services[2].args[5]: unknown variable '${vehicel}' ...".
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "uuv/config/yaml_util.hpp"

namespace uuv::config {

/// How the services advance time.
enum class Clock {
  Realtime,  ///< "realtime": wall clock
  Lockstep,  ///< "lockstep": the simulator drives time, step by step
};

/// The file spelling: "realtime", "lockstep".
const char* to_string(Clock clock) noexcept;

/// DDS-Security of a launch (the `security:` key).
enum class SecurityMode {
  Unspecified,  ///< no `security:` key: open (allowed only in a launch that is no vehicle launch)
  Required,     ///< "required": secured, the keystore is made or checked before any service
  Open,         ///< "open": an explicit open domain
};

/// The file spelling: "unspecified", "required", "open".
const char* to_string(SecurityMode mode) noexcept;

/// The program whose presence in a launch makes it a vehicle launch (it drives the thrusters).
inline constexpr const char* kThrusterDriverProgram = "uuv_thruster_driver";

inline constexpr int kMaxDomainId = 232;
inline constexpr std::size_t kMaxVehicleIdLength = 31;
inline constexpr double kMaxControlRateHz = 10000.0;

struct ServiceSpec {
  std::string name;
  std::string exec;               ///< as written in the file
  std::vector<std::string> args;  ///< after substitution
  bool required = true;
  long long ownership_strength = -1;  ///< -1: not given
  bool restart = false;               ///< uuv_launch restarts it when it dies
  int line = 0;                       ///< line of the service in the launch file (1-based)
};

struct LaunchSpec {
  using Clock = config::Clock;  ///< also spelt LaunchSpec::Clock

  std::string file;        ///< the launch file's path as given (the name in messages)
  std::string launch_dir;  ///< absolute directory of the launch file (${launch_dir})
  int domain_id = 0;
  std::string vehicle_id;
  std::string vehicle_file;   ///< absolute
  std::string profiles_file;  ///< absolute
  std::string mission_file;   ///< absolute; empty when the launch has no mission
  Clock clock = Clock::Realtime;
  double control_rate_hz = 100.0;
  std::string stop_when;                   ///< a service name, or empty
  std::vector<ServiceSpec> services;       ///< never empty, in file order, names unique
  std::map<std::string, std::string> env;  ///< after substitution
  SecurityMode security_mode = SecurityMode::Unspecified;
  std::string security_dir;      ///< absolute keystore when Required; empty otherwise
  bool create_keystore = false;  ///< make a missing keystore / identity (security.create)
  int security_line = 0;         ///< line of the `security:` key (0: absent)
  /// The service that starts uuv_thruster_driver (exec or an argument); empty when none.
  std::string thruster_service;

  /// Whether the launch drives thrusters (starts uuv_thruster_driver).
  bool is_vehicle_launch() const noexcept { return !thruster_service.empty(); }

  /// The service called `name`, or nullptr.
  const ServiceSpec* find_service(const std::string& name) const noexcept;
};

/// Loads and validates a launch file; relative paths are resolved against its directory.
LaunchSpec load_launch(const std::string& path);
/// Same, from YAML text; `name_for_errors` stands for the file name in messages and
/// relative paths are resolved against `base_dir` (made absolute).
LaunchSpec parse_launch(const std::string& yaml_text, const std::string& name_for_errors,
                        const std::string& base_dir);
/// Reads a launch description from an already parsed map.
LaunchSpec read_launch(const Node& root, const std::string& base_dir);

}  // namespace uuv::config

// Tests of uuv::config launch-file loading: the repository's sim launch files, fixture files
// under data/launch/, path resolution, ${...} substitution, and that every kind of mistake is
// reported as "FILE:LINE: KEY: ...".
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "uuv/config/launch_config.hpp"
#include "uuv/config/mission_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/config/yaml_util.hpp"

namespace {

namespace fs = std::filesystem;
namespace config = uuv::config;
using config::Clock;
using config::ConfigError;
using config::LaunchSpec;
using config::load_launch;
using config::parse_launch;
using config::ServiceSpec;

const std::string kRepo = UUV_SOURCE_DIR;
const std::string kFixtureDir = kRepo + "/tests/config/data/launch";

std::string abs_norm(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }
const std::string kFixtureAbs = abs_norm(kFixtureDir);

// The inline fixture, parsed with base_dir = tests/config/data/launch (where vehicle.yaml,
// profiles.xml and mission.yaml exist).
const std::vector<std::string> kBase = {
    /*  1 */ "domain_id: 42",
    /*  2 */ "vehicle_id: seamor-1",
    /*  3 */ "vehicle: vehicle.yaml",
    /*  4 */ "profiles: profiles.xml",
    /*  5 */ "mission: mission.yaml",
    /*  6 */ "clock: realtime",
    /*  7 */ "control_rate_hz: 100",
    /*  8 */ "stop_when: planner",
    /*  9 */ "env:",
    /* 10 */ "  EXTRA: \"${vehicle_id}\"",
    /* 11 */ "services:",
    /* 12 */ "  - name: planner",
    /* 13 */ "    exec: uuv_mission_planner",
    /* 14 */ "    args:",
    /* 15 */ "      - --mission",
    /* 16 */ "      - ${mission}",
    /* 17 */ "  - {name: controller, exec: uuv_controller, args: [--rate, \"${control_rate_hz}\"]}",
    /* 18 */ "  - {name: simulator, exec: uuv_plant_simulator, required: false}",
};

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// The base text with line `n` (1-based) replaced; `extra` lines are appended at the end.
std::string with_line(int n, const std::string& replacement,
                      const std::vector<std::string>& extra = {}) {
  std::vector<std::string> lines = kBase;
  if (n > 0) lines.at(static_cast<std::size_t>(n - 1)) = replacement;
  lines.insert(lines.end(), extra.begin(), extra.end());
  return join(lines);
}

LaunchSpec parse(const std::string& text) { return parse_launch(text, "inline.yaml", kFixtureDir); }

ConfigError error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << text;
  return ConfigError("", 0, "", "no error");
}

::testing::AssertionResult Contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "'" << haystack << "' does not contain '" << needle << "'";
}

/// what() must start with "inline.yaml:LINE: KEY: " and contain `message_part`.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::string& message_part) {
  const ConfigError e = error_of(text);
  const std::string what = e.what();
  EXPECT_EQ(e.file(), "inline.yaml") << what;
  EXPECT_EQ(e.line(), line) << what;
  EXPECT_EQ(e.key(), key) << what;
  const std::string prefix =
      "inline.yaml:" + std::to_string(line) + ": " + (key.empty() ? std::string() : key + ": ");
  EXPECT_EQ(what.rfind(prefix, 0), 0u) << "'" << what << "' does not start with '" << prefix << "'";
  EXPECT_TRUE(Contains(what, message_part));
}

using Args = std::vector<std::string>;

// ---- valid files ------------------------------------------------------------------------

TEST(LaunchConfig, InlineBase) {
  const LaunchSpec s = parse(join(kBase));
  EXPECT_EQ(s.file, "inline.yaml");
  EXPECT_EQ(s.launch_dir, kFixtureAbs);
  EXPECT_EQ(s.domain_id, 42);
  EXPECT_EQ(s.vehicle_id, "seamor-1");
  EXPECT_EQ(s.vehicle_file, kFixtureAbs + "/vehicle.yaml");
  EXPECT_EQ(s.profiles_file, kFixtureAbs + "/profiles.xml");
  EXPECT_EQ(s.mission_file, kFixtureAbs + "/mission.yaml");
  EXPECT_EQ(s.clock, Clock::Realtime);
  EXPECT_EQ(s.control_rate_hz, 100.0);
  EXPECT_EQ(s.stop_when, "planner");
  EXPECT_EQ(s.env, (std::map<std::string, std::string>{{"EXTRA", "seamor-1"}}));
  ASSERT_EQ(s.services.size(), 3u);
  EXPECT_EQ(s.services[0].name, "planner");
  EXPECT_EQ(s.services[0].exec, "uuv_mission_planner");
  EXPECT_EQ(s.services[0].args, (Args{"--mission", kFixtureAbs + "/mission.yaml"}));
  EXPECT_TRUE(s.services[0].required);
  EXPECT_EQ(s.services[0].line, 12);
  EXPECT_EQ(s.services[1].args, (Args{"--rate", "100"}));
  EXPECT_EQ(s.services[1].line, 17);
  EXPECT_TRUE(s.services[2].args.empty());
  EXPECT_FALSE(s.services[2].required);
  EXPECT_EQ(s.services[2].line, 18);
  ASSERT_NE(s.find_service("controller"), nullptr);
  EXPECT_EQ(s.find_service("controller")->exec, "uuv_controller");
  EXPECT_EQ(s.find_service("nope"), nullptr);
}

TEST(LaunchConfig, FixtureFileFromDisk) {
  const std::string path = kFixtureDir + "/sim.yaml";
  const LaunchSpec s = load_launch(path);
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(s.launch_dir, kFixtureAbs);
  EXPECT_EQ(s.domain_id, 7);
  EXPECT_EQ(s.vehicle_id, "test_uuv-2");
  EXPECT_EQ(s.vehicle_file, kFixtureAbs + "/vehicle.yaml");
  EXPECT_EQ(s.profiles_file, kFixtureAbs + "/profiles.xml");  // "./profiles.xml" normalised
  EXPECT_EQ(s.mission_file, kFixtureAbs + "/mission.yaml");
  EXPECT_EQ(s.clock, Clock::Lockstep);
  EXPECT_EQ(s.control_rate_hz, 250.5);
  EXPECT_EQ(s.stop_when, "planner");
  EXPECT_EQ(s.env, (std::map<std::string, std::string>{
                       {"FASTRTPS_DEFAULT_PROFILES_FILE", kFixtureAbs + "/profiles.xml"},
                       {"UUV_LOG", "cost: $5 test_uuv-2@7"}}));
  ASSERT_EQ(s.services.size(), 3u);
  EXPECT_EQ(s.services[0].args, (Args{"--mission", kFixtureAbs + "/mission.yaml", "--rate", "250.5",
                                      "--clock", "lockstep"}));
  EXPECT_EQ(s.services[1].exec, "/opt/uuv/bin/uuv_plant_simulator");
  EXPECT_FALSE(s.services[1].required);
  EXPECT_EQ(s.services[1].args,
            (Args{"--vehicle", kFixtureAbs + "/vehicle.yaml", "--dir=" + kFixtureAbs, "3"}));
  EXPECT_EQ(s.services[2].name, "idle");
  EXPECT_EQ(s.services[2].exec, "true");
  // the files it names are themselves valid
  EXPECT_EQ(config::load_vehicle(s.vehicle_file).model.a_kg, 89.0);
  EXPECT_EQ(config::load_mission(s.mission_file).name, "fixture");
}

TEST(LaunchConfig, VehicleSideLaunchWithoutMission) {
  const LaunchSpec s = load_launch(kFixtureDir + "/vehicle_side/vehicle.yaml");
  EXPECT_EQ(s.launch_dir, kFixtureAbs + "/vehicle_side");
  EXPECT_EQ(s.vehicle_file, kFixtureAbs + "/vehicle.yaml");  // "../vehicle.yaml"
  EXPECT_EQ(s.profiles_file, kFixtureAbs + "/profiles.xml");
  EXPECT_TRUE(s.mission_file.empty());
  EXPECT_TRUE(s.stop_when.empty());
  EXPECT_TRUE(s.env.empty());
  EXPECT_EQ(s.domain_id, 0);
  EXPECT_EQ(s.vehicle_id, "v");
  ASSERT_EQ(s.services.size(), 1u);
  EXPECT_EQ(s.services[0].args, (Args{"--vehicle", kFixtureAbs + "/vehicle.yaml"}));
  // a vehicle launch (it starts uuv_thruster_driver), secured with a keystore next to it
  EXPECT_TRUE(s.is_vehicle_launch());
  EXPECT_EQ(s.thruster_service, "thruster_driver");
  EXPECT_EQ(s.security_mode, config::SecurityMode::Required);
  EXPECT_EQ(s.security_dir, kFixtureAbs + "/vehicle_side/keystore");
  EXPECT_TRUE(s.create_keystore);
  EXPECT_EQ(s.security_line, 8);
}

TEST(LaunchConfig, AbsolutePathsAndLimits) {
  const std::string abs_vehicle = kFixtureAbs + "/vehicle.yaml";
  std::vector<std::string> lines = kBase;
  lines[0] = "domain_id: 232";
  lines[1] = "vehicle_id: " + std::string(31, 'x');
  lines[2] = "vehicle: " + abs_vehicle;
  lines[6] = "control_rate_hz: 10000";
  const LaunchSpec s = parse(join(lines));
  EXPECT_EQ(s.domain_id, 232);
  EXPECT_EQ(s.vehicle_id.size(), 31u);
  EXPECT_EQ(s.vehicle_file, abs_vehicle);
  EXPECT_EQ(s.control_rate_hz, 10000.0);
}

TEST(LaunchConfig, SubstitutionDetails) {
  const LaunchSpec s = parse(
      with_line(17,
                "  - {name: controller, exec: c, args: [\"$${x}\", a$b, \"${domain_id}${clock}\", "
                "\"$\", \"x${vehicle_id}y\", \"${launch_dir}/log\"]}"));
  EXPECT_EQ(s.services[1].args,
            (Args{"${x}", "a$b", "42realtime", "$", "xseamor-1y", kFixtureAbs + "/log"}));
}

TEST(LaunchConfig, ClockHelpers) {
  EXPECT_STREQ(config::to_string(Clock::Realtime), "realtime");
  EXPECT_STREQ(config::to_string(Clock::Lockstep), "lockstep");
  EXPECT_EQ(LaunchSpec::Clock::Lockstep, Clock::Lockstep);
}

void expect_sim_launch(const LaunchSpec& s, Clock clock) {
  const std::string configs = abs_norm(kRepo + "/configs");
  EXPECT_EQ(s.domain_id, 42);
  EXPECT_EQ(s.vehicle_id, "seamor-1");
  EXPECT_EQ(s.vehicle_file, configs + "/vehicles/seamor.yaml");
  EXPECT_EQ(s.profiles_file, configs + "/dds/profiles.xml");
  EXPECT_EQ(s.mission_file, configs + "/missions/demo.yaml");
  EXPECT_EQ(s.clock, clock);
  EXPECT_EQ(s.control_rate_hz, 100.0);
  EXPECT_EQ(s.stop_when, "mission_planner");
  const Args common = {
      "--domain",     "42",         "--vehicle-id",  "seamor-1", "--vehicle",
      s.vehicle_file, "--profiles", s.profiles_file, "--clock",  config::to_string(clock),
      "--rate",       "100"};
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"recorder", "uuv_bag"},
      {"mission_planner", "uuv_mission_planner"},
      {"trajectory_generator", "uuv_trajectory_generator"},
      {"controller", "uuv_controller"},
      {"plant_simulator", "uuv_plant_simulator"}};  // the simulator arms like the driver
  ASSERT_EQ(s.services.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const ServiceSpec& svc = s.services[i];
    SCOPED_TRACE(svc.name);
    EXPECT_EQ(svc.name, expected[i].first);
    EXPECT_EQ(svc.exec, expected[i].second);
    // The recorder is optional: its failure must never stop a dive.
    EXPECT_EQ(svc.required, svc.name != "recorder");
    Args args = common;
    if (svc.name == "recorder")
      args.insert(args.begin(), {"record", "--output-dir", s.launch_dir + "/../../recordings"});
    if (svc.name == "mission_planner") {
      args.push_back("--mission");
      args.push_back(s.mission_file);
    }
    if (svc.name == "plant_simulator") args.insert(args.end(), {"--arm", "--arm-delay", "1.0"});
    EXPECT_EQ(svc.args, args);
  }
  EXPECT_EQ(config::load_vehicle(s.vehicle_file).model.a_kg, 89.0);
  EXPECT_EQ(config::load_mission(s.mission_file).name, "demo");
}

// The repository's launch files. configs/dds/profiles.xml is written by someone else: when
// it is not there (yet), the launch files cannot load and the fixture stands in.
TEST(LaunchConfig, RepositorySimLaunchFiles) {
  if (!fs::exists(kRepo + "/configs/dds/profiles.xml")) {
    std::cout << "[ NOTE     ] configs/dds/profiles.xml missing: checking the fixture instead\n";
    EXPECT_EQ(load_launch(kFixtureDir + "/sim.yaml").services.size(), 3u);
    for (const char* f : {"/configs/launch/sim.yaml", "/configs/launch/sim_lockstep.yaml"}) {
      try {
        (void)load_launch(kRepo + f);
        ADD_FAILURE() << "expected a ConfigError for the missing profiles file";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "profiles") << e.what();
      }
    }
    return;
  }
  expect_sim_launch(load_launch(kRepo + "/configs/launch/sim.yaml"), Clock::Realtime);
  expect_sim_launch(load_launch(kRepo + "/configs/launch/sim_lockstep.yaml"), Clock::Lockstep);
}

// ---- security ------------------------------------------------------------------------------

TEST(LaunchSecurity, NoKeyIsOpenAndNoVehicleLaunch) {
  const LaunchSpec s = parse(join(kBase));
  EXPECT_EQ(s.security_mode, config::SecurityMode::Unspecified);
  EXPECT_TRUE(s.security_dir.empty());
  EXPECT_FALSE(s.is_vehicle_launch());
  EXPECT_EQ(s.security_line, 0);
}

TEST(LaunchSecurity, RequiredWithKeystore) {
  const LaunchSpec s = parse(with_line(0, "", {"security: {mode: required, keystore: ks}"}));
  EXPECT_EQ(s.security_mode, config::SecurityMode::Required);
  EXPECT_EQ(s.security_dir, kFixtureAbs + "/ks");  // need not exist
  EXPECT_TRUE(s.create_keystore);                  // the default
  EXPECT_EQ(s.security_line, 19);
  const LaunchSpec fixed = parse(with_line(
      0, "", {"security:", "  mode: required", "  keystore: /abs/ks/", "  create: false"}));
  EXPECT_EQ(fixed.security_dir, "/abs/ks/");
  EXPECT_FALSE(fixed.create_keystore);
}

TEST(LaunchSecurity, PathShorthandIsRequiredWithoutCreate) {
  const LaunchSpec s = parse(with_line(0, "", {"security: ../ks"}));
  EXPECT_EQ(s.security_mode, config::SecurityMode::Required);
  EXPECT_EQ(s.security_dir, abs_norm(kFixtureDir + "/../ks"));
  EXPECT_FALSE(s.create_keystore);
}

TEST(LaunchSecurity, OpenIsExplicitAndKeepsNoKeystore) {
  const LaunchSpec s = parse(with_line(0, "", {"security: {mode: open, keystore: ks}"}));
  EXPECT_EQ(s.security_mode, config::SecurityMode::Open);
  EXPECT_TRUE(s.security_dir.empty());  // the services never get it while open
  EXPECT_STREQ(config::to_string(config::SecurityMode::Open), "open");
  EXPECT_STREQ(config::to_string(config::SecurityMode::Required), "required");
}

TEST(LaunchSecurity, ThrusterDriverMakesAVehicleLaunch) {
  // as exec, as a path, and as the program uuv_wait_device execs (hil.yaml)
  for (const std::string& svc :
       {std::string("  - {name: driver, exec: uuv_thruster_driver}"),
        std::string("  - {name: driver, exec: /opt/uuv/bin/uuv_thruster_driver}"),
        std::string("  - {name: driver, exec: uuv_wait_device, args: [/dev/x, --, "
                    "uuv_thruster_driver]}")}) {
    SCOPED_TRACE(svc);
    const LaunchSpec s = parse(with_line(18, svc, {"security: {mode: open}"}));
    EXPECT_TRUE(s.is_vehicle_launch());
    EXPECT_EQ(s.thruster_service, "driver");
    expect_error(with_line(18, svc), 1, "security",
                 "missing: this is a vehicle launch (service 'driver' at line 18 starts "
                 "uuv_thruster_driver)");
  }
}

TEST(LaunchSecurityErrors, BadValues) {
  expect_error(with_line(0, "", {"security: {mode: on, keystore: ks}"}), 19, "security.mode",
               "must be one of: required, open (got 'on')");
  expect_error(with_line(0, "", {"security: {keystore: ks}"}), 19, "security.mode",
               "missing required key");
  expect_error(with_line(0, "", {"security: {mode: required}"}), 19, "security",
               "mode required needs keystore: DIR");
  expect_error(with_line(0, "", {"security: {mode: required, keystore: ''}"}), 19,
               "security.keystore", "must name a keystore directory");
  expect_error(with_line(0, "", {"security: {mode: required, keystore: ks, create: maybe}"}), 19,
               "security.create", "expected true or false");
  expect_error(with_line(0, "", {"security:", "  mode: open", "  keystroe: ks"}), 21,
               "security.keystroe", "allowed keys: mode, keystore, create");
  expect_error(with_line(0, "", {"security:"}), 19, "security", "expected a string, got nothing");
  expect_error(with_line(0, "", {"security: [ks]"}), 19, "security",
               "expected a string, got a list");
}

// ---- errors: services and substitution --------------------------------------------------

TEST(LaunchConfigErrors, DuplicateServiceName) {
  expect_error(with_line(18, "  - {name: planner, exec: uuv_other}"), 18, "services[2].name",
               "duplicate service name 'planner' (first given at line 12)");
}

TEST(LaunchConfigErrors, ServiceNameEmptyOrBad) {
  expect_error(with_line(18, "  - {name: '', exec: x}"), 18, "services[2].name",
               "must not be empty");
  expect_error(with_line(18, "  - {name: a/b, exec: x}"), 18, "services[2].name",
               "must consist of letters, digits, '_' and '-' (got 'a/b')");
  expect_error(with_line(18, "  - {exec: x}"), 18, "services[2].name", "missing required key");
}

TEST(LaunchConfigErrors, StopWhenNamesNoService) {
  expect_error(with_line(8, "stop_when: plan"), 8, "stop_when",
               "names no service: 'plan' (services: planner, controller, simulator)");
}

TEST(LaunchConfigErrors, UnknownVariable) {
  expect_error(with_line(16, "      - ${mision}"), 16, "services[0].args[1]",
               "unknown variable '${mision}'; known: vehicle, profiles, mission, domain_id, "
               "vehicle_id, clock, control_rate_hz, launch_dir");
  expect_error(with_line(17, "  - {name: controller, exec: c, args: [--rate, \"${rate}\"]}"), 17,
               "services[1].args[1]", "unknown variable '${rate}'");
  expect_error(with_line(10, "  EXTRA: \"${VEHICLE}\""), 10, "env.EXTRA",
               "unknown variable '${VEHICLE}'");
}

TEST(LaunchConfigErrors, UnterminatedVariable) {
  expect_error(with_line(16, "      - \"${mission\""), 16, "services[0].args[1]",
               "unterminated '${'");
}

TEST(LaunchConfigErrors, MissionVariableWithoutMission) {
  expect_error(with_line(5, "# no mission"), 16, "services[0].args[1]",
               "${mission} is used but this launch file has no mission");
}

TEST(LaunchConfigErrors, ServiceSchema) {
  expect_error(with_line(18, "  - {name: driver, exec: d, requried: false}"), 18,
               "services[2].requried", "did you mean 'required'?");
  expect_error(with_line(18, "  - {name: driver}"), 18, "services[2].exec", "missing required key");
  expect_error(with_line(18, "  - {name: driver, exec: ''}"), 18, "services[2].exec",
               "must not be empty");
  expect_error(with_line(18, "  - {name: driver, exec: uuv_thruster_driver --fast}"), 18,
               "services[2].exec", "put arguments in args");
  expect_error(with_line(18, "  - {name: driver, exec: d, required: maybe}"), 18,
               "services[2].required", "expected true or false, got 'maybe'");
  expect_error(with_line(18, "  - {name: driver, exec: d, args: --fast}"), 18, "services[2].args",
               "expected a list, got '--fast'");
  expect_error(with_line(18, "  - {name: driver, exec: d, args: [{a: 1}]}"), 18,
               "services[2].args[0]", "expected a string, got a map");
}

TEST(LaunchConfigErrors, ServicesEmptyOrMissing) {
  std::vector<std::string> lines(kBase.begin(), kBase.begin() + 10);
  expect_error(join(lines), 1, "services", "missing required key");
  lines.push_back("services: []");
  expect_error(join(lines), 11, "services", "a launch needs at least one service");
}

// ---- errors: paths ------------------------------------------------------------------------

TEST(LaunchConfigErrors, NonexistentVehiclePath) {
  expect_error(with_line(3, "vehicle: ../vehicles/nope.yaml"), 3, "vehicle",
               "file not found: " + abs_norm(kRepo + "/tests/config/data/vehicles/nope.yaml") +
                   " (resolved from '../vehicles/nope.yaml' relative to " + kFixtureAbs + ")");
  expect_error(with_line(3, "vehicle: /no/such/vehicle.yaml"), 3, "vehicle",
               "file not found: /no/such/vehicle.yaml");
  expect_error(with_line(3, "vehicle: ."), 3, "vehicle", "is a directory");
  expect_error(with_line(3, "vehicle: ''"), 3, "vehicle", "must not be empty");
  expect_error(with_line(3, "vehicle:"), 3, "vehicle", "expected a string, got nothing");
}

TEST(LaunchConfigErrors, NonexistentProfilesAndMission) {
  expect_error(with_line(4, "profiles: dds.xml"), 4, "profiles", "file not found");
  expect_error(with_line(5, "mission: missions/demo.yaml"), 5, "mission", "file not found");
}

TEST(LaunchConfigErrors, NonexistentPathFromDisk) {
  const fs::path dir =
      fs::temp_directory_path() / ("uuv_launch_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "bad.yaml").string();
  {
    std::ofstream out(path);
    out << join(kBase);
  }
  // every relative path now resolves against the temporary directory, where none exists
  try {
    (void)load_launch(path);
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "vehicle");
    EXPECT_TRUE(Contains(e.what(), path + ":3: vehicle: file not found: " +
                                       abs_norm((dir / "vehicle.yaml").string())));
  }
  fs::remove_all(dir);
}

// ---- errors: scalars ----------------------------------------------------------------------

TEST(LaunchConfigErrors, DomainIdOutOfRange) {
  expect_error(with_line(1, "domain_id: 233"), 1, "domain_id", "must be in 0..232 (got 233)");
  expect_error(with_line(1, "domain_id: -1"), 1, "domain_id", "must be in 0..232 (got -1)");
  expect_error(with_line(1, "domain_id: 4.5"), 1, "domain_id", "expected an integer, got '4.5'");
  expect_error(with_line(1, "domain_id: 99999999999999999999999"), 1, "domain_id",
               "expected an integer");
}

TEST(LaunchConfigErrors, BadVehicleId) {
  expect_error(with_line(2, "vehicle_id: seamor 1"), 2, "vehicle_id",
               "must consist of letters, digits, '_' and '-' (got 'seamor 1')");
  expect_error(with_line(2, "vehicle_id: seamor.1"), 2, "vehicle_id", "(got 'seamor.1')");
  expect_error(with_line(2, "vehicle_id: " + std::string(32, 'x')), 2, "vehicle_id",
               "must be 1..31 characters long (got 32)");
  expect_error(with_line(2, "vehicle_id: ''"), 2, "vehicle_id",
               "must be 1..31 characters long (got 0)");
}

TEST(LaunchConfigErrors, ClockAndRate) {
  expect_error(with_line(6, "clock: sim"), 6, "clock",
               "must be one of: realtime, lockstep (got 'sim')");
  expect_error(with_line(7, "control_rate_hz: 0"), 7, "control_rate_hz",
               "must be in (0, 10000] (got 0)");
  expect_error(with_line(7, "control_rate_hz: 10000.5"), 7, "control_rate_hz",
               "must be in (0, 10000] (got 10000.5)");
  expect_error(with_line(7, "control_rate_hz: .nan"), 7, "control_rate_hz",
               "must be a finite number");
}

TEST(LaunchConfigErrors, EnvSection) {
  expect_error(with_line(10, "  1X: a"), 10, "env.1X", "not a valid environment variable name");
  expect_error(with_line(10, "  EXTRA: [a]"), 10, "env.EXTRA", "expected a string, got a list");
  expect_error(with_line(10, "  EXTRA: a\n  EXTRA: b"), 11, "env.EXTRA",
               "duplicate key (first given at line 10)");
  expect_error(with_line(10, "  EXTRA: ${mission}", {"mission: mission.yaml"}), 19, "mission",
               "duplicate key (first given at line 5)");
}

TEST(LaunchConfigErrors, UnknownAndMissingTopLevelKeys) {
  expect_error(with_line(0, "", {"domain: 3"}), 19, "domain",
               "unknown key 'domain'; allowed keys: domain_id, vehicle_id, vehicle, profiles, "
               "mission, clock, control_rate_hz, stop_when, env, security, services");
  // the root map starts at its first key: line 2 once line 1 is a comment
  expect_error(with_line(1, "# no domain_id"), 2, "domain_id", "missing required key");
  expect_error(with_line(6, "# no clock"), 1, "clock", "missing required key");
  expect_error(with_line(0, "", {"clock: lockstep"}), 19, "clock",
               "duplicate key (first given at line 6)");
}

}  // namespace

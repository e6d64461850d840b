// Command line of uuv_thruster_driver (besides the common service options) and what it
// selects: the backend (log | serial | pca9685, backend.hpp) with its driver config.
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "backend.hpp"
#include "uuv/config/driver_config.hpp"

namespace uuv::driver {

struct Options {
  std::string backend = "log";
  std::string output_file;
  vehicle::ArmingOptions arming;  ///< --arm, --arm-delay, --command-watchdog (as the simulator)
  std::string driver_config;
  std::string device;    ///< serial tty / I2C bus; empty: the config's
  int baud = 0;          ///< 0: the config's
  int i2c_address = -1;  ///< -1: the config's
};

void add_options(CLI::App& app, Options& o);

/// A bad combination of options (exit 2; the message names the option).
class BadOptions : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The backend the options select. Throws BadOptions (missing --driver-config / --device, bad
/// baud, unwritable --output), BackendUnavailable (device cannot be opened: exit 1).
std::unique_ptr<ThrusterBackend> make_backend(const Options& o,
                                              const std::optional<DriverConfig>& cfg,
                                              std::shared_ptr<spdlog::logger> log);

}  // namespace uuv::driver

// Thruster backends of uuv_thruster_driver: where the contract's output of each control tick
// goes. The contract (uuv::vehicle::ThrusterContract) owns the safety logic (arming,
// command watchdog, the one clamp, allocation); a backend only transports the already-
// limited output (the PWM backends through the thrust curve: vehicle::pulse_widths_us).
//  - log      CSV (or debug log) of the heave force; no hardware. Unchanged by the others.
//  - serial   one `$PWM,<seq>,<us_1>,...,<us_n>*HH` sentence per control tick to an ESC
//             bridge microcontroller (uuv/vehicle/line_protocol.hpp), raw 8N1 tty.
//  - pca9685  Linux i2c-dev register writes to an NXP PCA9685 PWM controller driving the
//             ESCs directly (uuv/vehicle/pca9685.hpp).
// The PWM backends need --driver-config (thruster table, allocation, thrust curve). They
// output the NEUTRAL pulse on every channel whenever ThrusterOutput::neutral is set
// (disarmed, arming, no/stale command), so ESCs see only neutral before arming, and leave
// neutral pulses on close().
#pragma once

#include <spdlog/spdlog.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "uuv/config/driver_config.hpp"
#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::driver {

using config::DriverConfig;
using config::load_driver_config;

/// The contract's output and backend interface (uuv/vehicle/thruster_contract.hpp).
using vehicle::ThrusterBackend;
using vehicle::ThrusterOutput;

/// A hardware backend that cannot start (no device, no bus): the driver exits 1.
class BackendUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The log backend: with `csv_path`, one CSV row per tick
///   t_ns,commanded_n,applied_n,armed,neutral,saturated,mode,command_seq
/// (fully buffered, flushed in close()); without it, one debug-level log line per tick.
/// Throws std::runtime_error when the file cannot be opened.
std::unique_ptr<ThrusterBackend> make_log_backend(const std::string& csv_path,
                                                  std::shared_ptr<spdlog::logger> log);

/// The serial backend: opens `device` at `baud` (raw 8N1); throws BackendUnavailable.
std::unique_ptr<ThrusterBackend> make_serial_backend(const std::string& device, int baud,
                                                     const DriverConfig& cfg,
                                                     std::shared_ptr<spdlog::logger> log);

/// The pca9685 backend: opens the I2C bus `device` (/dev/i2c-N), selects the 7-bit
/// `address`, runs the start-up sequence (PRESCALE for cfg.pwm_frequency_hz at
/// cfg.oscillator_hz) and sets every configured channel to neutral; throws
/// BackendUnavailable (with a hint when the host has no /dev/i2c-* at all).
std::unique_ptr<ThrusterBackend> make_pca9685_backend(const std::string& device, int address,
                                                      const DriverConfig& cfg,
                                                      std::shared_ptr<spdlog::logger> log);

}  // namespace uuv::driver

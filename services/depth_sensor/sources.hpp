// Pressure sources of uuv_depth_sensor (--backend): where the readings come from.
//  - serial: the sensor microcontroller's $PRS line protocol (uuv/vehicle/line_protocol.hpp)
//    on a tty. A reading is timestamped at its reception (poll wake-up, monotonic clock);
//    the sentence's t_ms is informational. Garbled lines, bad checksums and overlong lines
//    are counted (`dropped`) and discarded.
//  - file: a recorded CSV `t_s,pressure_pa` (header line and '#' comments allowed, t_s
//    non-decreasing) replayed in REAL TIME: reading i is delivered at start + (t_i - t_0).
//    Realtime only (no lockstep). After the last reading the source goes quiet, which the
//    service treats as a dropout.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sensor_options.hpp"

namespace uuv::depth_sensor {

using SteadyClock = std::chrono::steady_clock;

struct Reading {
  double t_s = 0;          ///< run time base: seconds since the service start (monotonic)
  double pressure_pa = 0;  ///< absolute [Pa]
  double temp_c = NAN;     ///< serial only
};

class PressureSource {
 public:
  virtual ~PressureSource() = default;
  virtual const char* name() const = 0;
  /// Blocks until `until` (or shutdown), appending the readings that arrived meanwhile.
  virtual void wait(SteadyClock::time_point until, std::vector<Reading>& out) = 0;
  /// True once a finite source delivered its last reading.
  virtual bool finished() const { return false; }
  /// Time on the source's own time base for a run time (file: recording time).
  virtual double source_time(double t_run_s) const { return t_run_s; }
  /// Lines/rows discarded as garbled (bad framing, checksum, fields).
  virtual std::uint64_t dropped() const { return 0; }
};

/// Throws config::ConfigError ("FILE:LINE: message") for a bad CSV, std::runtime_error when
/// the file cannot be read. `start` is the run's time origin.
std::unique_ptr<PressureSource> make_file_source(const std::string& csv,
                                                 SteadyClock::time_point start);
/// Throws std::runtime_error when the device cannot be opened/configured.
std::unique_ptr<PressureSource> make_serial_source(const std::string& device, int baud,
                                                   SteadyClock::time_point start,
                                                   std::shared_ptr<spdlog::logger> log);

/// The source --backend names: the CSV file (a bad file throws config::ConfigError), or the
/// serial device (nullptr after logging `serial: <why>` when it cannot be opened).
std::unique_ptr<PressureSource> open_source(const Options& o, SteadyClock::time_point start,
                                            const std::shared_ptr<spdlog::logger>& log);

/// Reads a `t_s,pressure_pa` CSV (also used by the tests). Throws config::ConfigError.
struct CsvRow {
  double t_s = 0, pressure_pa = 0;
};
std::vector<CsvRow> read_pressure_csv(const std::string& path);

}  // namespace uuv::depth_sensor

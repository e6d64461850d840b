#include "driver_options.hpp"

#include "serial_port.hpp"
#include "uuv/service/thrust_input.hpp"

namespace uuv::driver {

void add_options(CLI::App& app, Options& o) {
  // IsMember, with a message that says why other names are refused.
  const CLI::Validator member = CLI::IsMember({"log", "serial", "pca9685"});
  app.add_option("--backend", o.backend,
                 "thruster backend: log (CSV/log, default) | serial ($PWM sentences to an ESC "
                 "bridge) | pca9685 (I2C PWM controller); serial and pca9685 need "
                 "--driver-config")
      ->check(CLI::Validator(
          [member](std::string& s) -> std::string {
            std::string err = member(s);
            if (!err.empty()) err += " (backends: log, serial, pca9685)";
            return err;
          },
          "{log,serial,pca9685}"));
  app.add_option("--driver-config", o.driver_config,
                 "driver YAML: thruster table, allocation, thrust curve, device defaults")
      ->check(CLI::ExistingFile);
  app.add_option("--device", o.device,
                 "serial: tty (e.g. /dev/ttyUSB0); pca9685: I2C bus (e.g. /dev/i2c-1); "
                 "default: the driver config's");
  app.add_option("--baud", o.baud, "serial: baud rate (default: the driver config's)");
  app.add_option("--i2c-address", o.i2c_address,
                 "pca9685: 7-bit I2C address (default: the driver config's, 0x40)")
      ->check(CLI::Range(0x03, 0x77));
  app.add_option("--output", o.output_file,
                 "log backend: CSV file t_ns,commanded_n,applied_n,armed,neutral,"
                 "saturated,mode,command_seq (default: debug-level log lines)");
  service::add_arming_options(app, o.arming);
}

std::unique_ptr<ThrusterBackend> make_backend(const Options& o,
                                              const std::optional<DriverConfig>& cfg,
                                              std::shared_ptr<spdlog::logger> log) {
  if (o.backend != "log" && !cfg) {
    throw BadOptions("--backend " + o.backend +
                     " needs --driver-config (thruster table, thrust curve)");
  }
  if (o.backend == "serial") {
    const std::string dev = o.device.empty() ? cfg->serial_device : o.device;
    const int baud = o.baud > 0 ? o.baud : cfg->serial_baud;
    if (dev.empty()) {
      throw BadOptions("--backend serial needs --device (or serial.device in " + o.driver_config +
                       ")");
    }
    if (!io::is_supported_baud(baud)) {
      throw BadOptions("baud " + std::to_string(baud) +
                       " unsupported (supported: " + io::supported_bauds() + ")");
    }
    return make_serial_backend(dev, baud, *cfg, std::move(log));
  }
  if (o.backend == "pca9685") {
    return make_pca9685_backend(o.device.empty() ? cfg->i2c_device : o.device,
                                o.i2c_address >= 0 ? o.i2c_address : cfg->i2c_address, *cfg,
                                std::move(log));
  }
  try {
    return make_log_backend(o.output_file, std::move(log));
  } catch (const std::runtime_error& e) {
    throw BadOptions(e.what());
  }
}

}  // namespace uuv::driver

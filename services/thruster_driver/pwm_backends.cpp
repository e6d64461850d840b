// The PWM backends of uuv_thruster_driver: `serial` ($PWM sentences to an ESC bridge) and
// `pca9685` (I2C register writes). See backend.hpp.
#include <fcntl.h>
#include <glob.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <utility>

#include "backend.hpp"
#include "serial_port.hpp"
#include "uuv/vehicle/line_protocol.hpp"
#include "uuv/vehicle/pca9685.hpp"

namespace uuv::driver {
namespace {

/// Neutral output on every thruster (neutral pulses).
ThrusterOutput neutral_output(const DriverConfig& cfg) {
  ThrusterOutput o;
  o.thrusters = cfg.thrusters.size();
  o.neutral = true;
  return o;
}

class SerialBackend final : public ThrusterBackend {
 public:
  SerialBackend(const std::string& device, int baud, const DriverConfig& cfg,
                std::shared_ptr<spdlog::logger> log)
      : port_(open(device, baud)),
        cfg_(cfg),
        encoder_(cfg.curve, cfg.thrusters.size()),
        log_(std::move(log)) {
    log_->info("serial backend: {} at {} baud, {} thruster(s), $PWM sentence per tick", device,
               baud, cfg_.thrusters.size());
  }
  const char* name() const override { return "serial"; }
  std::uint64_t errors() const override { return errors_; }

  void write(const ThrusterOutput& o) override {
    char buf[vehicle::proto::kMaxSentence];
    const std::size_t n = encoder_.encode(o, buf, sizeof buf);
    if (n == 0 || !port_->write_all(buf, n)) {
      if (errors_++ == 0) {
        log_->warn(
            "serial: could not write a $PWM sentence to {} (buffer full or device "
            "gone); counting further failures",
            port_->device());
      }
    }
  }

  void close() override {
    if (closed_) return;
    closed_ = true;
    const ThrusterOutput n = neutral_output(cfg_);
    for (int i = 0; i < 3; ++i) write(n);  // the bridge ends at neutral
  }
  ~SerialBackend() override { close(); }

 private:
  static std::unique_ptr<io::SerialPort> open(const std::string& device, int baud) {
    try {
      return std::make_unique<io::SerialPort>(device, baud);
    } catch (const std::runtime_error& e) {
      throw BackendUnavailable(std::string("serial backend: ") + e.what());
    }
  }
  std::unique_ptr<io::SerialPort> port_;
  DriverConfig cfg_;
  vehicle::PwmSentenceEncoder encoder_;
  std::shared_ptr<spdlog::logger> log_;
  std::uint64_t errors_ = 0;
  bool closed_ = false;
};

bool any_i2c_bus() {
  glob_t g{};
  const int r = ::glob("/dev/i2c-*", 0, nullptr, &g);
  const bool any = r == 0 && g.gl_pathc > 0;
  ::globfree(&g);
  return any;
}

class Pca9685Backend final : public ThrusterBackend {
 public:
  Pca9685Backend(const std::string& device, int address, const DriverConfig& cfg,
                 std::shared_ptr<spdlog::logger> log)
      : device_(device), cfg_(cfg), curve_(cfg.curve), log_(std::move(log)) {
    namespace pca = vehicle::pca9685;
    fd_ = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
      const int e = errno;
      std::string msg = "pca9685 backend: cannot open " + device + ": " + std::strerror(e);
      if (!any_i2c_bus()) {
        msg +=
            "; this host has no /dev/i2c-* at all (enable the I2C bus, e.g. "
            "dtparam=i2c_arm=on on a Raspberry Pi, and load i2c-dev: modprobe i2c-dev)";
      }
      throw BackendUnavailable(msg);
    }
    if (::ioctl(fd_, I2C_SLAVE, static_cast<unsigned long>(address)) < 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      char a[8];
      std::snprintf(a, sizeof a, "0x%02x", address);
      throw BackendUnavailable("pca9685 backend: ioctl(I2C_SLAVE, " + std::string(a) + ") on " +
                               device + ": " + std::strerror(e));
    }
    prescale_ = pca::prescale_for(cfg_.pwm_frequency_hz, cfg_.oscillator_hz);
    frequency_ = pca::frequency_for(prescale_, cfg_.oscillator_hz);
    for (const auto& [reg, val] : pca::init_sequence(prescale_)) {
      const std::uint8_t b[2] = {reg, val};
      if (::write(fd_, b, 2) != 2) {
        const int e = errno;
        ::close(fd_);
        fd_ = -1;
        char a[8];
        std::snprintf(a, sizeof a, "0x%02x", address);
        throw BackendUnavailable("pca9685 backend: no PCA9685 answering at " + std::string(a) +
                                 " on " + device + " (writing register " + std::to_string(reg) +
                                 ": " + std::strerror(e) + ")");
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(600));  // oscillator start-up
    last_.fill(0);
    write(neutral_output(cfg_));
    log_->info(
        "pca9685 backend: {} address 0x{:02x}, prescale {} -> {:.3f} Hz (oscillator "
        "{:.0f} Hz), {} channel(s), neutral {} us",
        device, address, prescale_, frequency_, cfg_.oscillator_hz, cfg_.thrusters.size(),
        cfg_.curve.neutral_us);
  }
  ~Pca9685Backend() override {
    close();
    if (fd_ >= 0) ::close(fd_);
  }
  const char* name() const override { return "pca9685"; }
  std::uint64_t errors() const override { return errors_; }

  void write(const ThrusterOutput& o) override {
    namespace pca = vehicle::pca9685;
    const auto pulse = vehicle::pulse_widths_us(o, curve_);
    for (std::size_t i = 0; i < cfg_.thrusters.size(); ++i) {
      if (pulse[i] == last_[i]) continue;  // the chip keeps the last value
      const auto off = pca::off_count(pulse[i], frequency_);
      const auto b = pca::led_write(cfg_.thrusters[i].channel, 0, off);
      if (::write(fd_, b.data(), b.size()) == static_cast<ssize_t>(b.size())) {
        last_[i] = pulse[i];
      } else if (errors_++ == 0) {
        log_->error("pca9685: I2C write to channel {} failed: {}; counting further failures",
                    cfg_.thrusters[i].channel, std::strerror(errno));
      }
    }
  }

  void close() override {
    if (closed_ || fd_ < 0) return;
    closed_ = true;
    last_.fill(0);  // force the writes
    write(neutral_output(cfg_));
  }

 private:
  std::string device_;
  DriverConfig cfg_;
  vehicle::ThrustCurve curve_;
  std::shared_ptr<spdlog::logger> log_;
  int fd_ = -1;
  std::uint8_t prescale_ = 0;
  double frequency_ = 0;
  std::array<std::uint16_t, vehicle::kMaxThrusters> last_{};
  std::uint64_t errors_ = 0;
  bool closed_ = false;
};

}  // namespace

std::unique_ptr<ThrusterBackend> make_serial_backend(const std::string& device, int baud,
                                                     const DriverConfig& cfg,
                                                     std::shared_ptr<spdlog::logger> log) {
  return std::make_unique<SerialBackend>(device, baud, cfg, std::move(log));
}

std::unique_ptr<ThrusterBackend> make_pca9685_backend(const std::string& device, int address,
                                                      const DriverConfig& cfg,
                                                      std::shared_ptr<spdlog::logger> log) {
  return std::make_unique<Pca9685Backend>(device, address, cfg, std::move(log));
}

}  // namespace uuv::driver

// A raw serial port (termios, 8N1, no flow control, non-blocking) for the vehicle's line
// protocols (uuv/vehicle/line_protocol.hpp): the thruster driver's `serial` backend and the
// depth sensor's `serial` backend. Works on UARTs, USB serial adapters and pseudo-terminals
// (the e2e tests pass a pty slave as --device).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>

namespace uuv::io {

/// Baud rates accepted by --baud.
inline constexpr int kBaudRates[] = {9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600};
bool is_supported_baud(int baud);
std::string supported_bauds();  ///< "9600, 19200, ..."

class SerialPort {
 public:
  /// Opens `device` (O_RDWR | O_NOCTTY | O_NONBLOCK) and sets raw 8N1 at `baud`.
  /// Throws std::runtime_error("DEVICE: reason") when it cannot.
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  int fd() const { return fd_; }
  const std::string& device() const { return device_; }

  /// Writes n bytes without blocking. False when the kernel could not take all of them
  /// (buffer full, device gone); the caller counts it as a dropped line.
  bool write_all(const char* data, std::size_t n);
  /// Reads what is available (>= 0 bytes), -1 on an error other than EAGAIN.
  ssize_t read_some(char* buf, std::size_t cap);
  /// Waits up to `timeout_ms` for input (poll); true when readable.
  bool wait_readable(int timeout_ms);

 private:
  std::string device_;
  int fd_ = -1;
};

}  // namespace uuv::io

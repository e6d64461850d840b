#include "serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace uuv::io {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

}  // namespace

bool is_supported_baud(int baud) { return speed_of(baud) != B0; }

std::string supported_bauds() {
  std::string s;
  for (const int b : kBaudRates) {
    if (!s.empty()) s += ", ";
    s += std::to_string(b);
  }
  return s;
}

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  if (!is_supported_baud(baud)) {
    throw std::runtime_error(device + ": unsupported baud rate " + std::to_string(baud) +
                             " (supported: " + supported_bauds() + ")");
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(device + ": cannot open: " + std::strerror(errno));
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(device + ": not a serial port (tcgetattr: " + std::strerror(e) + ")");
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed_of(baud));
  ::cfsetospeed(&t, speed_of(baud));
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(device + ": cannot configure (tcsetattr: " + std::strerror(e) + ")");
  }
  ::tcflush(fd_, TCIFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write_all(const char* data, std::size_t n) {
  const ssize_t w = ::write(fd_, data, n);
  return w == static_cast<ssize_t>(n);
}

ssize_t SerialPort::read_some(char* buf, std::size_t cap) {
  const ssize_t r = ::read(fd_, buf, cap);
  if (r >= 0) return r;
  return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? 0 : -1;
}

bool SerialPort::wait_readable(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  return r > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace uuv::io

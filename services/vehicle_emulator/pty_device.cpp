#include "pty_device.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace uuv::emulator {
namespace {

std::string err(const std::string& what, const std::string& step) {
  return what + ": " + step + ": " + std::strerror(errno);
}

}  // namespace

PtyDevice::PtyDevice(const std::string& what, const std::string& link, const std::string& ptmx)
    : what_(what) {
  // posix_openpt() is open("/dev/ptmx"); a container may need another multiplexer node
  // (docker/compose.yaml, profile hil: the host's, so that other containers see the slave).
  master_ = ::open(ptmx.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) throw std::runtime_error(err(what, "open " + ptmx));
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    const std::string m = err(what, "grantpt/unlockpt");
    ::close(master_);
    throw std::runtime_error(m);
  }
  const char* name = ::ptsname(master_);
  if (name == nullptr) {
    const std::string m = err(what, "ptsname");
    ::close(master_);
    throw std::runtime_error(m);
  }
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios t{};
  if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0) {
    const std::string m = err(what, "open " + slave_path_);
    ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    throw std::runtime_error(m);
  }
  ::cfmakeraw(&t);
  ::tcsetattr(slave_, TCSANOW, &t);
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  if (link.empty()) return;
  struct stat st {};
  if (::lstat(link.c_str(), &st) == 0) {
    if (!S_ISLNK(st.st_mode)) {
      ::close(master_);
      ::close(slave_);
      throw std::runtime_error(what + ": " + link +
                               " exists and is not a symlink (refusing to replace it)");
    }
    ::unlink(link.c_str());
  }
  if (::symlink(slave_path_.c_str(), link.c_str()) != 0) {
    const std::string m = err(what, "symlink " + link + " -> " + slave_path_);
    ::close(master_);
    ::close(slave_);
    throw std::runtime_error(m);
  }
  link_ = link;
}

PtyDevice::~PtyDevice() {
  if (!link_.empty()) {
    // Only our own link: another emulator may have replaced it meanwhile.
    char buf[256];
    const ssize_t n = ::readlink(link_.c_str(), buf, sizeof buf - 1);
    if (n > 0 && std::string(buf, static_cast<std::size_t>(n)) == slave_path_)
      ::unlink(link_.c_str());
  }
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

ssize_t PtyDevice::read_some(char* buf, std::size_t cap) {
  const ssize_t r = ::read(master_, buf, cap);
  if (r >= 0) return r;
  return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == EIO) ? 0 : -1;
}

bool PtyDevice::write_all(const std::string& s) {
  const ssize_t w = ::write(master_, s.data(), s.size());
  return w == static_cast<ssize_t>(s.size());
}

}  // namespace uuv::emulator

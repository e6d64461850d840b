// A pseudo-terminal standing in for one of the vehicle's serial devices (the ESC bridge, the
// pressure sensor's microcontroller): the emulator keeps the master; the service under test
// opens the slave (/dev/pts/N) exactly like a USB serial adapter. The emulator also keeps
// one slave descriptor open (raw mode: no echo, no line editing), so the master never sees
// a hang-up (EIO) when the service closes or dies and the line survives service restarts.
// Optionally a symlink (--esc-link / --sensor-link) points at the slave; it is replaced if
// it is a symlink already, refused if anything else has that name, and removed at exit.
#pragma once

#include <sys/types.h>

#include <string>

namespace uuv::emulator {

class PtyDevice {
 public:
  /// Opens a new pty through `ptmx` (the multiplexer, normally /dev/ptmx; the slave is the
  /// pts/N next to it). Throws std::runtime_error("WHAT: reason") when the pty or the link
  /// cannot be made.
  PtyDevice(const std::string& what, const std::string& link,
            const std::string& ptmx = "/dev/ptmx");
  ~PtyDevice();
  PtyDevice(const PtyDevice&) = delete;
  PtyDevice& operator=(const PtyDevice&) = delete;

  int fd() const { return master_; }  ///< master, non-blocking
  const std::string& path() const { return slave_path_; }
  const std::string& link() const { return link_; }
  /// Reads what is available (>= 0), -1 on an error other than EAGAIN/EIO.
  ssize_t read_some(char* buf, std::size_t cap);
  /// Non-blocking write of a whole sentence; false when the line's buffer is full (nobody
  /// reads the slave) or on an error: the caller counts a dropped sentence.
  bool write_all(const std::string& s);

 private:
  std::string what_, slave_path_, link_;
  int master_ = -1, slave_ = -1;
};

}  // namespace uuv::emulator

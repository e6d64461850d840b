#include "uuv/service/realtime.hpp"

#include <sched.h>

#include <cerrno>
#include <cstring>

namespace uuv::service {

std::string apply_realtime(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    return "SCHED_FIFO priority " + std::to_string(priority) + " is outside " + std::to_string(lo) +
           ".." + std::to_string(hi);
  }
  sched_param sp{};
  sp.sched_priority = priority;
  // pid 0 = the calling thread (Linux: sched_setscheduler acts on a thread id).
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    const int err = errno;
    return "cannot use SCHED_FIFO priority " + std::to_string(priority) + ": " +
           std::strerror(err) +
           (err == EPERM ? " (needs root, CAP_SYS_NICE or an rtprio limit in "
                           "/etc/security/limits.conf; docker: cap_add SYS_NICE)"
                         : "");
  }
  return {};
}

}  // namespace uuv::service

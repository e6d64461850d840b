// Real-time scheduling of a service process (the common option --rt-priority).
#pragma once

#include <string>

namespace uuv::service {

/// Puts the calling thread under SCHED_FIFO at `priority` (1..99). Call it before the DDS
/// participant exists: every thread started afterwards - Fast DDS' receive, event and
/// listener threads included - inherits the policy (glibc's default PTHREAD_INHERIT_SCHED),
/// so the whole state -> command path runs ahead of ordinary processes on a busy computer.
/// Memory is not locked (mlockall would commit every thread's 8 MB stack and break the
/// 40 MB budget). Returns "" on success, otherwise the reason (e.g. no CAP_SYS_NICE / rtprio
/// limit): the caller logs it and goes on with normal scheduling.
std::string apply_realtime(int priority);

}  // namespace uuv::service

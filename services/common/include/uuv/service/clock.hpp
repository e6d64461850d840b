// The stack clock and the two process clocks every service uses.
//
//  - wall_ns():  system clock [ns since the Unix epoch]: stamps in `realtime` runs.
//  - mono_ns():  steady clock [ns, arbitrary origin]: timers, durations, stall detection.
//  - StackClock: "now" of the stack, the time every decision about data uses (the guard's
//    stale/future checks, watchdogs, goal stamps). realtime = the wall clock; lockstep =
//    the simulated time, i.e. the stamp of the latest ACCEPTED vehicle state (0 before any).
//    In lockstep the stack clock only advances with states, so nothing that reads it can
//    fire because the wall clock moved (a wall-clock watchdog in simulated time would).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "uuv/stack/types.hpp"

namespace uuv::service {

using stack::Nanos;

enum class Clock { Realtime, Lockstep };
inline const char* to_string(Clock c) { return c == Clock::Lockstep ? "lockstep" : "realtime"; }

/// Wall clock of the stack in realtime mode [ns since the Unix epoch].
Nanos wall_ns();
/// Monotonic clock [ns]: for periods, durations and the lockstep stall detector only.
Nanos mono_ns();

class StackClock {
 public:
  explicit StackClock(Clock c) : lockstep_(c == Clock::Lockstep) {}
  bool lockstep() const { return lockstep_; }
  /// realtime: wall_ns(); lockstep: the latest accepted state stamp (0 before any).
  Nanos now() const { return lockstep_ ? latest_ : wall_ns(); }
  /// Call with the stamp of every ACCEPTED state (after the guard): lockstep time moves
  /// forward only (an older stamp never moves it back). No effect on realtime's now().
  void on_state(Nanos stamp_ns) { latest_ = std::max(latest_, stamp_ns); }
  /// The latest accepted state stamp (both modes; 0 before any).
  Nanos latest_state_ns() const { return latest_; }

 private:
  bool lockstep_;
  Nanos latest_ = 0;
};

}  // namespace uuv::service

namespace uuv::service {

class Report;

/// How fast the stack time ran against the wall clock: feed it every accepted state's stamp
/// with mono_ns(); speed = stack time elapsed / wall time elapsed between the first and the
/// latest state (lockstep: "42.6 s simulated in 1.2 s = 35x real time"; realtime ~ 1).
class SpeedMeter {
 public:
  void on_state(Nanos stamp_ns, Nanos mono_now_ns);
  bool valid() const { return n_ >= 2 && wall_ns() > 0; }
  double sim_s() const { return 1e-9 * static_cast<double>(last_stamp_ - first_stamp_); }
  double wall_s() const { return 1e-9 * static_cast<double>(wall_ns()); }
  double speed() const { return valid() ? sim_s() / wall_s() : 0.0; }
  std::string text() const;
  /// Report fields: sim_time_s, sim_wall_s, speed_x.
  void report(Report& rep) const;

 private:
  Nanos wall_ns() const { return last_mono_ - first_mono_; }
  std::uint64_t n_ = 0;
  Nanos first_stamp_ = 0, last_stamp_ = 0, first_mono_ = 0, last_mono_ = 0;
};

}  // namespace uuv::service

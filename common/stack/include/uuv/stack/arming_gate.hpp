// The mission planner's wait for armed thrusters before its first goal (docs/services.md,
// "arming"), free of DDS and of the wall clock (the caller passes its monotonic time).
#pragma once

#include <cstdint>
#include <optional>

#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// The first goal waits until uuv/thruster_status of the vehicle says armed: a goal sent
/// before arming is tracked by a vehicle that cannot move yet (leg 1 starts with an error).
///  - wait = false (--arm-timeout 0): armed at once, nothing is held.
///  - timeout: not armed within timeout_ns of the start (monotonic) -> timed_out().
///  - lockstep: the controller answers a state only with its setpoint, so the loop (and the
///    simulator's arming delay) does not run without a plan: until armed, ONE hold goal at
///    the first state's depth (clamped to [0, max depth], id hold_id, stamp 0 = at once)
///    keeps it going; the first goal is then stamped with the armed status's own state time
///    (the generator starts it a fixed delay later: reproducible whatever the wall clock did).
class ArmingGate {
 public:
  struct Options {
    bool wait = true;
    Nanos timeout_ns = 30'000'000'000;
    bool lockstep = false;
    std::uint32_t hold_id = 0;
    double max_depth_m = 0;
  };

  ArmingGate(const Options& o, Nanos start_mono_ns)
      : o_(o), start_(start_mono_ns), armed_(!o.wait) {}

  bool waits() const { return o_.wait; }
  bool armed() const { return armed_; }
  /// A thruster status of the vehicle; true when THIS status armed the gate.
  bool on_status(const ThrusterStatusSample& t) {
    if (armed_ || !t.armed) return false;
    armed_ = true;
    armed_stamp_ = o_.lockstep ? t.stamp_ns : 0;
    return true;
  }
  /// Still not armed `timeout_ns` after the start.
  bool timed_out(Nanos now_mono_ns) const {
    return !armed_ && now_mono_ns - start_ >= o_.timeout_ns;
  }
  /// Lockstep, not armed yet, none sent: the hold goal for state `s` (once), else nothing.
  std::optional<Goal> hold_goal(const StateSample& s) {
    if (hold_sent_ || armed_ || !o_.lockstep) return std::nullopt;
    hold_sent_ = true;
    Goal h;
    h.id = o_.hold_id;
    h.depth_m = s.depth_m < 0 ? 0.0 : (s.depth_m > o_.max_depth_m ? o_.max_depth_m : s.depth_m);
    h.kind = GoalKind::TimeOptimal;
    h.stamp_ns = 0;
    return h;
  }
  /// The stamp of a goal decided at stack time `now_ns`; the first goal after a lockstep wait
  /// gets the armed status's stamp (1 ns for a stamp of 0, which would mean "at once").
  Nanos goal_stamp(bool first, Nanos now_ns) const {
    if (first && o_.wait && o_.lockstep) return armed_stamp_ > 1 ? armed_stamp_ : 1;
    return now_ns;
  }

 private:
  Options o_;
  Nanos start_;
  bool armed_;
  bool hold_sent_ = false;
  Nanos armed_stamp_ = 0;
};

}  // namespace uuv::stack

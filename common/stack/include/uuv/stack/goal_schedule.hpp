// When a goal takes effect at the trajectory generator in lockstep (deterministic goals).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// The planner runs beside the lockstep loop, not in it: its goal for the next leg reaches
/// the generator some wall time after the planner decided it, i.e. after an unknown number
/// of steps. To make the run deterministic, a goal stamped t_g (the state time at which the
/// planner decided, lockstep stack clock) takes effect at the first state with
/// stamp >= t_g + delay, whatever the wall clock did. A goal stamped 0 (decided before any
/// state, e.g. the first leg) takes effect at once. A goal that arrives when the generator
/// is already past t_g + delay is LATE: it takes effect at the next state (the run is no
/// longer reproducible) and is counted; the shell logs it. In realtime (delay 0 and no
/// deferral) the schedule is a plain pass-through.
class GoalSchedule {
 public:
  /// delay_ns <= 0: every goal at once (realtime).
  explicit GoalSchedule(Nanos delay_ns) : delay_(delay_ns) {}
  /// A goal arrived; `latest_state_ns` = stamp of the latest state processed (none: nullopt),
  /// `ahead_ns` = how far past it the generator has already published setpoints (its lead):
  /// those of the OLD plan must not reach the goal's start, or the controller would answer
  /// that state with one of them or with the new plan's depending on arrival order.
  /// Returns false when it is late.
  bool push(const Goal& g, std::optional<Nanos> latest_state_ns, Nanos ahead_ns = 0) {
    const bool late =
        delay_ > 0 && g.stamp_ns > 0 && latest_state_ns && *latest_state_ns + ahead_ns >= due(g);
    if (late) ++late_;
    q_.push_back(late ? Goal{g.id, g.depth_m, g.kind, g.arrival_time_s, 0, g.seq} : g);
    return !late;
  }
  /// The next goal due at a state stamped `state_ns` (call until empty, in arrival order).
  std::optional<Goal> pop_due(Nanos state_ns) {
    if (q_.empty() || (delay_ > 0 && q_.front().stamp_ns > 0 && state_ns < due(q_.front())))
      return std::nullopt;
    Goal g = q_.front();
    q_.pop_front();
    return g;
  }
  /// Goals that need no state (delay 0, or stamped 0): can go to the core immediately.
  std::optional<Goal> pop_immediate() {
    if (q_.empty() || (delay_ > 0 && q_.front().stamp_ns > 0)) return std::nullopt;
    Goal g = q_.front();
    q_.pop_front();
    return g;
  }
  /// When the next deferred goal takes effect (setpoints of the current plan stop before it).
  std::optional<Nanos> next_due() const {
    if (q_.empty() || delay_ <= 0 || q_.front().stamp_ns <= 0) return std::nullopt;
    return due(q_.front());
  }
  std::uint64_t late() const { return late_; }
  std::size_t pending() const { return q_.size(); }
  Nanos delay() const { return delay_; }

 private:
  Nanos due(const Goal& g) const { return g.stamp_ns + delay_; }
  Nanos delay_;
  std::deque<Goal> q_;
  std::uint64_t late_ = 0;
};

}  // namespace uuv::stack

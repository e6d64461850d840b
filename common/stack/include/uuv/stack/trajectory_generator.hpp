// The trajectory generator's logic (services/trajectory_generator is its DDS shell).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/core/trajectory.hpp"
#include "uuv/stack/goal.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// Trajectory generator: goal handling, planning from the reference or the state, publish-ahead
/// setpoints for the next `lead` state times, goal status, replanning on divergence.
class TrajectoryGeneratorCore {
 public:
  struct Options {
    Nanos period_ns = 10'000'000;      ///< control period (state rate)
    int lead = 2;                      ///< setpoints published ahead per state
    Nanos valid_for_ns = 50'000'000;   ///< validity of one setpoint sample after its stamp
    double replan_threshold_m = 0.25;  ///< |z - z_d| above this replans from the state
    /// true: every state re-publishes the whole window t_{k+1} .. t_{k+lead} (a best-effort
    /// reader that lost one still gets it); false (lockstep: reliable, nothing is lost): only
    /// the new t_{k+lead}, the whole window only when a plan starts or replans.
    bool republish_window = true;
    /// A new goal that arrives while the vehicle tracks the active plan (|z - z_d| at most
    /// this) is planned from the active plan's setpoint (the reference), not from the
    /// measured state: the new plan continues the reference exactly, so the estimate's noise
    /// at that instant (1-3 mm in HIL) is not planned in as an error the controller must
    /// take out while the thrusters step to the new plan's force. 0: always from the state.
    double reference_start_m = 0.02;
    /// Such a plan starts this many periods after the state it was decided at (the old plan
    /// runs on until then), so its first setpoints reach the controller before their time
    /// (no re-answer needed at a plan start). Realtime: lead; lockstep: 0 (the goal schedule
    /// already starts it in the future).
    int reference_start_periods = 0;
  };
  TrajectoryGeneratorCore(const core::VehicleParams& v, const Options& o) : v_(v), o_(o) {}

  /// A goal arrived (or was re-delivered). Rejections are answered at once; an acceptable
  /// goal is planned from the next state (or immediately if `latest` is given).
  std::vector<GoalStatusUpdate> on_goal(const Goal& g, const StateSample* latest);

  /// A state arrived: plans a pending goal, replans on divergence, reports REACHED, and
  /// appends the setpoints for stamp + period ... stamp + lead*period (and for the state's
  /// own time when a plan starts at it).
  /// `horizon_ns`: publish no setpoint stamped at or after it (a deferred goal starts there,
  /// stack::GoalSchedule::next_due); `full_window`: publish t_k .. t_{k+lead} (a goal became
  /// due at this state: whatever came of it, the controller gets the state's own setpoint).
  void on_state(const StateSample& s, std::vector<SetpointSample>& setpoints,
                std::vector<GoalStatusUpdate>& status, std::optional<Nanos> horizon_ns = std::nullopt,
                bool full_window = false);

  bool has_plan() const { return active_.has_value(); }
  const core::DepthPlan* plan() const { return active_ ? &plan_ : nullptr; }
  Nanos plan_start_ns() const { return plan_start_ns_; }
  std::uint32_t active_goal() const { return active_ ? active_->id : 0; }

 private:
  SetpointSample sample(Nanos t) const;
  /// The reference at time t: the previous plan before the active one starts (a plan from
  /// the reference starts in the future), the active plan from its start.
  core::Setpoint reference(Nanos t) const;
  GoalStatusUpdate status(const Goal& g, GoalState st, std::string reason = {}) const;
  void start_plan(const Goal& g, const StateSample& s, std::vector<GoalStatusUpdate>& status,
                  bool replan);

  core::VehicleParams v_;
  Options o_;
  std::optional<Goal> pending_, active_;
  core::DepthPlan plan_;
  Nanos plan_start_ns_ = 0;
  std::optional<Goal> prev_;  ///< the plan that runs until plan_start_ns_ (a deferred start)
  core::DepthPlan prev_plan_;
  Nanos prev_start_ns_ = 0;
  Nanos goal_accept_ns_ = 0;
  bool reached_ = false;
  std::uint32_t last_rejected_ = 0;
  std::uint64_t seq_ = 0;
};

/// What the generator's statuses amount to (its report), and the one log line of each.
struct GoalStatusLog {
  std::uint64_t accepted = 0, rejected = 0, replans = 0, reached = 0, aborted = 0;
  /// Counts `u` and returns its log line ("" for a plain ACTIVE: nothing to say); `z_m` is
  /// the depth of the state it was decided at (NaN: none).
  std::string add(const GoalStatusUpdate& u, double z_m);
};

}  // namespace uuv::stack

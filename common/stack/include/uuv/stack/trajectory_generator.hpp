// The trajectory generator's logic (services/trajectory_generator is its DDS shell).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/core/trajectory.hpp"
#include "uuv/stack/goal.hpp"
#include "uuv/stack/plan.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// Trajectory generator: turns goals into plans (feasibility; planned from the reference or
/// from the measured state), watches the tracking (replans on divergence, reports REACHED)
/// and reports goal status. It is not on the per-period path: it decides, and the controller
/// evaluates the decided plan at each state (uuv/depth_plan, stack::PlanMessage).
class TrajectoryGeneratorCore {
 public:
  struct Options {
    double replan_threshold_m = 0.25;  ///< |z - z_d| above this replans from the state
    /// A new goal that arrives while the vehicle tracks the active plan (|z - z_d| at most
    /// this) is planned from the active plan's reference, not from the measured state: the
    /// new plan continues the reference exactly, so the estimate's noise at that instant
    /// (1-3 mm in HIL) is not planned in as an error the controller must take out while the
    /// thrusters step to the new plan's force. 0: always from the state.
    double reference_start_m = 0.02;
    /// A plan from the reference starts this long after the state it was decided at (the
    /// active plan is the reference until then). Realtime: one period, so the plan reaches
    /// the controller before the next state, which is then answered with it; lockstep: the
    /// decision lead (every decision starts that far ahead, see decided_through).
    Nanos reference_start_delay_ns = 10'000'000;
    /// A plan from the measured state (first goal, off the reference, a replan) starts this
    /// long after its state. Realtime: 0 (the state is where the vehicle is now); lockstep:
    /// the decision lead.
    Nanos state_start_delay_ns = 0;
  };
  TrajectoryGeneratorCore(const core::VehicleParams& v, const Options& o) : v_(v), o_(o) {}

  /// A goal arrived (or was re-delivered). Rejections are answered at once; an acceptable
  /// goal is planned at the next state (or immediately if `latest` is given).
  std::vector<GoalStatusUpdate> on_goal(const Goal& g, const StateSample* latest);

  /// A state arrived: plans a pending goal, replans on divergence, reports REACHED.
  void on_state(const StateSample& s, std::vector<GoalStatusUpdate>& status);

  /// Every plan this generator decides after processing the state stamped `state_ns` starts
  /// after the returned stack time (the lockstep watermark, PlanMessage::final_through_ns).
  Nanos decided_through(Nanos state_ns) const {
    return state_ns + std::min(o_.reference_start_delay_ns, o_.state_start_delay_ns);
  }

  /// Changes when later plans start (lockstep: the first decision, which no watermark
  /// precedes, starts at its own state; every later one the decision lead after it).
  void set_start_delays(Nanos reference_ns, Nanos state_ns) {
    o_.reference_start_delay_ns = reference_ns;
    o_.state_start_delay_ns = state_ns;
  }

  bool has_plan() const { return active_.has_value(); }
  /// The number of the current decision (0: none yet); it changes with every new plan.
  std::uint32_t plan_id() const { return plan_id_; }
  /// The current decision as it travels (stamp, seq and watermark are the shell's).
  PlanMessage plan_message() const;
  const core::DepthPlan* plan() const { return active_ ? &plan_ : nullptr; }
  Nanos plan_start_ns() const { return plan_start_ns_; }
  std::uint32_t active_goal() const { return active_ ? active_->id : 0; }
  /// The reference at time t: the previous plan before the active one starts (a plan from
  /// the reference starts in the future), the active plan from its start.
  core::Setpoint reference(Nanos t) const;

 private:
  GoalStatusUpdate status(const Goal& g, GoalState st, std::string reason = {}) const;
  void start_plan(const Goal& g, const StateSample& s, std::vector<GoalStatusUpdate>& status,
                  bool replan);

  core::VehicleParams v_;
  Options o_;
  std::optional<Goal> pending_;
  std::optional<Goal> active_;
  core::DepthPlan plan_;
  Nanos plan_start_ns_ = 0;
  Nanos decided_at_ns_ = 0;
  std::optional<Goal> prev_;  ///< the plan that runs until plan_start_ns_ (a deferred start)
  core::DepthPlan prev_plan_;
  Nanos prev_start_ns_ = 0;
  Nanos goal_accept_ns_ = 0;
  bool reached_ = false;
  std::uint32_t last_rejected_ = 0;
  std::uint32_t plan_id_ = 0;
};

/// What the generator's statuses amount to (its report), and the one log line of each.
struct GoalStatusLog {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t replans = 0;
  std::uint64_t reached = 0;
  std::uint64_t aborted = 0;
  /// Counts `u` and returns its log line ("" for a plain ACTIVE: nothing to say); `z_m` is
  /// the depth of the state it was decided at (NaN: none).
  std::string add(const GoalStatusUpdate& u, double z_m);
};

}  // namespace uuv::stack

// The controller's logic (services/controller is its DDS shell).
#pragma once

#include <cstdint>

#include "uuv/core/controller.hpp"
#include "uuv/core/params.hpp"
#include "uuv/stack/plan.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// Controller side: keeps the generator's plans (stack::Reference), evaluates the reference
/// at each state's own stamp, runs the sliding-mode law [Eqs. 124-126], and implements the
/// failsafe modes:
///  - no plan ever: IDLE, 0 N;
///  - the generator is lost (its plan writer unmatched or not alive) while states flow: the
///    controller flies the active plan to its end and holds its end depth (HOLD) — or,
///    when configured to surface, neutral thrust (FAILSAFE_NO_SETPOINT, 0 N);
///  - states stop: FAILSAFE_NO_STATE, 0 N (neutral; the positive net buoyancy floats the
///    vehicle up), reported by `on_state_timeout`.
class ControllerCore {
 public:
  struct Command {
    double heave_force_n = 0;  ///< force along the path [N] (ThrustCommand.heave_force_n)
    ControlMode mode = ControlMode::Idle;
    double s_mps = 0;
    core::Setpoint desired{};  ///< the reference tracked (the uuv/depth_setpoint observation)
    std::uint32_t goal_id = 0;
    bool has_reference = false;  ///< false: IDLE or surfacing, no reference tracked
  };
  /// What to do when the generator is lost while states flow: Hold = finish the active plan
  /// and hold its end depth; Surface = neutral thrust (0 N), the positive net buoyancy floats
  /// the vehicle up.
  enum class GeneratorLoss { Hold, Surface };
  explicit ControllerCore(const core::VehicleParams& v, GeneratorLoss on_loss = GeneratorLoss::Hold)
      : v_(v), law_(v), on_loss_(on_loss) {}

  /// A plan sample (already guarded). Returns true when it brought a new decision.
  bool on_plan(const PlanMessage& p);
  /// Lockstep: true when no decision for a state stamped t can still come — the generator's
  /// watermark has reached t, or the generator is lost (nothing more will come).
  bool decided_through(Nanos t_ns) const { return generator_lost_ || t_ns <= final_through_ns_; }
  void set_generator_lost(bool lost) { generator_lost_ = lost; }
  bool generator_lost() const { return generator_lost_; }
  Command on_state(const StateSample& s);
  Command on_state_timeout() const;
  bool has_plan() const { return !reference_.empty(); }
  const Reference& reference() const { return reference_; }

 private:
  core::VehicleParams v_;
  core::SlidingModeController law_;
  GeneratorLoss on_loss_;
  Reference reference_;
  Nanos final_through_ns_ = -1;
  bool generator_lost_ = false;
};

/// The ThrustCommand sample of a controller command: stamped `stamp_ns`, numbered `seq`,
/// naming the state it answers (none for a FAILSAFE_NO_STATE command) and the
/// uuv/depth_setpoint observation published with it (`setpoint_seq`, 0 = none).
inline ThrustSample thrust_sample(const ControllerCore::Command& c, const StateSample* answers,
                                  Nanos stamp_ns, std::uint64_t seq, std::uint64_t setpoint_seq) {
  ThrustSample t;
  t.stamp_ns = stamp_ns;
  t.seq = seq;
  t.heave_force_n = c.heave_force_n;
  t.mode = c.mode;
  t.s_mps = c.s_mps;
  t.setpoint_seq = setpoint_seq;
  if (answers != nullptr) {
    t.state_seq = answers->seq;
    t.state_step_k = answers->step_k;
    t.state_stamp_ns = answers->stamp_ns;
  }
  return t;
}

/// The uuv/depth_setpoint observation of a command: the reference it tracked at state `s`.
inline SetpointSample setpoint_observation(const ControllerCore::Command& c, const StateSample& s,
                                           std::uint64_t seq) {
  SetpointSample o;
  o.stamp_ns = s.stamp_ns;
  o.valid_until_ns = s.stamp_ns;
  o.goal_id = c.goal_id;
  o.seq = seq;
  o.sp = c.desired;
  return o;
}

}  // namespace uuv::stack

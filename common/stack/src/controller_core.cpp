#include "uuv/stack/controller_core.hpp"

#include <algorithm>

namespace uuv::stack {

bool ControllerCore::on_plan(const PlanMessage& p) {
  final_through_ns_ = std::max(final_through_ns_, p.final_through_ns);
  return reference_.merge(p);
}

ControllerCore::Command ControllerCore::on_state(const StateSample& s) {
  Command c;
  if (reference_.empty()) return c;  // IDLE: never had a plan, no thrust
  if (generator_lost_ && on_loss_ == GeneratorLoss::Surface) {
    c.mode = ControlMode::FailsafeNoSetpoint;  // neutral: the positive net buoyancy floats the
                                               // vehicle up
    return c;
  }
  reference_.prune(s.stamp_ns);
  const PlanPiece* piece = reference_.piece_at(s.stamp_ns);
  c.desired = reference_.evaluate(s.stamp_ns, v_.model);
  c.goal_id = piece->goal_id;
  c.has_reference = true;
  c.mode = generator_lost_ ? ControlMode::Hold : ControlMode::Tracking;
  const core::ControlOutput o = law_.update(s.depth_m, s.velocity_mps, c.desired);
  c.heave_force_n = o.thrust_n;
  c.s_mps = o.s_mps;
  return c;
}

ControllerCore::Command ControllerCore::on_state_timeout() const {
  Command c;
  c.mode = ControlMode::FailsafeNoState;
  c.heave_force_n = 0.0;
  return c;
}

}  // namespace uuv::stack

// The plan as it travels from the trajectory generator to the controller (uuv/depth_plan),
// free of DDS, and the controller's view of it: the reference at any stack time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "uuv/core/params.hpp"
#include "uuv/core/trajectory.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::stack {

/// One plan on the stack clock: plan-local t = 0 is `start_ns`.
struct PlanPiece {
  Nanos start_ns = 0;
  std::uint32_t goal_id = 0;
  core::DepthPlan plan;
  /// The plan's reference at stack time t: exactly what the generator evaluates.
  core::Setpoint evaluate(Nanos t_ns) const { return plan.evaluate(to_s(t_ns - start_ns)); }
  Nanos end_ns() const { return start_ns + from_s(plan.end_time()); }
};

/// One uuv/depth_plan sample. pieces[piece_count - 1] is the new plan; when it starts after
/// the state it was decided at (a plan from the reference), pieces[0] is the plan that is the
/// reference until then.
struct PlanMessage {
  static constexpr std::uint16_t kVersion = 1;
  Nanos stamp_ns = 0;
  std::uint64_t seq = 0;
  std::uint32_t plan_id = 0;  ///< 0: no plan decided yet (a lockstep watermark only)
  Nanos decided_at_ns = 0;
  /// Lockstep: every plan starting at or before this stack time is published. 0 in realtime.
  Nanos final_through_ns = 0;
  std::array<PlanPiece, 2> pieces{};
  int piece_count = 0;
  const PlanPiece& newest() const { return pieces[static_cast<std::size_t>(piece_count - 1)]; }
};

/// The controller's reference: the pieces of the plans it received, ordered by start. A new
/// decision replaces every piece that starts at or after the new plan's start, so a state that
/// comes before that start still gets the plan that was the reference when the decision was
/// made, whatever order the samples arrive in. Fixed capacity, no heap.
class Reference {
 public:
  static constexpr std::size_t kCapacity = 4;

  /// Takes the pieces of a new decision: one decided at a later state than the last, or at
  /// the same state with a higher plan_id (a generator that restarted counts from 1 again,
  /// at a later state). Returns false for a message that brings no new decision (the same
  /// decision again: a lockstep watermark, a re-delivery).
  bool merge(const PlanMessage& m);
  /// Forgets pieces that can no longer apply to a state stamped `t_ns` or later.
  void prune(Nanos t_ns);

  bool empty() const { return count_ == 0; }
  /// The piece that is the reference at stack time t (the first one before every start).
  const PlanPiece* piece_at(Nanos t_ns) const;
  /// The reference at stack time t. Before the first piece starts: at rest at its start
  /// depth with the static balance thrust u = N (a controller that only has a plan that has
  /// not started yet holds where it starts).
  core::Setpoint evaluate(Nanos t_ns, const core::DepthModel& model) const;
  /// When the newest piece reaches its target.
  Nanos end_ns() const;
  std::uint32_t plan_id() const { return plan_id_; }
  std::size_t size() const { return count_; }

 private:
  std::array<PlanPiece, kCapacity> pieces_{};
  std::size_t count_ = 0;
  std::uint32_t plan_id_ = 0;
  Nanos decided_at_ns_ = 0;
};

}  // namespace uuv::stack

// Conversion between the generated uuv::msg types and the plain uuv::stack types.
//
// There is ONE set of plain types: the services' logic (uuv::stack) works on them and this
// header maps them to/from the wire types, so service code never touches fastcdr types.
//
//   msg::DepthGoal      <-> stack::Goal                 (goal_id <-> id, mode <-> kind)
//   msg::GoalStatus     <-> stack::GoalStatusUpdate     (mode <-> kind, *_s <-> *_ns)
//   msg::DepthSetpoint  <-> stack::SetpointSample       (fields of the inner core::Setpoint)
//   msg::DepthPlan      <-> stack::PlanMessage          (arcs copied exactly; from_msg checks
//                                                        the layout: plan_from_msg)
//   msg::VehicleState   <-> stack::StateSample
//   msg::ThrustCommand  <-> stack::ThrustSample
//   msg::ThrusterStatus <-> stack::ThrusterStatusSample
//   msg::GoalMode       <-> stack::GoalKind
//   msg::GoalState      <-> stack::GoalState
//   msg::ControllerMode <-> stack::ControlMode
//
// The stack types carry no vehicle id (a service serves one vehicle): to_msg() takes it as an
// argument and vehicle_of(msg) reads it back.
//
// Limits (the wire strings are bounded):
//  - vehicle_id: the message key is a fixed_string<32>; to_msg() truncates longer ids to
//    kMaxVehicleIdLength bytes. Validate ids once at configuration time with
//    is_valid_vehicle_id() so truncation (which could merge two vehicles' instances) never
//    happens in practice.
//  - reason: a fixed_string<256>; to_msg() truncates longer reasons to kMaxReasonLength
//    bytes (byte-wise: a multi-byte UTF-8 character at the cut may be split).
// Enums: an out-of-range value received from the wire maps to a safe default
// (GoalKind::TimeOptimal, GoalState::Aborted, ControlMode::FailsafeNoState).
// Times: stamps are integer ns on both sides (copied exactly). GoalStatus.plan_start_s /
// planned_arrival_s are absolute times on the planner (= stack) clock in seconds as double;
// they map to GoalStatusUpdate::plan_start_ns / planned_arrival_ns with stack::to_s /
// stack::from_s. That round trip is exact to the ns for |t| below ~10^7 s (sim / monotonic
// clocks) and within ~0.25 us at Unix-epoch wall-clock magnitudes. A non-finite or
// out-of-range (beyond int64 ns) wire value maps to 0.
// Setpoint segment: core::Setpoint::segment (int) <-> segment_index (uint32); values outside
// the other type's range are clamped (a negative segment is sent as 0).
#pragma once

#include <uuv/msg/DepthGoal.h>
#include <uuv/msg/DepthPlan.h>
#include <uuv/msg/DepthSetpoint.h>
#include <uuv/msg/GoalStatus.h>
#include <uuv/msg/ThrustCommand.h>
#include <uuv/msg/ThrusterStatus.h>
#include <uuv/msg/VehicleState.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "uuv/stack/plan.hpp"
#include "uuv/stack/stack.hpp"

namespace uuv::dds {

inline constexpr std::size_t kMaxVehicleIdLength = 32;
inline constexpr std::size_t kMaxReasonLength = 256;

inline bool is_valid_vehicle_id(std::string_view id) {
  return !id.empty() && id.size() <= kMaxVehicleIdLength;
}

namespace detail {

/// Bounded wire string from a view (truncated to N bytes).
template <std::size_t N>
eprosima::fastrtps::fixed_string<N> bounded(std::string_view s) {
  eprosima::fastrtps::fixed_string<N> f;  // zero-filled, so the result stays terminated
  f.assign(s.data(), s.size());
  return f;
}

/// Absolute wire seconds -> stack ns; non-finite or beyond the int64 ns range -> 0.
inline stack::Nanos nanos_from_wire_s(double s) {
  constexpr double kMaxS = 9.2e9;  // < INT64_MAX ns (~9.22e9 s)
  if (!std::isfinite(s) || s > kMaxS || s < -kMaxS) {
    return 0;
  }
  return stack::from_s(s);
}

}  // namespace detail

static_assert(msg::VehicleId::max_size == kMaxVehicleIdLength);
static_assert(msg::StatusReason::max_size == kMaxReasonLength);

/// The vehicle_id key of any uuv::msg message.
template <class Msg>
std::string vehicle_of(const Msg& m) {
  return m.vehicle_id().to_string();
}

// ---- enums ---------------------------------------------------------------------------------

inline msg::GoalMode to_msg(stack::GoalKind k) {
  switch (k) {
    case stack::GoalKind::TimeOptimal:
      return msg::TIME_OPTIMAL;
    case stack::GoalKind::EnergySaving:
      return msg::ENERGY_SAVING;
    case stack::GoalKind::TimedArrival:
      return msg::TIMED_ARRIVAL;
  }
  return msg::TIME_OPTIMAL;
}

inline stack::GoalKind from_msg(msg::GoalMode m) {
  switch (m) {
    case msg::TIME_OPTIMAL:
      return stack::GoalKind::TimeOptimal;
    case msg::ENERGY_SAVING:
      return stack::GoalKind::EnergySaving;
    case msg::TIMED_ARRIVAL:
      return stack::GoalKind::TimedArrival;
  }
  return stack::GoalKind::TimeOptimal;
}

inline msg::GoalState to_msg(stack::GoalState s) {
  switch (s) {
    case stack::GoalState::Accepted:
      return msg::ACCEPTED;
    case stack::GoalState::Rejected:
      return msg::REJECTED;
    case stack::GoalState::Active:
      return msg::ACTIVE;
    case stack::GoalState::Reached:
      return msg::REACHED;
    case stack::GoalState::Aborted:
      return msg::ABORTED;
  }
  return msg::ABORTED;
}

inline stack::GoalState from_msg(msg::GoalState s) {
  switch (s) {
    case msg::ACCEPTED:
      return stack::GoalState::Accepted;
    case msg::REJECTED:
      return stack::GoalState::Rejected;
    case msg::ACTIVE:
      return stack::GoalState::Active;
    case msg::REACHED:
      return stack::GoalState::Reached;
    case msg::ABORTED:
      return stack::GoalState::Aborted;
  }
  return stack::GoalState::Aborted;
}

inline msg::ControllerMode to_msg(stack::ControlMode m) {
  switch (m) {
    case stack::ControlMode::Idle:
      return msg::IDLE;
    case stack::ControlMode::Tracking:
      return msg::TRACKING;
    case stack::ControlMode::Hold:
      return msg::HOLD;
    case stack::ControlMode::FailsafeNoState:
      return msg::FAILSAFE_NO_STATE;
    case stack::ControlMode::FailsafeNoSetpoint:
      return msg::FAILSAFE_NO_SETPOINT;
  }
  return msg::FAILSAFE_NO_STATE;
}

inline stack::ControlMode from_msg(msg::ControllerMode m) {
  switch (m) {
    case msg::IDLE:
      return stack::ControlMode::Idle;
    case msg::TRACKING:
      return stack::ControlMode::Tracking;
    case msg::HOLD:
      return stack::ControlMode::Hold;
    case msg::FAILSAFE_NO_STATE:
      return stack::ControlMode::FailsafeNoState;
    case msg::FAILSAFE_NO_SETPOINT:
      return stack::ControlMode::FailsafeNoSetpoint;
  }
  return stack::ControlMode::FailsafeNoState;
}

// ---- messages ------------------------------------------------------------------------------

inline msg::DepthGoal to_msg(const stack::Goal& g, std::string_view vehicle_id) {
  msg::DepthGoal m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  m.stamp_ns(g.stamp_ns);
  m.seq(g.seq);
  m.goal_id(g.id);
  m.depth_m(g.depth_m);
  m.mode(to_msg(g.kind));
  m.arrival_time_s(g.arrival_time_s);
  return m;
}

inline stack::Goal from_msg(const msg::DepthGoal& m) {
  stack::Goal g;
  g.stamp_ns = m.stamp_ns();
  g.seq = m.seq();
  g.id = m.goal_id();
  g.depth_m = m.depth_m();
  g.kind = from_msg(m.mode());
  g.arrival_time_s = m.arrival_time_s();
  return g;
}

inline msg::GoalStatus to_msg(const stack::GoalStatusUpdate& u, std::string_view vehicle_id) {
  msg::GoalStatus m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  m.stamp_ns(u.stamp_ns);
  m.seq(u.seq);
  m.goal_id(u.goal_id);
  m.state(to_msg(u.state));
  m.reason(detail::bounded<kMaxReasonLength>(u.reason));
  m.target_depth_m(u.target_depth_m);
  m.mode(to_msg(u.kind));
  m.plan_start_s(stack::to_s(u.plan_start_ns));
  m.planned_arrival_s(stack::to_s(u.planned_arrival_ns));
  return m;
}

inline stack::GoalStatusUpdate from_msg(const msg::GoalStatus& m) {
  stack::GoalStatusUpdate u;
  u.stamp_ns = m.stamp_ns();
  u.seq = m.seq();
  u.goal_id = m.goal_id();
  u.state = from_msg(m.state());
  u.reason = m.reason().to_string();
  u.target_depth_m = m.target_depth_m();
  u.kind = from_msg(m.mode());
  u.plan_start_ns = detail::nanos_from_wire_s(m.plan_start_s());
  u.planned_arrival_ns = detail::nanos_from_wire_s(m.planned_arrival_s());
  return u;
}

/// Every field but the key (vehicle_id): a publisher that reuses one message per vehicle
/// fills it without touching the key's string (no allocation per sample).
inline void fill(msg::DepthSetpoint& m, const stack::SetpointSample& s) {
  m.stamp_ns(s.stamp_ns);
  m.seq(s.seq);
  m.goal_id(s.goal_id);
  m.segment_index(s.sp.segment < 0 ? 0u : static_cast<std::uint32_t>(s.sp.segment));
  m.depth_m(s.sp.depth_m);
  m.velocity_mps(s.sp.velocity_mps);
  m.accel_mps2(s.sp.accel_mps2);
  m.thrust_ff_n(s.sp.thrust_n);
  m.valid_until_ns(s.valid_until_ns);
}

inline msg::DepthSetpoint to_msg(const stack::SetpointSample& s, std::string_view vehicle_id) {
  msg::DepthSetpoint m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  fill(m, s);
  return m;
}

inline stack::SetpointSample from_msg(const msg::DepthSetpoint& m) {
  constexpr auto kMaxSegment = static_cast<std::uint32_t>(std::numeric_limits<int>::max());
  stack::SetpointSample s;
  s.stamp_ns = m.stamp_ns();
  s.seq = m.seq();
  s.goal_id = m.goal_id();
  s.sp.segment =
      static_cast<int>(m.segment_index() > kMaxSegment ? kMaxSegment : m.segment_index());
  s.sp.depth_m = m.depth_m();
  s.sp.velocity_mps = m.velocity_mps();
  s.sp.accel_mps2 = m.accel_mps2();
  s.sp.thrust_n = m.thrust_ff_n();
  s.valid_until_ns = m.valid_until_ns();
  return s;
}

/// Every field but the key (vehicle_id). Copies each arc's doubles exactly, so the
/// controller's rebuilt plan evaluates bit-identically to the generator's.
inline void fill(msg::DepthPlan& m, const stack::PlanMessage& p) {
  m.stamp_ns(p.stamp_ns);
  m.seq(p.seq);
  m.version(stack::PlanMessage::kVersion);
  m.plan_id(p.plan_id);
  m.decided_at_ns(p.decided_at_ns);
  m.final_through_ns(p.final_through_ns);
  m.pieces().resize(static_cast<std::size_t>(p.piece_count));
  for (int i = 0; i < p.piece_count; ++i) {
    const stack::PlanPiece& piece = p.pieces[static_cast<std::size_t>(i)];
    msg::PlanPiece& w = m.pieces()[static_cast<std::size_t>(i)];
    w.start_ns(piece.start_ns);
    w.goal_id(piece.goal_id);
    w.a_over_b_m(piece.plan.a_over_b());
    w.target_depth_m(piece.plan.target());
    w.end_time_s(piece.plan.end_time());
    w.arcs().resize(static_cast<std::size_t>(piece.plan.segment_count()));
    for (int j = 0; j < piece.plan.segment_count(); ++j) {
      const core::Arc& a = piece.plan.segment(j);
      msg::PlanArc& wa = w.arcs()[static_cast<std::size_t>(j)];
      wa.kind(static_cast<msg::PlanArcKind>(static_cast<std::uint32_t>(a.kind)));
      wa.t_start_s(a.t_start_s);
      wa.t_end_s(a.t_end_s);
      wa.z_start_m(a.z_start_m);
      wa.sign(a.sign);
      wa.v_scale_mps(a.v_scale_mps);
      wa.rate_per_s(a.rate_per_s);
      wa.phase0(a.phase0);
      wa.thrust_n(a.thrust_n);
    }
  }
}

inline msg::DepthPlan to_msg(const stack::PlanMessage& p, std::string_view vehicle_id) {
  msg::DepthPlan m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  fill(m, p);
  return m;
}

/// The plan of a wire message, or the reason it is not one: a version other than
/// PlanMessage::kVersion, no piece or more than two, pieces not in start order, or a piece
/// whose arcs core::DepthPlan::assemble refuses. Returns "" and fills `out` when it is.
inline std::string plan_from_msg(const msg::DepthPlan& m, stack::PlanMessage& out) {
  if (m.version() != stack::PlanMessage::kVersion)
    return "version " + std::to_string(m.version()) + " (this build reads version 1)";
  if (m.pieces().empty() || m.pieces().size() > out.pieces.size()) return "pieces: 1 or 2 expected";
  stack::PlanMessage p;
  p.stamp_ns = m.stamp_ns();
  p.seq = m.seq();
  p.plan_id = m.plan_id();
  p.decided_at_ns = m.decided_at_ns();
  p.final_through_ns = m.final_through_ns();
  p.piece_count = static_cast<int>(m.pieces().size());
  for (std::size_t i = 0; i < m.pieces().size(); ++i) {
    const msg::PlanPiece& w = m.pieces()[i];
    if (i > 0 && w.start_ns() < m.pieces()[i - 1].start_ns()) return "pieces: not in start order";
    if (w.arcs().size() > static_cast<std::size_t>(core::DepthPlan::kMaxSegments))
      return "pieces[" + std::to_string(i) + "].arcs: more than 6";
    std::array<core::Arc, core::DepthPlan::kMaxSegments> arcs{};
    for (std::size_t j = 0; j < w.arcs().size(); ++j) {
      const msg::PlanArc& wa = w.arcs()[j];
      const auto kind = static_cast<std::uint32_t>(wa.kind());
      if (kind > static_cast<std::uint32_t>(core::ArcKind::Hold))
        return "pieces[" + std::to_string(i) + "].arcs[" + std::to_string(j) + "].kind: unknown";
      core::Arc& a = arcs[j];
      a.kind = static_cast<core::ArcKind>(kind);
      a.t_start_s = wa.t_start_s();
      a.t_end_s = wa.t_end_s();
      a.z_start_m = wa.z_start_m();
      a.sign = wa.sign();
      a.v_scale_mps = wa.v_scale_mps();
      a.rate_per_s = wa.rate_per_s();
      a.phase0 = wa.phase0();
      a.thrust_n = wa.thrust_n();
    }
    stack::PlanPiece& piece = p.pieces[i];
    piece.start_ns = w.start_ns();
    piece.goal_id = w.goal_id();
    const core::PlanError e =
        core::DepthPlan::assemble(arcs.data(), static_cast<int>(w.arcs().size()), w.a_over_b_m(),
                                  w.target_depth_m(), w.end_time_s(), piece.plan);
    if (e != core::PlanError::Ok) return "pieces[" + std::to_string(i) + "]: " + core::describe(e);
  }
  out = p;
  return {};
}

inline msg::VehicleState to_msg(const stack::StateSample& s, std::string_view vehicle_id) {
  msg::VehicleState m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  m.stamp_ns(s.stamp_ns);
  m.seq(s.seq);
  m.step_k(s.step_k);
  m.depth_m(s.depth_m);
  m.velocity_mps(s.velocity_mps);
  m.accel_mps2(s.accel_mps2);
  m.has_six_dof(s.has_six_dof);
  m.pose_m_rad(s.pose_m_rad);
  m.twist_mps_rps(s.twist_mps_rps);
  return m;
}

inline stack::StateSample from_msg(const msg::VehicleState& m) {
  stack::StateSample s;
  s.stamp_ns = m.stamp_ns();
  s.seq = m.seq();
  s.step_k = m.step_k();
  s.depth_m = m.depth_m();
  s.velocity_mps = m.velocity_mps();
  s.accel_mps2 = m.accel_mps2();
  s.has_six_dof = m.has_six_dof();
  s.pose_m_rad = m.pose_m_rad();
  s.twist_mps_rps = m.twist_mps_rps();
  return s;
}

/// Every field but the key (vehicle_id), as fill(DepthSetpoint&, ...).
inline void fill(msg::ThrustCommand& m, const stack::ThrustSample& s) {
  m.stamp_ns(s.stamp_ns);
  m.seq(s.seq);
  m.heave_force_n(s.heave_force_n);
  m.mode(to_msg(s.mode));
  m.s_mps(s.s_mps);
  m.state_seq(s.state_seq);
  m.state_step_k(s.state_step_k);
  m.state_stamp_ns(s.state_stamp_ns);
  m.setpoint_seq(s.setpoint_seq);
}

inline msg::ThrustCommand to_msg(const stack::ThrustSample& s, std::string_view vehicle_id) {
  msg::ThrustCommand m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  fill(m, s);
  return m;
}

inline stack::ThrustSample from_msg(const msg::ThrustCommand& m) {
  stack::ThrustSample s;
  s.stamp_ns = m.stamp_ns();
  s.seq = m.seq();
  s.heave_force_n = m.heave_force_n();
  s.mode = from_msg(m.mode());
  s.s_mps = m.s_mps();
  s.state_seq = m.state_seq();
  s.state_step_k = m.state_step_k();
  s.state_stamp_ns = m.state_stamp_ns();
  s.setpoint_seq = m.setpoint_seq();
  return s;
}

inline msg::ThrusterStatus to_msg(const stack::ThrusterStatusSample& s,
                                  std::string_view vehicle_id) {
  msg::ThrusterStatus m;
  m.vehicle_id(detail::bounded<kMaxVehicleIdLength>(vehicle_id));
  m.stamp_ns(s.stamp_ns);
  m.seq(s.seq);
  m.armed(s.armed);
  m.neutral(s.neutral);
  m.saturated(s.saturated);
  m.commanded_force_n(s.commanded_force_n);
  m.applied_force_n(s.applied_force_n);
  m.command_seq(s.command_seq);
  return m;
}

inline stack::ThrusterStatusSample from_msg(const msg::ThrusterStatus& m) {
  stack::ThrusterStatusSample s;
  s.stamp_ns = m.stamp_ns();
  s.seq = m.seq();
  s.armed = m.armed();
  s.neutral = m.neutral();
  s.saturated = m.saturated();
  s.commanded_force_n = m.commanded_force_n();
  s.applied_force_n = m.applied_force_n();
  s.command_seq = m.command_seq();
  return s;
}

}  // namespace uuv::dds

#include "uuv/stack/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "uuv/core/plant.hpp"
#include "uuv/core/thrust_design.hpp"

namespace uuv::stack {

GoalStatusUpdate TrajectoryGeneratorCore::status(const Goal& g, GoalState st,
                                                 std::string reason) const {
  GoalStatusUpdate u;
  u.goal_id = g.id;
  u.state = st;
  u.reason = std::move(reason);
  u.target_depth_m = g.depth_m;
  u.kind = g.kind;
  if (active_ && active_->id == g.id) {
    u.plan_start_ns = plan_start_ns_;
    u.planned_arrival_ns = plan_start_ns_ + from_s(plan_.end_time());
  }
  return u;
}

std::vector<GoalStatusUpdate> TrajectoryGeneratorCore::on_goal(const Goal& g,
                                                               const StateSample* latest) {
  std::vector<GoalStatusUpdate> out;
  if ((active_ && active_->id == g.id) || (pending_ && pending_->id == g.id) ||
      last_rejected_ == g.id)
    return out;  // re-delivery of what we already handle
  if (const std::string why = check_goal(v_, g); !why.empty()) {
    last_rejected_ = g.id;
    out.push_back(status(g, GoalState::Rejected, why));
    return out;
  }
  pending_ = g;
  if (latest) start_plan(g, *latest, out, false);
  return out;
}

void TrajectoryGeneratorCore::start_plan(const Goal& g, const StateSample& s,
                                         std::vector<GoalStatusUpdate>& out, bool replan) {
  // A goal re-delivered to a restarted generator (or replanned) keeps its arrival time.
  double arrival = g.arrival_time_s;
  const bool late = replan || s.stamp_ns - g.stamp_ns > 1'000'000'000;
  Goal use = g;
  if (g.kind == GoalKind::TimedArrival && late) {
    const Nanos t0 = replan ? goal_accept_ns_ : std::max(g.stamp_ns, Nanos{0});
    arrival = g.arrival_time_s - to_s(s.stamp_ns - t0);
  }
  // From the reference (see Options::reference_start_m): a new goal while the vehicle
  // tracks the active plan starts reference_start_delay_ns later, from the active plan's
  // reference at that time. Otherwise (no plan yet, a replan, off the reference): from the
  // measured state, state_start_delay_ns later.
  StateSample from = s;
  const bool on_reference =
      !replan && active_ && o_.reference_start_m > 0 &&
      std::fabs(s.depth_m - reference(s.stamp_ns).depth_m) <= o_.reference_start_m;
  if (on_reference) {
    from.stamp_ns = s.stamp_ns + o_.reference_start_delay_ns;
    const core::Setpoint r = reference(from.stamp_ns);
    from.depth_m = r.depth_m;
    from.velocity_mps = r.velocity_mps;
    from.accel_mps2 = r.accel_mps2;
  } else {
    from.stamp_ns = s.stamp_ns + o_.state_start_delay_ns;
  }
  core::DepthPlan p;
  std::string why;
  bool ok = plan_goal(v_, use, from, arrival, p, why);
  if (!ok && late && g.kind == GoalKind::TimedArrival) {
    // The requested arrival can no longer be met after a restart: arrive as fast as possible.
    use.kind = GoalKind::TimeOptimal;
    ok = plan_goal(v_, use, from, 0.0, p, why);
  }
  pending_.reset();
  if (!ok) {
    last_rejected_ = g.id;
    out.push_back(status(g, GoalState::Rejected, why));
    return;  // keep the current behaviour (active plan, if any)
  }
  if (!replan && !(active_ && active_->id == g.id)) goal_accept_ns_ = s.stamp_ns;
  const bool preempt = active_ && active_->id != g.id && !reached_;
  if (preempt)
    out.push_back(
        status(*active_, GoalState::Aborted, "preempted by goal " + std::to_string(g.id)));
  if (active_ && from.stamp_ns > s.stamp_ns) {  // the active plan runs on until the new one starts
    prev_ = active_;
    prev_plan_ = plan_;
    prev_start_ns_ = plan_start_ns_;
  } else {
    prev_.reset();
  }
  active_ = g;
  plan_ = p;
  plan_start_ns_ = from.stamp_ns;
  decided_at_ns_ = s.stamp_ns;
  ++plan_id_;
  reached_ = false;
  if (!replan) out.push_back(status(g, GoalState::Accepted));
  out.push_back(status(g, GoalState::Active, replan ? "replanned from the current state" : ""));
}

core::Setpoint TrajectoryGeneratorCore::reference(Nanos t) const {
  if (prev_ && t < plan_start_ns_) return prev_plan_.evaluate(to_s(t - prev_start_ns_));
  return plan_.evaluate(to_s(t - plan_start_ns_));
}

void TrajectoryGeneratorCore::on_state(const StateSample& s, std::vector<GoalStatusUpdate>& st) {
  if (pending_) {
    start_plan(*pending_, s, st, false);
  } else if (active_ && s.stamp_ns >= plan_start_ns_) {
    if (std::fabs(s.depth_m - reference(s.stamp_ns).depth_m) > o_.replan_threshold_m)
      start_plan(*active_, s, st, true);  // e.g. after a controller outage
  }
  if (!active_) return;
  if (!reached_ && to_s(s.stamp_ns - plan_start_ns_) >= plan_.end_time()) {
    reached_ = true;
    st.push_back(status(*active_, GoalState::Reached));
  }
}

namespace {
PlanPiece piece(Nanos start_ns, std::uint32_t goal_id, const core::DepthPlan& plan) {
  PlanPiece p;
  p.start_ns = start_ns;
  p.goal_id = goal_id;
  p.plan = plan;
  return p;
}
}  // namespace

PlanMessage TrajectoryGeneratorCore::plan_message() const {
  PlanMessage m;
  m.plan_id = plan_id_;
  m.decided_at_ns = decided_at_ns_;
  if (!active_) return m;
  if (prev_) {
    m.pieces[0] = piece(prev_start_ns_, prev_->id, prev_plan_);
    m.pieces[1] = piece(plan_start_ns_, active_->id, plan_);
    m.piece_count = 2;
  } else {
    m.pieces[0] = piece(plan_start_ns_, active_->id, plan_);
    m.piece_count = 1;
  }
  return m;
}

std::string GoalStatusLog::add(const GoalStatusUpdate& u, double z) {
  const double planned = to_s(u.planned_arrival_ns - u.plan_start_ns);
  char b[512];
  b[0] = '\0';
  switch (u.state) {
    case GoalState::Rejected:
      ++rejected;
      std::snprintf(b, sizeof b, "goal %u rejected (%g m %s): %s", u.goal_id, u.target_depth_m,
                    to_string(u.kind), u.reason.c_str());
      break;
    case GoalState::Accepted:
      ++accepted;
      std::snprintf(b, sizeof b, "goal %u accepted: %g m %s, plan %.3f s from z = %.3f m",
                    u.goal_id, u.target_depth_m, to_string(u.kind), planned, z);
      break;
    case GoalState::Active:
      if (u.reason.empty()) break;  // "replanned from the current state"
      ++replans;
      std::snprintf(b, sizeof b, "goal %u %s: z = %.3f m, new plan %.3f s", u.goal_id,
                    u.reason.c_str(), z, planned);
      break;
    case GoalState::Reached:
      ++reached;
      std::snprintf(b, sizeof b, "goal %u reached: %g m (holding)", u.goal_id, u.target_depth_m);
      break;
    case GoalState::Aborted:
      ++aborted;
      std::snprintf(b, sizeof b, "goal %u aborted: %s", u.goal_id, u.reason.c_str());
      break;
  }
  return b;
}

}  // namespace uuv::stack

#include "uuv/stack/mission_sequencer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "uuv/core/plant.hpp"
#include "uuv/core/thrust_design.hpp"

namespace uuv::stack {

std::optional<Goal> MissionSequencer::current_goal(Nanos now_ns) const {
  if (outcome_ != Outcome::Running || leg_ >= legs_.size()) return std::nullopt;
  const auto& l = legs_[leg_];
  Goal g;
  g.id = goal_id(leg_);
  g.depth_m = l.depth_m;
  g.kind = l.mode;
  g.arrival_time_s = l.arrival_time_s;
  g.stamp_ns = now_ns;
  return g;
}

void MissionSequencer::fail(std::string why) {
  if (outcome_ != Outcome::Running) return;
  outcome_ = Outcome::Failed;
  failure_ = std::move(why);
}

void MissionSequencer::on_status(const GoalStatusUpdate& s) {
  if (outcome_ != Outcome::Running || s.goal_id != goal_id(leg_)) return;
  std::ostringstream os;
  switch (s.state) {
    case GoalState::Rejected:
      os << "leg " << leg_ + 1 << " rejected: " << s.reason;
      fail(os.str());
      break;
    case GoalState::Aborted:
      os << "leg " << leg_ + 1 << " aborted: " << s.reason;
      fail(os.str());
      break;
    case GoalState::Accepted:
    case GoalState::Active:
      if (!accepted_ || s.plan_start_ns != plan_start_) {
        if (!accepted_) leg_start_ = s.plan_start_ns;  // first plan of the leg
        accepted_ = true;
        plan_start_ = s.plan_start_ns;
        planned_arrival_ = s.planned_arrival_ns;
        // A replan (e.g. after an outage) moves the planned arrival; both times are counted
        // from the first plan's start.
        reports_[leg_].planned_s = to_s(planned_arrival_ - leg_start_);
      }
      break;
    case GoalState::Reached:
      accepted_ = true;
      if (!reached_) reached_ns_ = s.stamp_ns;
      reached_ = true;
      break;
  }
}

std::optional<double> MissionSequencer::tracking_error(const StateSample& s,
                                                       std::uint32_t goal) const {
  const SetpointSample *lo = nullptr, *hi = nullptr;
  for (const auto& sp : sp_ring_) {
    if (sp.goal_id != goal || sp.stamp_ns == 0) continue;
    if (sp.stamp_ns <= s.stamp_ns && (lo == nullptr || sp.stamp_ns > lo->stamp_ns)) lo = &sp;
    if (sp.stamp_ns >= s.stamp_ns && (hi == nullptr || sp.stamp_ns < hi->stamp_ns)) hi = &sp;
  }
  if (hi == nullptr) return std::nullopt;
  // The state stamps of a realtime simulator or a depth sensor are its own clock, not the
  // generator's grid: z_d at the state's stamp from the nearer bracketing setpoint,
  // z_d + v_d dt + a_d dt^2 / 2 (dt <= half a period: the error of this is below 0.1 mm even
  // across a bang-bang switch of Plan I/II). An exact stamp match is dt = 0.
  const SetpointSample& n =
      (lo != nullptr && s.stamp_ns - lo->stamp_ns <= hi->stamp_ns - s.stamp_ns) ? *lo : *hi;
  const double dt = to_s(s.stamp_ns - n.stamp_ns);
  const double zd = n.sp.depth_m + n.sp.velocity_mps * dt + 0.5 * n.sp.accel_mps2 * dt * dt;
  return std::fabs(s.depth_m - zd);
}

void MissionSequencer::add_error(std::size_t leg, double err) {
  auto& r = reports_[leg];
  r.max_depth_err_m = std::max(r.max_depth_err_m, err);
  ++r.err_samples;
}

void MissionSequencer::on_setpoint(const SetpointSample& s) {
  sp_ring_[sp_head_] = s;
  sp_head_ = (sp_head_ + 1) % sp_ring_.size();
  for (auto it = err_pending_.begin(); it != err_pending_.end();) {
    if (const auto e = tracking_error(it->first, goal_id(it->second))) {
      add_error(it->second, *e);
      it = err_pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void MissionSequencer::on_command(double u, Nanos stamp) {
  last_cmd_ = std::make_pair(u, stamp);
  if (outcome_ != Outcome::Running || leg_ >= legs_.size() || !accepted_) return;
  auto& r = reports_[leg_];
  r.u_min_n = std::isnan(r.u_min_n) ? u : std::min(r.u_min_n, u);
  r.u_max_n = std::isnan(r.u_max_n) ? u : std::max(r.u_max_n, u);
}

void MissionSequencer::on_state(const StateSample& s) {
  const StateSample prev = last_state_;
  const bool had = have_state_;
  last_state_ = s;
  have_state_ = true;
  if (outcome_ != Outcome::Running || leg_ >= legs_.size()) return;
  const auto& l = legs_[leg_];
  auto& r = reports_[leg_];
  r.target_m = l.depth_m;
  r.kind = l.mode;
  if (!accepted_) return;
  if (had && last_cmd_ && s.stamp_ns > prev.stamp_ns)
    r.energy_j +=
        core::thruster_power_w(energy_, last_cmd_->first) * to_s(s.stamp_ns - prev.stamp_ns);
  if (s.stamp_ns >= plan_start_) {
    ++r.states;
    if (const auto e = tracking_error(s, goal_id(leg_))) {
      add_error(leg_, *e);
    } else {
      err_pending_.emplace_back(s, leg_);
      if (err_pending_.size() > sp_ring_.size())
        err_pending_.pop_front();  // never matched: not counted
    }
  }
  // Arrival: within the depth tolerance and at rest (|v| <= settle velocity); the hold then
  // needs the depth tolerance only. Leaving the tolerance band restarts the arrival.
  const bool inside = std::fabs(s.depth_m - l.depth_m) <= l.tolerance_m;
  if (!inside) {
    within_since_.reset();
  } else if (!within_since_ && std::fabs(s.velocity_mps) <= l.settle_velocity_mps) {
    within_since_ = s.stamp_ns;
  }
  const bool reached = reached_ && (!order_by_stamp_ || reached_ns_ <= s.stamp_ns);
  if (reached && within_since_ && to_s(s.stamp_ns - *within_since_) >= l.hold_s) {
    r.actual_s = to_s(*within_since_ - leg_start_);
    r.done = true;
    ++leg_;
    accepted_ = reached_ = false;
    within_since_.reset();
    if (leg_ == legs_.size()) outcome_ = Outcome::Completed;
    return;
  }
  if (to_s(s.stamp_ns - planned_arrival_) > l.timeout_s) {
    std::ostringstream os;
    os << "leg " << leg_ + 1 << " not reached: " << l.timeout_s
       << " s past the planned arrival, depth " << s.depth_m << " m, target " << l.depth_m << " +- "
       << l.tolerance_m << " m";
    fail(os.str());
  }
}

std::string MissionSequencer::progress() const {
  char buf[200];
  if (outcome_ == Outcome::Completed) return "mission completed";
  if (outcome_ == Outcome::Failed) return "mission failed: " + failure_;
  const auto& l = legs_[std::min(leg_, legs_.size() - 1)];
  const char* phase = !accepted_ ? "waiting for the generator" : (!reached_ ? "moving" : "holding");
  // No "z = nan m" before the first state: consumers parse the depth out of "z = X m".
  if (have_state_)
    std::snprintf(buf, sizeof buf, "leg %zu/%zu -> %.2f m %s: %s, z = %.3f m", leg_ + 1,
                  legs_.size(), l.depth_m, to_string(l.mode), phase, last_state_.depth_m);
  else
    std::snprintf(buf, sizeof buf, "leg %zu/%zu -> %.2f m %s: %s, no vehicle state yet", leg_ + 1,
                  legs_.size(), l.depth_m, to_string(l.mode), phase);
  return buf;
}

void CommandInterleaver::before_state(Nanos stamp_ns, MissionSequencer& seq) {
  while (!pending_.empty() && pending_.front().state_stamp_ns < stamp_ns) {
    seq.on_command(pending_.front().heave_force_n, pending_.front().stamp_ns);
    pending_.pop_front();
  }
}

void CommandInterleaver::after_states(Nanos latest_ns, MissionSequencer& seq) {
  while (!pending_.empty() &&
         (pending_.front().state_stamp_ns <= latest_ns || pending_.size() > max_)) {
    seq.on_command(pending_.front().heave_force_n, pending_.front().stamp_ns);
    pending_.pop_front();
  }
}

std::string format_leg_table(const std::vector<MissionLegSpec>& legs,
                             const std::vector<LegReport>& reps) {
  auto num = [](double v, const char* fmt) {
    char b[32];
    if (!std::isfinite(v)) return std::string("-");
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  char line[256];
  std::snprintf(line, sizeof line, "%-4s %11s  %-14s %12s %11s %21s %18s %11s\n", "leg",
                "target [m]", "mode", "planned [s]", "actual [s]", "max |depth err| [mm]",
                "thrust range [N]", "energy [J]");
  std::string out = line;
  double total_e = 0;
  for (std::size_t i = 0; i < legs.size() && i < reps.size(); ++i) {
    const auto& r = reps[i];
    const std::string range = std::isfinite(r.u_min_n) && std::isfinite(r.u_max_n)
                                  ? num(r.u_min_n, "%.1f") + " .. " + num(r.u_max_n, "%.1f")
                                  : "-";
    std::snprintf(line, sizeof line, "%-4zu %11.2f  %-14s %12s %11s %21s %18s %11s\n", i + 1,
                  legs[i].depth_m, to_string(legs[i].mode), num(r.planned_s, "%.2f").c_str(),
                  num(r.actual_s, "%.2f").c_str(), num(1e3 * r.max_depth_err_m, "%.1f").c_str(),
                  range.c_str(), num(r.energy_j, "%.1f").c_str());
    out += line;
    total_e += r.energy_j;
  }
  std::snprintf(line, sizeof line, "total energy %.1f J\n", total_e);
  return out + line;
}

}  // namespace uuv::stack

#include "uuv/stack/goal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "uuv/core/plant.hpp"
#include "uuv/core/thrust_design.hpp"

namespace uuv::stack {

std::string check_goal(const core::VehicleParams& v, const Goal& g) {
  std::ostringstream os;
  if (g.id == 0) return "goal_id 0 is reserved";
  if (!std::isfinite(g.depth_m)) {
    os << "depth_m is not a finite number (" << g.depth_m << ")";
    return os.str();
  }
  if (g.depth_m < 0) {
    os << "depth_m " << g.depth_m << " is negative (above the surface)";
    return os.str();
  }
  if (g.depth_m > v.max_depth_m) {
    os << "depth_m " << g.depth_m << " is beyond the configured maximum depth " << v.max_depth_m
       << " m (operation.max_depth)";
    return os.str();
  }
  if (g.kind == GoalKind::TimedArrival &&
      !(std::isfinite(g.arrival_time_s) && g.arrival_time_s > 0)) {
    os << "arrival_time_s must be a finite number > 0 for a timed arrival (got " << g.arrival_time_s
       << ")";
    return os.str();
  }
  return {};
}

bool plan_goal(const core::VehicleParams& v, const Goal& g, const StateSample& from,
               double arrival_time_s, core::DepthPlan& plan, std::string& reason) {
  core::ForcePair forces = g.kind == GoalKind::EnergySaving ? v.energy_saving : v.time_optimal;
  const core::PlanStart start{0.0, from.depth_m, from.velocity_mps};
  if (g.kind == GoalKind::TimedArrival) {
    // Ch. 5.1: the forces for the requested time with the time-optimal pair's gamma.
    const double N = v.model.N_n;
    const double gamma = (v.time_optimal.u2_n - N) / (N - v.time_optimal.u1_n);
    core::ThrustDesign d;
    if (!core::design_thrust(v.model, v.trajectory, start, g.depth_m, arrival_time_s, gamma,
                             v.limits, d, reason))
      return false;
    forces = d.forces;
  }
  const auto e = core::DepthPlan::compute(v.model, forces, v.trajectory, start, g.depth_m, plan);
  if (e != core::PlanError::Ok) {
    reason = core::describe(e);
    return false;
  }
  return true;
}

}  // namespace uuv::stack

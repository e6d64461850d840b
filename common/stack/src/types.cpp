#include "uuv/stack/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "uuv/core/plant.hpp"
#include "uuv/core/thrust_design.hpp"

namespace uuv::stack {

const char* to_string(GoalKind k) {
  switch (k) {
    case GoalKind::TimeOptimal:
      return "time-optimal";
    case GoalKind::EnergySaving:
      return "energy-saving";
    case GoalKind::TimedArrival:
      return "timed";
  }
  return "?";
}
const char* to_string(GoalState s) {
  switch (s) {
    case GoalState::Accepted:
      return "accepted";
    case GoalState::Rejected:
      return "rejected";
    case GoalState::Active:
      return "active";
    case GoalState::Reached:
      return "reached";
    case GoalState::Aborted:
      return "aborted";
  }
  return "?";
}
const char* to_string(ControlMode m) {
  switch (m) {
    case ControlMode::Idle:
      return "idle";
    case ControlMode::Tracking:
      return "tracking";
    case ControlMode::Hold:
      return "hold";
    case ControlMode::FailsafeNoState:
      return "failsafe-no-state";
    case ControlMode::FailsafeNoSetpoint:
      return "failsafe-no-setpoint";
  }
  return "?";
}

}  // namespace uuv::stack

#include "goal_request.hpp"

#include <chrono>
#include <cstdlib>

namespace uuv::goal {

bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

std::optional<stack::GoalKind> parse_mode(const std::string& mode) {
  if (mode == "time-optimal") return stack::GoalKind::TimeOptimal;
  if (mode == "energy-saving") return stack::GoalKind::EnergySaving;
  if (mode == "timed") return stack::GoalKind::TimedArrival;
  return std::nullopt;
}

std::uint32_t time_based_id() {
  const auto wall = std::chrono::system_clock::now().time_since_epoch();
  const auto ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(wall).count());
  const auto id = static_cast<std::uint32_t>(ms & 0xffffffffu);
  return id < 1'000'000 ? id + 1'000'000 : id;
}

bool make_goal(const Request& request, stack::Goal& goal, std::string& error) {
  stack::Goal g;
  if (!parse_double(request.depth, g.depth_m)) {
    error = "depth '" + request.depth + "' is not a number";
    return false;
  }
  const auto kind = parse_mode(request.mode);
  if (!kind) {
    error = "mode '" + request.mode + "' is not one of time-optimal, energy-saving, timed";
    return false;
  }
  g.kind = *kind;
  g.arrival_time_s = request.arrival_time_s;
  g.id = request.goal_id != 0 ? request.goal_id : time_based_id();
  g.seq = 1;
  goal = g;
  return true;
}

stack::Nanos goal_stamp_ns(bool lockstep, stack::Nanos latest_state_stamp_ns,
                           stack::Nanos wall_ns) {
  return lockstep ? latest_state_stamp_ns : wall_ns;
}

}  // namespace uuv::goal

// How a depth goal request becomes the stack::Goal that is sent on uuv/depth_goal: the rules
// of uuv_goal, shared by every sender (uuv_goal's command line, uuv_bridge's clientPublish),
// so that a goal means the same thing whichever way it was sent.
//
//   depth:   parsed with std::strtod ("nan", "inf" and "-inf" are numbers here: whether a
//            goal is acceptable is the generator's rule, stack::check_goal);
//   mode:    "time-optimal" | "energy-saving" | "timed";
//   arrival: seconds from the plan start (timed only);
//   id:      given, or time based (never 0, never below 1'000'000);
//   seq 1;   the stamp is the sender's clock (goal_stamp_ns).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "uuv/stack/types.hpp"

namespace uuv::goal {

/// std::strtod over the whole text; false when it is not a number (empty, trailing text).
bool parse_double(const std::string& text, double& out);

/// "time-optimal" | "energy-saving" | "timed"; nullopt otherwise.
std::optional<stack::GoalKind> parse_mode(const std::string& mode);

/// A goal id from the wall clock (milliseconds, 32 bits, never 0 nor below 1'000'000, which
/// a mission with an explicit --goal-id-base is likely to use).
std::uint32_t time_based_id();

struct Request {
  std::string depth;  ///< text, parsed with parse_double
  std::string mode = "time-optimal";
  double arrival_time_s = 0;
  std::uint32_t goal_id = 0;  ///< 0: time based
};

/// The goal of a request (stamp_ns left 0: see goal_stamp_ns). On a bad field returns false
/// and `error` names it ("depth '...' is not a number", "mode '...' is not one of ...").
bool make_goal(const Request& request, stack::Goal& goal, std::string& error);

/// The stamp of a goal sent now: the wall clock in realtime; in lockstep the latest vehicle
/// state stamp the sender has seen (0 when it has seen none).
stack::Nanos goal_stamp_ns(bool lockstep, stack::Nanos latest_state_stamp_ns, stack::Nanos wall_ns);

}  // namespace uuv::goal

// Loading of mission files (configs/missions/*.yaml): an ordered list of depth goals.
//
// Schema:
//   name:     TEXT                                   optional; default: the file's stem
//   defaults: {hold, tolerance, timeout}             optional section, each key optional
//   legs:                                            required, at least one
//     - depth:        METRES      required, finite, >= 0 (positive down)
//       mode:         time-optimal | energy-saving | timed            required
//       arrival_time: SECONDS     required iff mode is timed (forbidden otherwise), > 0;
//                                 a duration counted from the start of the leg
//       hold:         SECONDS     >= 0: time to stay at the goal once reached
//       tolerance:    METRES      > 0: |z - depth| that counts as "reached"
//       timeout:      SECONDS     > 0: the leg aborts if the goal is not reached within
//                                 its planned duration + timeout
// hold/tolerance/timeout fall back to `defaults`, then to the built-ins below.
// Feasibility of a goal for a vehicle (operation.max_depth, a timed arrival that is too
// short, a zero-length leg) is checked by the trajectory generator, not here.
// Every problem throws ConfigError ("FILE:LINE: KEY: message"), KEY being the element path
// of the leg, e.g. "legs[2].arrival_time".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uuv/config/yaml_util.hpp"
#include "uuv/core/params.hpp"
#include "uuv/stack/stack.hpp"

namespace uuv::config {

/// What a leg asks of the trajectory generator: the stack's goal kinds
/// ("time-optimal", "energy-saving", "timed"; to_string gives the file spelling).
using GoalKind = stack::GoalKind;
using stack::to_string;

/// The core plan mode of a leg; nullopt for TimedArrival.
std::optional<core::Mode> core_mode(GoalKind kind) noexcept;

/// Built-in fallbacks when neither the leg nor `defaults` gives a value.
inline constexpr double kDefaultHoldS = 2.0;
inline constexpr double kDefaultToleranceM = 0.05;
inline constexpr double kDefaultTimeoutS = 30.0;

/// One leg: the stack's leg specification plus where it stands in the file.
struct MissionLeg : stack::MissionLegSpec {
  int line = 0;  ///< line of the leg in the file (1-based)
};

struct MissionSpec {
  std::string name;
  std::vector<MissionLeg> legs;  ///< never empty
  std::string file;              ///< the file name used in messages (the path as given)
};

/// Loads and validates a mission file.
MissionSpec load_mission(const std::string& path);
/// Same, from YAML text; `name_for_errors` stands for the file name in messages (and gives
/// the default mission name).
MissionSpec parse_mission(const std::string& yaml_text, const std::string& name_for_errors);
/// Reads a mission from an already parsed map (e.g. a section embedded in another file; key
/// paths in messages are then prefixed by root.path()).
MissionSpec read_mission(const Node& root);

}  // namespace uuv::config

// Reading a uuv_bag recording (MCAP, omgidl schemas, CDR payloads) into an ident::DiveRecord
// with uuv::mcap's reader (indexed, or a linear scan of a file without summary, e.g. after
// kill -9 of the recorder) and decoder (the RECORDED schema decodes, as `uuv_bag export`).
//   depth:  uuv/vehicle_state  stamp_ns, depth_m, velocity_mps
//   force:  uuv/thruster_status applied_force_n (what the driver applied) where the vehicle
//           has it at (about) the command rate; when the status is sparser (the driver and
//           the simulator publish it at 10 Hz), every uuv/thrust_command heave_force_n clamped
//           to the thrust limits, and 0 N while the latest status says neutral (not armed,
//           watchdog); with no status at all the commands as they are
// Only samples of `vehicle_id`; times are seconds from the first state's stamp_ns (the
// source clock: wall clock in realtime, simulated time in lockstep).
#pragma once

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "uuv/ident/estimator.hpp"

namespace uuv::ident_cli {

enum class ForceSource { Auto, Status, Command };

struct RecordingInfo {
  std::string index;               ///< "indexed" or "scanned (...)"
  std::set<std::string> vehicles;  ///< vehicle ids seen on the state/force topics
  std::uint64_t states = 0;
  std::uint64_t statuses = 0;
  std::uint64_t commands = 0;
  std::uint64_t undecodable = 0;
  std::string force_topic;  ///< the topic the force came from
  double t0_ns = 0;
  std::vector<std::string> warnings;
};

/// The thrust limits the applied force is clamped to (the vehicle file's thrust.limits).
struct ForceLimits {
  double low_n = -INFINITY, high_n = INFINITY;
};

/// False with `error` (exit 1 material: the recording cannot be used) or true with `out`.
bool read_recording(const std::string& path, const std::string& vehicle_id, ForceSource src,
                    ident::DiveRecord& out, RecordingInfo& info, std::string& error,
                    const ForceLimits& limits = {});

}  // namespace uuv::ident_cli

// The trust boundary of the stack's inputs. Every sample a service takes
// from DDS passes one of these guards BEFORE it reaches uuv::stack; a rejected sample is
// dropped, counted by reason and (rate limited by RejectLog) logged by the caller.
//
// Pure C++17 on the plain types of uuv::core / uuv::stack: no DDS, no I/O, and nothing
// allocates per sample after construction (fixed writer table, static detail strings).
//
// Checks, in this order (the first failing one names the reason):
//   1. non_finite  every double of the sample is finite (no NaN, no +-inf)
//   2. envelope    the physical envelope of the vehicle file (Envelope::from_vehicle)
//   3. sequence    per writer (DDS GUID): seq strictly increasing (duplicates and regressions
//                  rejected) and no time travel (stamp not earlier than the writer's latest
//                  accepted stamp)
//   4. stale       stamp older than now - max_age
//   5. future      stamp later than now + max_future
//   6. innovation  (states only) the state disagrees with the prediction from the last
//                  accepted state (InnovationGate)
// Re-acquisition, so no writer or vehicle is locked out forever:
//   - writer restart: a writer whose seq goes back (e.g. restarts at 1 under the same GUID)
//     is re-acquired when nothing at all was received from it for restart_after_ns (default
//     = max_age_ns); its seq/stamp history is then forgotten. A new GUID is a new writer.
//   - state track: when no state was accepted for max_age_ns (sensor restart, long dropout)
//     the innovation track is stale and the next state passing checks 1-5 starts a new one.
//   - the writer table holds kMaxWriters writers; a new writer replaces the one heard from
//     least recently.
// Only accepted samples update the writer records and the track.
#pragma once

#include <array>
#include <cstdint>

#include "uuv/core/params.hpp"
#include "uuv/stack/plan.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::guard {

using Nanos = std::int64_t;

enum class Reason : std::uint8_t {
  kNonFinite,
  kEnvelope,
  kSequence,
  kStale,
  kFuture,
  kInnovation,
  kCount
};
inline constexpr std::size_t kReasonCount = static_cast<std::size_t>(Reason::kCount);
/// "non_finite", "envelope", "sequence", "stale", "future", "innovation" (report keys).
const char* to_string(Reason r) noexcept;

/// DDS GUID of the writer (16 bytes: prefix + entity id). All zero = unknown writer (still a
/// writer of its own: every sample without a GUID shares one record).
struct WriterId {
  std::array<std::uint8_t, 16> bytes{};
  bool operator==(const WriterId& o) const noexcept { return bytes == o.bytes; }
  bool operator!=(const WriterId& o) const noexcept { return !(*this == o); }
};

/// The verdict on one sample. `detail` is static text naming the field and the rule.
struct Verdict {
  bool ok = true;
  Reason reason = Reason::kCount;
  const char* detail = "";
  explicit operator bool() const noexcept { return ok; }
};

/// Accepted / rejected-by-reason counts of one guard (for the report's rejected_inputs).
class Counters {
 public:
  void add(Reason r) noexcept {
    ++n_[static_cast<std::size_t>(r) < kReasonCount ? static_cast<std::size_t>(r) : 0];
  }
  void add_accepted() noexcept { ++accepted_; }
  std::uint64_t count(Reason r) const noexcept {
    return static_cast<std::size_t>(r) < kReasonCount ? n_[static_cast<std::size_t>(r)] : 0;
  }
  /// Rejected samples, all reasons.
  std::uint64_t total() const noexcept;
  std::uint64_t accepted() const noexcept { return accepted_; }

 private:
  std::array<std::uint64_t, kReasonCount> n_{};
  std::uint64_t accepted_ = 0;
};

/// Physical envelope of the vehicle, from its file. Margins (documented, derived from the
/// model a z'' + b z'|z'| + N = u + d of Eqs. 9/88 with the uncertainty of Eqs. 89-92):
///   min_depth = -kSurfaceMargin (1 m above the water: emerged hull, waves, sensor offset)
///   max_depth = operation.max_depth + max(1 m, 5 % of max_depth)
///   v_t       = sqrt((u_max + |N| + dN + D) / (b - db))   the terminal velocity at full thrust
///               (u_max = max(|u_l|, |u_h|)); max_speed = kSpeedFactor * v_t
///   max_accel = kAccelFactor * (u_max + |N| + dN + D + (b + db) max_speed^2) / (a - da)
///               (full thrust plus the drag at max_speed, the lightest a of the interval)
///   force     = [u_l, u_h] widened by kForceTolerance * max(1, |u|) (rounding only)
/// Seed vehicle (seamor.yaml): depth [-1, 315] m, v_t 1.63 m/s, max_speed 3.27 m/s,
/// max_accel 21.8 m/s^2, force [-100, 100] N (+-1e-6 N).
struct Envelope {
  double min_depth_m = -1.0;
  double max_depth_m = 315.0;
  double max_speed_mps = 3.3;
  double max_accel_mps2 = 21.8;
  double force_low_n = -100.0;
  double force_high_n = 100.0;

  static constexpr double kSurfaceMargin = 1.0;
  static constexpr double kSpeedFactor = 2.0;
  static constexpr double kAccelFactor = 2.0;
  static constexpr double kForceTolerance = 1e-8;

  static Envelope from_vehicle(const core::VehicleParams& v) noexcept;
};

/// Stamp rules against the receiver's stack clock `now_ns` (realtime: the wall clock;
/// lockstep: the stack clock, i.e. the latest accepted state's stamp).
struct TimeRules {
  Nanos max_age_ns = 500'000'000;     ///< stale: stamp < now - max_age
  Nanos max_future_ns = 100'000'000;  ///< future: stamp > now + max_future
  Nanos restart_after_ns = 0;         ///< writer silence that re-acquires it (0: = max_age_ns)
  Nanos restart_after() const noexcept {
    return restart_after_ns > 0 ? restart_after_ns : max_age_ns;
  }
};

/// Innovation gate of the state track: a kinematic prediction from the last accepted state
/// (z0, v0, t0) with the envelope's acceleration bound A (|z''| <= A follows from the model
/// of Eq. 9/88 under any admissible thrust, see Envelope), dt = stamp - t0:
///   |z - (z0 + v0 dt)| <= position_tolerance_m + velocity_tolerance_mps |dt| + A dt^2 / 2
///   |v - v0|           <= velocity_tolerance_mps + A |dt|
/// The tolerances cover the measurement noise of both samples (the defaults are ~25 sigma of
/// a 2 mm / 1 cm/s sensor) and a bounded velocity error of the old state. At 100 Hz the
/// position window is 0.10 m + 3 mm + 1.2 mm: a 0.5 m jump is rejected; after a gap of dt the
/// window widens with dt and a stale track (no accepted state for max_age) re-acquires.
struct InnovationGate {
  bool enabled = true;
  double position_tolerance_m = 0.10;
  double velocity_tolerance_mps = 0.30;
};

/// Per-writer sequence/stamp records, fixed capacity (no allocation).
class WriterTable {
 public:
  static constexpr std::size_t kMaxWriters = 8;
  /// Order checks of one sample of writer `w`: seq strictly increasing, stamp not earlier
  /// than the writer's latest accepted stamp - back_window_ns. Re-acquires a restarted writer
  /// (see the file comment). Marks the writer as heard from at now_ns. Does not record.
  Verdict check(const WriterId& w, std::uint64_t seq, Nanos stamp_ns, Nanos back_window_ns,
                Nanos restart_after_ns, Nanos now_ns) noexcept;
  /// Marks writer `w` as heard from at now_ns (a sample rejected before the order checks).
  void heard(const WriterId& w, Nanos now_ns) noexcept;
  /// Records an accepted sample (after every check passed).
  void accept(const WriterId& w, std::uint64_t seq, Nanos stamp_ns) noexcept;
  std::size_t size() const noexcept;
  /// How many times a writer was re-acquired after a restart.
  std::uint64_t restarts() const noexcept { return restarts_; }

 private:
  struct Record {
    bool used = false, has_accepted = false;
    WriterId id{};
    std::uint64_t last_seq = 0;
    Nanos last_stamp_ns = 0;  ///< latest accepted stamp (max)
    Nanos last_heard_ns = 0;  ///< receiver time of the latest sample, accepted or not
  };
  Record& find_or_add(const WriterId& w, Nanos now_ns) noexcept;
  Record* find(const WriterId& w) noexcept;
  std::array<Record, kMaxWriters> rec_{};
  std::uint64_t restarts_ = 0;
};

/// vehicle_state at the generator, controller and planner.
class StateGuard {
 public:
  StateGuard(const Envelope& env, const TimeRules& time, const InnovationGate& gate = {}) noexcept
      : env_(env), time_(time), gate_(gate) {}
  /// Checks one sample; records it (writer seq/stamp, innovation track) if accepted.
  Verdict check(const stack::StateSample& s, const WriterId& w, Nanos now_ns) noexcept;
  const Counters& counters() const noexcept { return counters_; }
  const WriterTable& writers() const noexcept { return writers_; }
  /// How many times the innovation track was (re)acquired (1 after the first state).
  std::uint64_t track_acquisitions() const noexcept { return acquisitions_; }
  const Envelope& envelope() const noexcept { return env_; }

 private:
  Verdict check_values(const stack::StateSample& s) noexcept;
  Verdict check_order(const stack::StateSample& s, const WriterId& w, Nanos now_ns) noexcept;
  Envelope env_;
  TimeRules time_;
  InnovationGate gate_;
  Counters counters_;
  WriterTable writers_;
  bool track_ = false;
  double z0_ = 0, v0_ = 0;
  Nanos t0_ = 0;
  std::uint64_t acquisitions_ = 0;
};

/// depth_setpoint, the controller's observation of the reference it tracked, at its monitors
/// (the mission planner): stamped with the state it answers, so the same stamp rules as a
/// state. Envelope: depth, |velocity| <= max_speed, |accel| <= max_accel, designed thrust
/// within the force range; valid_until >= stamp.
class SetpointGuard {
 public:
  SetpointGuard(const Envelope& env, const TimeRules& time) noexcept : env_(env), time_(time) {}
  Verdict check(const stack::SetpointSample& s, const WriterId& w, Nanos now_ns) noexcept;
  const Counters& counters() const noexcept { return counters_; }
  const WriterTable& writers() const noexcept { return writers_; }

 private:
  Verdict check_values(const stack::SetpointSample& s) noexcept;
  Verdict check_order(const stack::SetpointSample& s, const WriterId& w, Nanos now_ns) noexcept;
  Envelope env_;
  TimeRules time_;
  Counters counters_;
  WriterTable writers_;
};

/// The envelope of a received plan (uuv/depth_plan, after dds::plan_from_msg checked its
/// layout): every piece's target and every arc's start depth within [min_depth, max_depth],
/// every arc's designed thrust within [force_low, force_high] (+ rounding tolerance). A plan
/// is a decision, not a stream: its sequence and stamps are the stack::Reference's business
/// (an older decision is ignored there). Returns nullptr when it passes, else static text
/// naming the field and the rule.
const char* check_plan(const Envelope& env, const stack::PlanMessage& p) noexcept;

/// thrust_command at the driver / simulator: heave force within [force_low, force_high]
/// (+ rounding tolerance), s finite, seq/stamp rules.
class CommandGuard {
 public:
  CommandGuard(const Envelope& env, const TimeRules& time) noexcept : env_(env), time_(time) {}
  Verdict check(const stack::ThrustSample& c, const WriterId& w, Nanos now_ns) noexcept;
  const Counters& counters() const noexcept { return counters_; }
  const WriterTable& writers() const noexcept { return writers_; }

 private:
  Verdict check_values(const stack::ThrustSample& c) noexcept;
  Verdict check_order(const stack::ThrustSample& c, const WriterId& w, Nanos now_ns) noexcept;
  Envelope env_;
  TimeRules time_;
  Counters counters_;
  WriterTable writers_;
};

/// Rate-limited log decision: true at most once per `period_ns` per reason (the caller
/// logs). After should_log(r, ...) returned true, suppressed(r) is how many calls for r
/// returned false between the previous true and this one ("... and N more").
class RejectLog {
 public:
  explicit RejectLog(Nanos period_ns) noexcept : period_(period_ns) {}
  bool should_log(Reason r, Nanos now_ns) noexcept;
  std::uint64_t suppressed(Reason r) const noexcept;

 private:
  Nanos period_;
  std::array<bool, kReasonCount> ever_{};
  std::array<Nanos, kReasonCount> last_{};
  std::array<std::uint64_t, kReasonCount> pending_{}, shown_{};
};

}  // namespace uuv::guard

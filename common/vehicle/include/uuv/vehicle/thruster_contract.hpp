// The thruster contract: the ONE place where a received heave-force command becomes the
// force the thrusters apply (ros2_control style). Pure C++17, no DDS, no I/O; nothing
// allocates after construction. The thruster driver's hardware backends (log, serial,
// pca9685) and the plant simulator's plant sit behind the same contract, so the rest of
// the stack cannot tell the simulator from the vehicle.
//
// Names along the path: the command's field is `heave_force_n` (msg::ThrustCommand); the
// contract qualifies it as `commanded_heave_force_n` (what the last accepted command
// asked) and `applied_heave_force_n` (what the thrusters are told to give after the clamp
// and the allocation). SI units, heave force positive DOWN (+z).
//
// Lifecycle (one value per tick, `mode` of ThrusterOutput / status):
//   disarmed  the contract was built with arm = false: the output stays NEUTRAL (0 N) for
//             its whole life; commands are counted but never applied.
//   arming    arm = true, for arm_delay_ns after start(): NEUTRAL output, so the thrusters
//             (ESCs) see a neutral signal before any thrust; then armed.
//   neutral   armed, but no command yet, the last one is older than the watchdog timeout,
//             or the last command is not finite: NEUTRAL output. Entering it from active
//             because commands stopped is a neutral event ("thrust commands lost").
//   active    armed with a fresh, finite command: output = the clamped command.
// Transitions: disarmed is final; arming -> neutral at start + arm_delay; neutral <->
// active with the commands. Before the first command the output is NEUTRAL in every mode
// (a safe default: what the backend outputs before any message arrives).
//
// The command watchdog (the only one; stack::CommandWatchdog is gone) of the driver and the
// simulator): a command is fresh while now - received <= watchdog_ns. The caller chooses
// the clock: the driver and the realtime simulator pass the monotonic clock; the lockstep
// simulator passes simulated time (then arming and the watchdog are deterministic).
// Only ACCEPTED commands may be fed to on_command() (after the trust boundary): a stream
// of rejected commands is a lost stream.
//
// The ONE clamp: applied = clamp(commanded, [limit_low_n, limit_high_n]) (the vehicle's
// thrust limits, core::ThrustLimits), then — with a thruster table — the allocation over
// the vertical thrusters (uuv::vehicle::allocate: direction-preserving saturation), whose
// achieved heave force is the applied force. `saturated` = the clamp or the allocation
// changed the command.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "uuv/vehicle/line_protocol.hpp"
#include "uuv/vehicle/thrusters.hpp"

namespace uuv::vehicle {

using Nanos = std::int64_t;

enum class Lifecycle : std::uint8_t { kDisarmed, kArming, kNeutral, kActive };
const char* to_string(Lifecycle m) noexcept;  ///< "disarmed" | "arming" | "neutral" | "active"

struct ContractParams {
  double limit_low_n = -100.0;  ///< vehicle thrust limits [N] (low < 0 < high)
  double limit_high_n = 100.0;
  bool arm = false;                     ///< false: disarmed for the whole run
  Nanos arm_delay_ns = 1'000'000'000;   ///< neutral output before arming [ns], >= 0
  Nanos watchdog_ns = 25'000'000;       ///< command timeout [ns], > 0 (handover_watchdog_ns)
  std::vector<ThrusterSpec> thrusters;  ///< optional allocation table (empty: none)
  /// Empty when valid, else a message naming the field.
  std::string validate() const;
};

/// The default command watchdog of a realtime thrust consumer (driver, simulator) whose
/// commands arrive over EXCLUSIVE ownership with a requested deadline of `deadline_ns` and a
/// control period `period_ns`. When the owning controller dies or hangs, the consumer's
/// reader hands the instance over one deadline after the owner's last command, and the hot
/// standby's next command follows within one period; one more period covers delivery and
/// timer latency. So a handover within one deadline never passes through neutral:
///   watchdog = deadline + 2 periods   (25 + 20 = 45 ms at 100 Hz, deadline 2.5 periods).
/// A watchdog equal to the deadline (the former default) expired on every handover. It stays
/// the only bound on how long the last command is held when every writer is gone (the
/// failsafe against unprotected DDS disconnect messages, CVE-2023-50257). Non-positive
/// inputs give 0 (ContractParams::validate then rejects it).
Nanos handover_watchdog_ns(Nanos deadline_ns, Nanos period_ns) noexcept;

/// The operator's arming and watchdog choices: the same options, with the same meaning and
/// defaults, for every thrust consumer (uuv_thruster_driver and uuv_plant_simulator:
/// --arm, --arm-delay, --command-watchdog). Without `arm` the thrusters are never armed,
/// whether they are real or simulated.
struct ArmingOptions {
  bool arm = false;                ///< false: neutral output for the whole run
  double arm_delay_s = 1.0;        ///< neutral output after start, before arming [s], >= 0
  double command_watchdog_ms = 0;  ///< > 0: the command watchdog [ms]; 0: the timing's rule
};

/// The clock the contract's arm delay and watchdog run on.
enum class ContractClock : std::uint8_t {
  kWall,       ///< the monotonic clock: hardware, and the realtime simulator
  kSimulated,  ///< simulated time: the lockstep simulator (arming and watchdog deterministic)
};

/// When commands are expected: the command reader's timing as the service runs it.
struct ContractTiming {
  bool lockstep = false;
  Nanos period_ns = 10'000'000;    ///< control period [ns]
  Nanos deadline_ns = 25'000'000;  ///< requested deadline of the command reader [ns]
  ContractClock clock = ContractClock::kWall;
};

/// The lockstep wall-clock bound: the periodic_lockstep profile's deadline. In lockstep
/// commands come at the stack's pace, not the period's, so a wall-clock watchdog of a few
/// periods would fire whenever the stack is slower than real time.
inline constexpr Nanos kLockstepWallWatchdogNs = 1'000'000'000;

/// The command watchdog, one rule for every consumer:
///  - an explicit command_watchdog_ms wins;
///  - realtime: handover_watchdog_ns(deadline, period) (a hot-standby handover never passes
///    through neutral);
///  - lockstep on simulated time: one deadline of simulated time (the simulator steps once
///    per answered state, so it sees a gap only when commands are rejected);
///  - lockstep on the wall clock: max(deadline, kLockstepWallWatchdogNs).
Nanos command_watchdog_ns(const ArmingOptions& arming, const ContractTiming& timing) noexcept;

/// The ONE construction of the contract's parameters (the driver and the simulator both
/// call it): the vehicle's thrust limits, the arming options, the watchdog rule above and
/// the optional allocation table of the driver config.
ContractParams contract_params(double limit_low_n, double limit_high_n, const ArmingOptions& arming,
                               const ContractTiming& timing, std::vector<ThrusterSpec> thrusters);

/// What the backend gets on every tick.
struct ThrusterOutput {
  Nanos t_ns = 0;                      ///< the caller's clock at this tick [ns]
  double commanded_heave_force_n = 0;  ///< last accepted command (0 before the first) [N]
  double applied_heave_force_n = 0;    ///< after the clamp and the allocation [N]
  bool armed = false;
  bool neutral = true;     ///< output forced to neutral (mode != active)
  bool saturated = false;  ///< the clamp or the allocation changed it
  Lifecycle mode = Lifecycle::kDisarmed;
  std::uint64_t command_seq = 0;  ///< seq of the last command applied (0 = none)
  // With a thruster table only: per thruster, in table order (neutral: all 0 N).
  std::size_t thrusters = 0;
  std::array<double, kMaxThrusters> thrust_n{};  ///< own force of thruster i [N]
};

/// PWM pulse widths of an output through the thrust curve: the neutral pulse on every
/// thruster whenever the output is neutral (disarmed, arming, no/stale command), else
/// curve.pulse_us_rounded(thrust_n[i]). Entries beyond out.thrusters are 0.
std::array<std::uint16_t, kMaxThrusters> pulse_widths_us(const ThrusterOutput& out,
                                                         const ThrustCurve& curve);

/// The serial ESC bridge's sentence of one output, `$PWM,<seq>,<us_1>..<us_n>*HH`
/// (line_protocol.hpp) with the pulse widths of pulse_widths_us, seq counting from 0: what
/// the thruster driver's serial backend writes, and what a test feeds the ESC bridge
/// emulation with.
class PwmSentenceEncoder {
 public:
  /// Throws std::invalid_argument for an invalid curve.
  PwmSentenceEncoder(const ThrustCurveParams& curve, std::size_t channels);
  /// Encodes `out` into buf; returns the length (0 when it does not fit). The sequence
  /// number advances on every call, also on a failed one (the bridge counts the gap).
  std::size_t encode(const ThrusterOutput& out, char* buf, std::size_t cap);

 private:
  ThrustCurve curve_;
  std::size_t channels_;
  std::uint32_t seq_ = 0;
};

/// Where the output of each tick goes: a hardware transport (log, serial, pca9685) or the
/// simulated plant. A backend only transports the already-limited output; it owns no
/// safety logic.
class ThrusterBackend {
 public:
  virtual ~ThrusterBackend() = default;
  virtual const char* name() const = 0;
  /// Sends one output sample; called once per tick, must not block.
  virtual void write(const ThrusterOutput& out) = 0;
  /// Called once at exit after the last write: a hardware backend leaves the thrusters
  /// neutral, a file backend flushes.
  virtual void close() = 0;
  /// Outputs that could not be delivered (serial buffer full, I2C write failed).
  virtual std::uint64_t errors() const { return 0; }
};

/// Test backend: mirrors every command to its state (ros2_control's mock component).
class MockBackend final : public ThrusterBackend {
 public:
  const char* name() const override { return "mock"; }
  void write(const ThrusterOutput& out) override {
    last_ = out;
    ++writes_;
    if (!out.neutral) ever_thrust_ = true;
    if (out.applied_heave_force_n != 0.0 && !out.armed) thrust_while_disarmed_ = true;
  }
  void close() override { closed_ = true; }
  /// The state: the heave force the "thrusters" give now (= the last applied force).
  double heave_force_n() const { return last_.applied_heave_force_n; }
  const ThrusterOutput& last() const { return last_; }
  std::uint64_t writes() const { return writes_; }
  bool closed() const { return closed_; }
  bool ever_thrust() const { return ever_thrust_; }
  bool thrust_while_disarmed() const { return thrust_while_disarmed_; }

 private:
  ThrusterOutput last_{};
  std::uint64_t writes_ = 0;
  bool closed_ = false, ever_thrust_ = false, thrust_while_disarmed_ = false;
};

/// What changed at the last update() (for the caller's log line).
enum class Event : std::uint8_t {
  kNone,
  kArmed,        ///< arming -> neutral (armed)
  kFirstActive,  ///< first command applied
  kResumed,      ///< commands back after a loss
  kLost,         ///< active -> neutral because the watchdog expired (a neutral event)
  kNonFinite,    ///< a non-finite command made the output neutral
};

/// The status the contract reports (msg::ThrusterStatus / stack::ThrusterStatusSample).
struct ThrusterStatus {
  bool armed = false, neutral = true, saturated = false;
  double commanded_heave_force_n = 0, applied_heave_force_n = 0;
  std::uint64_t command_seq = 0;
  Lifecycle mode = Lifecycle::kDisarmed;
};

struct ContractCounters {
  std::uint64_t ticks = 0;
  std::uint64_t commands = 0;        ///< accepted commands fed to on_command()
  std::uint64_t neutral_events = 0;  ///< active -> neutral by the watchdog
  std::uint64_t neutral_ticks = 0;   ///< ticks with neutral output
  std::uint64_t saturated_ticks = 0;
  std::uint64_t nonfinite_commands = 0;
};

class ThrusterContract {
 public:
  /// Throws std::invalid_argument when p.validate() fails. The backend must outlive it.
  ThrusterContract(ContractParams p, ThrusterBackend& backend);

  /// Starts the lifecycle at `now_ns` (arming begins); call once before update().
  void start(Nanos now_ns) noexcept;

  /// One accepted command received at now_ns (the watchdog clock).
  void on_command(double heave_force_n, std::uint64_t seq, Nanos now_ns) noexcept;

  /// One tick at now_ns: lifecycle, watchdog, clamp, allocation; writes the output to the
  /// backend and returns it. event() tells what changed.
  const ThrusterOutput& update(Nanos now_ns) noexcept;

  Event event() const noexcept { return event_; }
  const ThrusterOutput& output() const noexcept { return out_; }
  ThrusterStatus status() const noexcept;
  const ContractCounters& counters() const noexcept { return n_; }
  const ContractParams& params() const noexcept { return p_; }
  bool armed() const noexcept { return armed_; }
  /// Nanoseconds from start() until armed (arm_delay_ns), whether or not reached.
  Nanos arm_at_ns() const noexcept { return start_ns_ + p_.arm_delay_ns; }

 private:
  ContractParams p_;
  ThrusterBackend& backend_;
  ThrusterOutput out_{};
  Event event_ = Event::kNone;
  ContractCounters n_{};
  Nanos start_ns_ = 0, last_cmd_ns_ = 0;
  double commanded_ = 0;
  std::uint64_t last_seq_ = 0, applied_seq_ = 0;
  bool have_cmd_ = false;
  bool armed_ = false;
  bool ever_active_ = false;
  bool nonfinite_reported_ = false;
  Lifecycle mode_ = Lifecycle::kDisarmed;
};

/// When to publish uuv/thruster_status: on a fixed grid of period_ns (10 Hz) and at once
/// on every change of armed / neutral / saturated (status class, transient local).
class StatusSchedule {
 public:
  explicit StatusSchedule(Nanos period_ns = 100'000'000) : period_(period_ns) {}
  /// True when a status must go out now; call once per tick with the tick's status.
  bool due(const ThrusterStatus& s, Nanos now_ns) noexcept;

 private:
  Nanos period_;
  Nanos next_ = 0;
  bool sent_ = false;
  bool armed_ = false;
  bool neutral_ = true;
  bool saturated_ = false;
};

}  // namespace uuv::vehicle

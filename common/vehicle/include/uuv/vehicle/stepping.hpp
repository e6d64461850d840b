// Step bookkeeping of the vehicle services (pure: no DDS, no clock reads; times are passed in):
//  - step_limit(): the run length --duration as a number of steps/ticks;
//  - LockstepWait: the simulator's wait for the thrust command answering state k (lockstep);
//  - SensorGrid: the depth sensor's nominal tick grid with overrun skipping;
//  - check_sensor_options(): the depth sensor's start-up checks of its options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "uuv/stack/types.hpp"

namespace uuv::vehicle {

using stack::Nanos;

/// floor(duration_s * rate_hz + 1e-9) steps (the last step index of the run), or nothing
/// for duration_s <= 0 (until stopped). The 1e-9 keeps e.g. 0.3 s x 10 Hz at 3 steps.
std::optional<std::uint64_t> step_limit(double duration_s, double rate_hz);

/// Lockstep: the simulator publishes state k, then waits for the ACCEPTED thrust command
/// answering exactly state k (state_step_k == k) and never substitutes a step. This holds the
/// bookkeeping of one such wait; the caller takes the commands, offers them to the trust
/// boundary, logs, and blocks on the reader for wait_ns().
///  - State 0 (nobody may have matched the state yet) is re-published every
///    republish_period_ns until answered, and bounded by the start-up deadline
///    (--startup-timeout): poll() says kStartupTimeout once now >= startup_end_ns.
///  - Later states have no bound here: the caller's stall detector (wall clock) is the
///    only one (poll() says kWait).
class LockstepWait {
 public:
  enum class Action { kWait, kRepublish, kStartupTimeout };
  static constexpr Nanos kRepublishNs = 100'000'000;  ///< also the longest block on the reader
  /// The first kFastRepublishes re-sends come every kFastRepublishNs: a reader that matched just
  /// after state 0 (the planner, whose hold goal the loop waits for) gets it within 10 ms, not
  /// 100. Not all fast: every re-send is one more sample of
  /// a VOLATILE writer that a reader matching late must be positioned past (Fast DDS 2.9 GAP
  /// handling; such a run once crawled with three readers burning CPU in processGapMsg).
  static constexpr Nanos kFastRepublishNs = 10'000'000;
  static constexpr int kFastRepublishes = 10;

  /// fast_count re-sends every fast_period_ns first, then every republish_period_ns.
  explicit LockstepWait(Nanos startup_end_ns, Nanos republish_period_ns = kRepublishNs,
                        Nanos fast_period_ns = 0, int fast_count = 0)
      : startup_end_(startup_end_ns),
        republish_period_(republish_period_ns),
        fast_period_(fast_period_ns),
        fast_left_(fast_count) {}

  /// The wait for the answer to state k starts at now_ns (state k was just published).
  void begin(std::uint64_t k, Nanos now_ns);
  std::uint64_t step() const { return k_; }
  /// Offer a command for state `state_step_k` to the trust boundary? Only while unanswered
  /// and only for exactly step k (stale or early answers are ignored, not offered).
  bool wants(std::uint64_t state_step_k) const { return !answered_ && state_step_k == k_; }
  /// The offered command was accepted: step k is answered.
  void answered() { answered_ = true; }
  bool done() const { return answered_; }
  /// What to do at now_ns while unanswered (kRepublish reschedules the next one).
  Action poll(Nanos now_ns);
  /// How long to block on the command reader at now_ns: the republish period (the fast one
  /// while fast re-sends are left), for state 0 at most until the start-up deadline (never
  /// negative).
  Nanos wait_ns(Nanos now_ns) const;
  Nanos startup_end() const { return startup_end_; }

 private:
  Nanos startup_end_, republish_period_, fast_period_;
  int fast_left_;
  Nanos next_republish_ = 0;
  std::uint64_t k_ = 0;
  bool answered_ = false;
};

/// The depth sensor's nominal grid: tick k is due at start + k period (no drift). A tick
/// reached more than one period after its due time skips to the current grid point: the
/// skipped ticks are counted as overruns and never published (stamps stay on the grid).
class SensorGrid {
 public:
  explicit SensorGrid(Nanos period_ns) : period_(period_ns) {}
  /// Due time of tick k since the start [ns].
  Nanos due(std::uint64_t k) const { return static_cast<Nanos>(k) * period_; }
  /// Tick k reached at elapsed_ns since the start: k itself, or the current grid point when
  /// more than a period late (the difference is added to overruns()).
  std::uint64_t reached(std::uint64_t k, Nanos elapsed_ns);
  std::uint64_t overruns() const { return overruns_; }

 private:
  Nanos period_;
  std::uint64_t overruns_ = 0;
};

/// The pressure source options of uuv_depth_sensor (--backend, --device, --baud, --csv).
struct SensorSourceOptions {
  std::string backend = "file";  ///< serial | file
  std::string device;
  int baud = 115200;
  std::string csv;
};

/// Start-up checks of the depth sensor's options: "" when they fit, else the message naming
/// the option (the service exits 2). `lockstep`: --clock lockstep was asked for (refused: a
/// real sensor runs in real time); `baud_supported`: the serial layer supports o.baud, whose
/// list is `supported_bauds` (termios: uuv_serial_port).
std::string check_sensor_options(const SensorSourceOptions& o, bool lockstep, bool baud_supported,
                                 const std::string& supported_bauds);

}  // namespace uuv::vehicle

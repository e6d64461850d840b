// The mission planner's logic (services/mission_planner is its DDS shell).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::stack {

struct MissionLegSpec {
  double depth_m = 0;
  GoalKind mode = GoalKind::TimeOptimal;
  double arrival_time_s = 0;
  double hold_s = 2.0;
  double tolerance_m = 0.05;
  double timeout_s = 30.0;
  double settle_velocity_mps = 0.01;  ///< "at rest" for the arrival time
};

struct LegReport {
  double target_m = 0;
  GoalKind kind = GoalKind::TimeOptimal;
  double planned_s = NAN;  ///< planned arrival (latest plan) - start of the leg's first plan
  double actual_s = NAN;   ///< arrival (within tolerance, at rest) - start of the leg's first plan
  double max_depth_err_m = 0;   ///< max |z - z_d| during the leg, over the err_samples states
  std::size_t states = 0;       ///< states received while the leg's plan ran
  std::size_t err_samples = 0;  ///< of them, compared with the setpoint for their stamp
  double u_min_n = NAN, u_max_n = NAN;
  double energy_j = 0;
  bool done = false;
};

/// Mission sequencing: one goal at a time; a leg is done when the generator reported
/// REACHED and the vehicle, having come to rest (|v| <= settle_velocity) within `tolerance`
/// of the target, stayed within `tolerance` for `hold` seconds (state time). A
/// REJECTED/ABORTED leg or a timeout (planned arrival + timeout) fails the mission.
class MissionSequencer {
 public:
  enum class Outcome { Running, Completed, Failed };
  MissionSequencer(std::vector<MissionLegSpec> legs, core::EnergyModel energy,
                   std::uint32_t id_base = 1)
      : legs_(std::move(legs)), energy_(energy), id_base_(id_base), reports_(legs_.size()) {}

  /// The goal to publish now (empty when finished).
  std::optional<Goal> current_goal(Nanos now_ns) const;
  void on_status(const GoalStatusUpdate& s);
  void on_state(const StateSample& s);
  void on_setpoint(const SetpointSample& s);
  void on_command(double heave_force_n, Nanos stamp_ns);
  /// Lockstep: statuses and states are stamped on the same (simulated) clock, but arrive on
  /// different topics with different delays. With ordering on, a REACHED status stamped t
  /// ends the leg no earlier than the state stamped >= t, whenever it was received (a lagging
  /// state reader then decides at the same state as a prompt one). Off in realtime (the
  /// generator's and the sensor's clocks may differ).
  void order_status_by_stamp(bool on) { order_by_stamp_ = on; }

  Outcome outcome() const { return outcome_; }
  const std::string& failure() const { return failure_; }
  std::size_t leg() const { return leg_; }
  std::size_t leg_count() const { return legs_.size(); }
  const std::vector<LegReport>& reports() const { return reports_; }
  /// One-line progress text ("leg 2/5 -> 8.00 m energy-saving: moving, z = 5.12 m").
  std::string progress() const;

 private:
  void fail(std::string why);
  /// |z - z_d(t)| for the state's stamp t from the setpoints of goal `goal` that bracket t
  /// (the nearer one, carried by its own velocity and acceleration); empty while none is
  /// later than t yet.
  std::optional<double> tracking_error(const StateSample& s, std::uint32_t goal) const;
  void add_error(std::size_t leg, double err);
  std::uint32_t goal_id(std::size_t leg) const {
    return id_base_ + static_cast<std::uint32_t>(leg);
  }

  std::vector<MissionLegSpec> legs_;
  core::EnergyModel energy_;
  std::uint32_t id_base_;
  std::vector<LegReport> reports_;
  std::size_t leg_ = 0;
  Outcome outcome_ = Outcome::Running;
  std::string failure_;
  bool reached_ = false, accepted_ = false, order_by_stamp_ = false;
  Nanos reached_ns_ = 0;  ///< stamp of the REACHED status (order_status_by_stamp)
  Nanos plan_start_ = 0, planned_arrival_ = 0, leg_start_ = 0;
  std::optional<Nanos> within_since_;
  StateSample last_state_{};
  bool have_state_ = false;
  std::array<SetpointSample, 64> sp_ring_{};
  std::size_t sp_head_ = 0;
  /// States still waiting for a setpoint at or after their stamp (the state arrives one hop
  /// before the setpoints computed from it) and the leg they belong to.
  std::deque<std::pair<StateSample, std::size_t>> err_pending_;
  std::optional<std::pair<double, Nanos>> last_cmd_;
};

/// Feeds a MissionSequencer its commands interleaved in time with the states: before state
/// k the sequencer must see the commands answering states < k (energy over k-1 -> k), after
/// it the command for k. Commands arrive on their own reader, so they wait here until the
/// state they answer has been processed (at most `max_pending`, then the oldest go through).
class CommandInterleaver {
 public:
  explicit CommandInterleaver(std::size_t max_pending = 64) : max_(max_pending) {}
  void push(const ThrustSample& c) { pending_.push_back(c); }
  /// Before the sequencer sees a state stamped `stamp_ns`: the commands answering older states.
  void before_state(Nanos stamp_ns, MissionSequencer& seq);
  /// After a batch of states up to `latest_ns`: the commands answering them (and overflow).
  void after_states(Nanos latest_ns, MissionSequencer& seq);
  std::size_t pending() const { return pending_.size(); }

 private:
  std::size_t max_;
  std::deque<ThrustSample> pending_;
};

/// The per-leg table printed when a mission completed (one line per leg + total energy).
std::string format_leg_table(const std::vector<MissionLegSpec>& legs,
                             const std::vector<LegReport>& reports);

}  // namespace uuv::stack

// Closed-form time-optimal (TOT) and energy-saving (EST) depth trajectories [Ch. 3].
//
// The seed solves a*z'' + b*z'^2 = f (Eq. 12) for a descent from rest at z = 0. This planner
// generalises it (documented in the README, "Beyond the seed"):
//  - any start depth and velocity, ascents by the mirror y = -z (then the net force of the
//    mirrored axis is f = N - u, so an EST ascent floats up with u = 0 and brakes with u2');
//  - a start velocity away from the target, or a target closer than the stopping distance:
//    the plan first brakes to rest (passing the target if it must), then plans from rest;
//  - a start faster than the critical velocity v_m: the f2 arc is then the coth solution
//    that decays towards v_m from above.
// Every plan is a fixed array of at most kMaxSegments analytic arcs ending in a hold at the
// target. Evaluation is O(1), noexcept and allocation-free.
#pragma once

#include <array>
#include <cstdint>

#include "uuv/core/params.hpp"

namespace uuv::core {

/// Desired state at one instant.
struct Setpoint {
  double depth_m = 0;
  double velocity_mps = 0;
  double accel_mps2 = 0;
  double thrust_n = 0;  ///< designed thrust u_d = a*z''_d + b*z'_d|z'_d| + N [Eqs. 124-126]
  int segment = 0;      ///< index into DepthPlan::segments()
};

/// The analytic arcs a plan is built from (each in its own axis y = sign*(z - z0)).
enum class ArcKind : std::uint8_t {
  Accelerate,  ///< f > 0, y' < v_m: y' = v_m tanh(k t + th0)            [Eq. 24]
  Decay,       ///< f > 0, y' > v_m: y' = v_m coth(k t + th0)             (beyond the seed)
  Brake,       ///< f < 0, y' > 0:   y' = v_b tan(th0 - k t)              [Eq. 39]
  Cruise,      ///< y' = v constant                                        [Eq. 29-31]
  Hold,        ///< at rest at the target, u = N                           (segment IV)
};

struct Arc {
  ArcKind kind = ArcKind::Hold;
  double t_start_s = 0;
  double t_end_s = 0;
  double z_start_m = 0;
  double sign = 1;         ///< +1: the arc's axis points down (descent), -1: up (ascent)
  double v_scale_mps = 0;  ///< v_m (Accelerate/Decay), v_b (Brake), v (Cruise)
  double rate_per_s = 0;   ///< k = sqrt(b*|f|)/a
  double phase0 = 0;       ///< th0
  double thrust_n = 0;     ///< the constant designed thrust on this arc
  /// Evaluates the arc at absolute time t (clamped to the arc).
  Setpoint evaluate(double t_s, double a_over_b) const noexcept;
};

/// Milestones and landmarks of the plan's main leg (the part that moves toward the target),
/// with the seed's names [Table 6.6/6.7, Eqs. 44-84]. Times are absolute, depths z1, z2 are
/// absolute, velocities signed (positive down); z1_star, dz3_star, ze_star are distances
/// along the direction of travel measured from the main leg's start.
struct Milestones {
  bool plan_one = false;      ///< Plan I (cruise in the critical band) vs Plan II
  double direction = 1;       ///< +1 descent, -1 ascent
  double f1_n = 0, f2_n = 0;  ///< net forces on the direction-of-travel axis [Eq. 11, 85-87]
  double gamma = 0;           ///< f2 / (-f1) [Eq. 77]
  double vm_mps = 0;          ///< critical velocity sqrt(f2/b) [Eq. 29]
  double t0_s = 0;            ///< start of the main leg (after any braking to rest)
  double t1_s = 0, v1_mps = 0, z1_m = 0;
  double t2_s = 0, v2_mps = 0, z2_m = 0;
  double te_s = 0;
  double z1_star_m = 0, dz3_star_m = 0, ze_star_m = 0;
};

enum class PlanError : std::uint8_t {
  Ok = 0,
  NonFiniteInput,  ///< start depth, velocity, time or target is NaN/inf
  InvalidModel,    ///< a <= 0 or b <= 0
  InvalidForces,   ///< not u1 < N < u2
  InvalidXi,       ///< xi not in (0, 1)
  InvalidArcs,     ///< assembled arcs: bad count, kind, sign, non-finite or unordered times
};
const char* describe(PlanError e) noexcept;

struct PlanStart {
  double t_s = 0;
  double depth_m = 0;
  double velocity_mps = 0;
};

class DepthPlan {
 public:
  static constexpr int kMaxSegments = 6;

  /// Plans from `start` to rest at `target_m` with the force pair `forces`.
  /// Returns Ok and fills `out`, or an error and leaves `out` unchanged. noexcept, no heap.
  static PlanError compute(const DepthModel& model, const ForcePair& forces,
                           const TrajectoryOptions& options, const PlanStart& start,
                           double target_m, DepthPlan& out) noexcept;

  /// Rebuilds a plan from its arcs (a plan received over the wire): the arcs, a/b, the
  /// target and the end time are all that evaluate(), target() and end_time() read, so the
  /// rebuilt plan evaluates bit-identically to the one that was sent. Milestones other than
  /// te_s are not carried and stay zero. Checks that 1 <= count <= kMaxSegments, every value
  /// is finite, kinds and signs are valid, arcs are contiguous in time and the last one is
  /// the hold; returns InvalidArcs (and leaves `out` unchanged) otherwise.
  static PlanError assemble(const Arc* arcs, int count, double a_over_b, double target_m,
                            double end_time_s, DepthPlan& out) noexcept;

  /// Desired depth, velocity, acceleration and designed thrust at absolute time t.
  /// Before the start it returns the start state; after t_e the hold at the target.
  Setpoint evaluate(double t_s) const noexcept;

  const Milestones& milestones() const noexcept { return ms_; }
  double start_time() const noexcept { return arcs_[0].t_start_s; }
  double end_time() const noexcept { return ms_.te_s; }
  double target() const noexcept { return target_m_; }
  int segment_count() const noexcept { return n_; }
  const Arc& segment(int i) const noexcept { return arcs_[static_cast<std::size_t>(i)]; }
  double a_over_b() const noexcept { return a_over_b_; }

 private:
  std::array<Arc, kMaxSegments> arcs_{};
  int n_ = 0;
  double a_over_b_ = 1;
  double target_m_ = 0;
  Milestones ms_{};
};

/// Distance to stop from speed v >= 0 with braking net force f1 < 0 [Eq. 66]:
/// (a / 2b) ln(1 + b v^2 / -f1).
double stopping_distance(const DepthModel& m, double f1_n, double v_mps) noexcept;

}  // namespace uuv::core

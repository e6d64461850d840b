// Thruster side of the vehicle: heave force -> per-thruster force (allocation with
// saturation) -> PWM pulse width (thrust curve). Pure functions and value types, SI units,
// pulse widths in microseconds; nothing allocates after construction.
//
// Conventions
//  - Heave force F [N] is positive DOWN (+z), like the controller's ThrustCommand.
//  - A thruster's own force f_i [N] is positive in its FORWARD direction (the direction it
//    pushes at pulse widths above neutral). `direction` = +1 when forward pushes the vehicle
//    down, -1 when it pushes up (a thruster mounted the other way round).
//
// Allocation over the vertical thrusters (weights w_i >= 0, sum > 0):
//   c_i = F * w_i / sum(w)          vertical contribution of thruster i
//   f_i = direction_i * c_i         its own force
//   s   = min(1, min_i limit_i / f_i)  where limit_i = max_n (f_i > 0) or min_n (f_i < 0)
//   f_i <- s * f_i,  achieved heave = s * F
// i.e. saturation scales every thruster by the same factor: the achieved force keeps the
// commanded direction (and the commanded split), and `saturated` reports s < 1.
//
// Thrust curve: a measured table of (pulse_us, force_n) points, reverse points below the
// deadband, forward points above it; inside [deadband_low_us, deadband_high_us] the
// thruster produces no thrust. force -> pulse:
//   f == 0  -> neutral_us (1500 us: the ESC's stop signal, also its arming signal)
//   f > 0   -> linear interpolation on (deadband_high_us, 0), forward points...
//   f < 0   -> linear interpolation on ..., reverse points, (deadband_low_us, 0)
//   beyond the table's extremes the pulse is clamped to the extreme point.
// The result is rounded to the nearest microsecond (half away from zero).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace uuv::vehicle {

inline constexpr std::size_t kMaxThrusters = 16;  ///< channels of one PCA9685

struct CurvePoint {
  double pulse_us = 0;
  double force_n = 0;
};

struct ThrustCurveParams {
  double neutral_us = 1500.0;
  double deadband_low_us = 1475.0;   ///< below: reverse thrust
  double deadband_high_us = 1525.0;  ///< above: forward thrust
  /// Table, strictly increasing in pulse_us; forces < 0 below the deadband (increasing
  /// towards it), > 0 above it (increasing). At least one point on each side.
  std::vector<CurvePoint> points;

  std::string validate() const;

  /// Approximation of the Blue Robotics T200 at 16 V (shape of its published performance
  /// chart, rounded; NOT the manufacturer's table — measure your own thrusters).
  static ThrustCurveParams t200_16v_approx();
};

class ThrustCurve {
 public:
  /// Throws std::invalid_argument when params.validate() fails.
  explicit ThrustCurve(ThrustCurveParams p);

  /// Pulse width [us] for a thruster force [N] (see the header comment).
  double pulse_us(double force_n) const;
  /// Rounded to an integer microsecond.
  std::uint16_t pulse_us_rounded(double force_n) const;
  /// Inverse: force [N] the table gives at a pulse width (0 inside the deadband).
  double force_n(double pulse_us) const;

  double max_forward_n() const { return p_.points.back().force_n; }
  double max_reverse_n() const { return p_.points.front().force_n; }  ///< negative
  double min_pulse_us() const { return p_.points.front().pulse_us; }
  double max_pulse_us() const { return p_.points.back().pulse_us; }
  double neutral_us() const { return p_.neutral_us; }
  const ThrustCurveParams& params() const { return p_; }

 private:
  ThrustCurveParams p_;
  std::vector<CurvePoint> fwd_, rev_;  ///< including the deadband edge at 0 N
};

struct ThrusterSpec {
  std::string name;
  int channel = 0;       ///< output channel (PCA9685 channel; position on the serial line)
  double direction = 1;  ///< +1: forward pushes down (+z); -1: forward pushes up
  double weight = 1;     ///< share of the heave force
  double min_n = 0;      ///< own-force limits [N] (min < 0 < max)
  double max_n = 0;
};

struct Allocation {
  double heave_n = 0;  ///< achieved heave force after saturation [N]
  double scale = 1;    ///< s in (0, 1]; < 1 when saturated
  bool saturated = false;
  std::size_t count = 0;
  std::array<double, kMaxThrusters> force_n{};  ///< own force of thruster i [N]
};

/// Validates a thruster table (1..kMaxThrusters entries, direction +-1, weights >= 0 with a
/// positive sum, min_n < 0 < max_n, distinct channels in [0, max_channel]). Empty when valid.
std::string validate_thrusters(const std::vector<ThrusterSpec>& t, int max_channel);

/// Heave force -> per-thruster forces (see the header comment). Non-finite F gives 0 N.
Allocation allocate(const std::vector<ThrusterSpec>& thrusters, double heave_n);

/// Heave capacity of the set, [down, up] as {max > 0, min < 0} [N].
struct HeaveRange {
  double min_n = 0, max_n = 0;
};
HeaveRange heave_range(const std::vector<ThrusterSpec>& thrusters);

}  // namespace uuv::vehicle

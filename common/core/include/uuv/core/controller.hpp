// Sliding-mode trajectory-tracking controller with a boundary layer [Ch. 4, Eqs. 94-109, 130].
#pragma once

#include "uuv/core/params.hpp"
#include "uuv/core/trajectory.hpp"

namespace uuv::core {

struct ControlOutput {
  double thrust_n = 0;        ///< command after saturation to the thruster range
  double thrust_unsat_n = 0;  ///< u = u_hat - K sat(s/phi) before saturation [Eq. 101]
  double u_hat_n = 0;         ///< equivalent control [Eq. 100]
  double gain_k_n = 0;        ///< K [Eq. 130]
  double s_mps = 0;           ///< sliding variable [Eq. 94]
  bool saturated = false;
};

class SlidingModeController {
 public:
  /// `model` holds the estimates a^, b^, N^; `bounds` the uncertainty half-widths.
  SlidingModeController(const DepthModel& model, const UncertaintyBounds& bounds,
                        const ControllerParams& params, const ThrustLimits& limits) noexcept;
  explicit SlidingModeController(const VehicleParams& v) noexcept
      : SlidingModeController(v.model, v.uncertainty, v.controller, v.limits) {}

  /// One control step from the measured depth/velocity and the desired setpoint. Pure
  /// function of its inputs (no internal state): replaying inputs reproduces outputs.
  ControlOutput update(double depth_m, double velocity_mps, const Setpoint& sp) const noexcept;

 private:
  DepthModel m_;
  UncertaintyBounds d_;
  ControllerParams c_;
  ThrustLimits lim_;
  double a_max_;
};

/// sat(x) of Eq. 109.
inline double sat(double x) noexcept { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

}  // namespace uuv::core

#include "uuv/core/controller.hpp"

#include <algorithm>
#include <cmath>

namespace uuv::core {

SlidingModeController::SlidingModeController(const DepthModel& model,
                                             const UncertaintyBounds& bounds,
                                             const ControllerParams& params,
                                             const ThrustLimits& limits) noexcept
    : m_(model), d_(bounds), c_(params), lim_(limits), a_max_(model.a_kg + bounds.delta_a_kg) {}

ControlOutput SlidingModeController::update(double z, double v, const Setpoint& sp) const noexcept {
  ControlOutput out;
  const double ev = v - sp.velocity_mps;
  const double lam = c_.lambda_per_s;
  out.s_mps = ev + lam * (z - sp.depth_m);  // Eq. 94
  // Eq. 100: u^ = b^ z'|z'| + N^ + a^ z''_d - lambda a^ (z' - z'_d)
  out.u_hat_n =
      m_.b_kg_per_m * v * std::fabs(v) + m_.N_n + m_.a_kg * sp.accel_mps2 - lam * m_.a_kg * ev;
  // Eq. 130: K = db z'^2 + da |z''_d - lambda (z' - z'_d)| + dN + D + eta a_max
  out.gain_k_n = d_.delta_b_kg_per_m * v * v + d_.delta_a_kg * std::fabs(sp.accel_mps2 - lam * ev) +
                 d_.delta_N_n + d_.D_n + c_.eta_mps2 * a_max_;
  out.thrust_unsat_n = out.u_hat_n - out.gain_k_n * sat(out.s_mps / c_.phi_mps);  // Eq. 101, 109
  // A non-finite input (NaN state or setpoint) must never reach a thruster: neutral instead.
  out.thrust_n = std::isfinite(out.thrust_unsat_n)
                     ? std::clamp(out.thrust_unsat_n, lim_.low_n, lim_.high_n)
                     : 0.0;
  out.saturated = out.thrust_n != out.thrust_unsat_n;
  return out;
}

}  // namespace uuv::core

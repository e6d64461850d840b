// Depth-plane plant a z'' + b z'|z'| + N = u + d [Eq. 88] with the seed's Simulation 3
// uncertainty and disturbance model, thruster saturation and RK4 integration.
#pragma once

#include <string>

#include "uuv/core/params.hpp"

namespace uuv::core {

/// Parameter variation and disturbance of the simulated vehicle (Sec. 6.5.3):
///   a = a^ + amp_a sin(2|z'| t),  b = b^ + amp_b sin(2|z'| t),  N = N^ + offset_N,
///   d = D sin(2t + pi).
/// All zero: the nominal model (Simulations 1, 2, 4).
struct PlantVariation {
  double amp_a_kg = 0;
  double amp_b_kg_per_m = 0;
  double offset_N_n = 0;
  double disturbance_n = 0;
  /// `fraction` of a^ and b^ (0.2 = the seed's 20 % case) and a disturbance amplitude.
  static PlantVariation seed(const DepthModel& m, double fraction, double disturbance_n) noexcept {
    return {fraction * m.a_kg, fraction * m.b_kg_per_m, 0.0, disturbance_n};
  }
};

/// The water surface (not in the seed, whose water has no top): an emerged-hull buoyancy
/// model. For z < 0 the fraction f(z) = min(1, -z / hull_height) of the hull is out of the
/// water and its share of the buoyancy B = W + N is lost (W = dry weight), and the hull
/// making waves adds a linear heave damping c z' (c = 2 zeta sqrt(a B / h): damping ratio
/// zeta of the bobbing; quadratic drag alone would let it bob for minutes):
///   a z'' + b z'|z'| + N - f(z) B + c z' = u + d               [Eq. 88 with B(1 - f)]
/// so at u = 0 the vehicle floats at z_float = -hull_height * N / B (N / B of the hull
/// out of the water; Seamor: 0.2 m * 6 / 206.124 = 5.8 mm) and a hull fully out of the water
/// (z <= -hull_height) falls back with its dry weight. The integrated state never rises
/// above z = -hull_height (a vehicle pushing itself out of the water is outside the model:
/// the step stops it there). For z >= 0 the plant is exactly Eq. 88: every state below the
/// surface gives the same arithmetic as without the surface.
/// hull_height_m = 0 (default-constructed): no surface, the seed's unbounded water.
struct SurfaceParams {
  double hull_height_m = 0;    ///< vertical extent of the buoyant hull [m]; 0: no surface
  double weight_n = 0;         ///< dry weight W [N] (B = W + N)
  double damping_ratio = 0.5;  ///< zeta of the surface damping (z < 0 only)
  bool enabled() const noexcept { return hull_height_m > 0; }
  /// Default section of a vehicle file without `surface`: hull 0.2 m, W given by the caller.
  static constexpr double kDefaultHullHeightM = 0.2;
  /// Buoyancy lost at depth z for a model with net buoyancy N: f(z) (W + N) [N].
  double lost_buoyancy_n(double depth_m, double N_n) const noexcept;
  /// Linear damping coefficient c = 2 zeta sqrt(m_eff B / h) [kg/s] (m_eff = a).
  double damping_kg_per_s(double m_eff_kg, double N_n) const noexcept;
  /// The surface's force on the right-hand side of Eq. 88 (positive down) at (z, z'):
  /// f(z) B - c z' for z < 0, exactly 0 for z >= 0 [N].
  double force_n(double depth_m, double velocity_mps, double m_eff_kg, double N_n) const noexcept;
  /// Equilibrium depth at zero thrust (negative: above z = 0) [m]; 0 without a surface.
  double float_depth_m(double N_n) const noexcept;
  /// Empty when valid (hull >= 0 finite; W > 0 with a hull; damping ratio >= 0).
  std::string validate() const;
};

struct DepthState {
  double depth_m = 0;
  double velocity_mps = 0;
};

class DepthPlant {
 public:
  DepthPlant(const DepthModel& nominal, const PlantVariation& var, const ThrustLimits& limits,
             const SurfaceParams& surface = {}) noexcept
      : m_(nominal), var_(var), lim_(limits), surface_(surface) {}

  /// z'' at time t for state x under thrust u (u is clipped to the thruster range first).
  double acceleration(double t_s, const DepthState& x, double thrust_n) const noexcept;
  /// One classical RK4 step of length dt with u held constant (zero-order hold); with a
  /// surface, a result above z = -hull_height is stopped there (z = -h, v >= 0).
  DepthState step_rk4(double t_s, const DepthState& x, double thrust_n, double dt_s) const noexcept;
  double clip(double thrust_n) const noexcept;

 private:
  DepthModel m_;
  PlantVariation var_;
  ThrustLimits lim_;
  SurfaceParams surface_;
};

/// Thruster electrical power P = c |u|^e [W] (EnergyModel).
double thruster_power_w(const EnergyModel& e, double thrust_n) noexcept;

}  // namespace uuv::core

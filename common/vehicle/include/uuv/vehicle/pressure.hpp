// Hydrostatic pressure <-> depth of the vehicle's pressure sensor (SI units, z positive down).
//
//   z = (p - p_surface) / (rho * g)        p: absolute pressure [Pa]
//
// rho is the fluid density (sea water ~1025 kg/m^3, fresh water ~997 kg/m^3), g the local
// gravity and p_surface the atmospheric pressure at the surface (ideally measured at the
// surface before the dive). The linear law ignores the compressibility of water (< 0.5 % at
// 1000 m) and density stratification.
#pragma once

#include <string>

namespace uuv::vehicle {

struct PressureParams {
  double density_kg_m3 = 1025.0;          ///< rho
  double gravity_mps2 = 9.80665;          ///< g
  double surface_pressure_pa = 101325.0;  ///< p_surface (absolute)
  double min_pa = 80'000.0;               ///< sensor range: readings outside are invalid
  double max_pa = 3'000'000.0;            ///< (defaults: a 30 bar absolute sensor)

  /// Empty when valid, else the reason (names the field).
  std::string validate() const;
};

/// Depth [m] from an absolute pressure [Pa].
inline double depth_from_pressure(const PressureParams& p, double pressure_pa) {
  return (pressure_pa - p.surface_pressure_pa) / (p.density_kg_m3 * p.gravity_mps2);
}

/// Absolute pressure [Pa] at a depth [m] (the inverse, for simulated recordings and tests).
inline double pressure_from_depth(const PressureParams& p, double depth_m) {
  return p.surface_pressure_pa + depth_m * p.density_kg_m3 * p.gravity_mps2;
}

/// A reading is usable when it is finite and inside [min_pa, max_pa].
inline bool in_range(const PressureParams& p, double pressure_pa) {
  return pressure_pa >= p.min_pa && pressure_pa <= p.max_pa;  // false for NaN
}

}  // namespace uuv::vehicle

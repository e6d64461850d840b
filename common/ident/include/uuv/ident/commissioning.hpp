// From an estimate to a vehicle the stack can fly: the controller's bounds from the
// confidence intervals and the residual, and the checks of the vehicle's thrust design
// against the identified model.
//
// Bounds rule (documented in the README; Eqs. 89-92 define the bounds as half-widths):
//   delta_a = max(2 x (95 % half-width of a), rel_floor x a)
//   delta_b = max(2 x (95 % half-width of b), rel_floor x b)
//   delta_N = 2 x (95 % half-width of N)
//   D       = max(D_floor, force_floor x max|u|, 1.5 x max(max_j |d_j|, d_local))
// with d_j the constant force the model misses in shooting window j (currents, tether,
// model error: the spread of the force balance over the dive) and d_local the largest
// force the model misses over ~1 s pieces (2 a x the curvature of the residual: zero-mean
// disturbances such as waves that average out over a window) — the factor 2 (about 4
// sigma) because the controller must cover the parameter for every dive, not on average,
// and 1.5 on the largest window force because a window only sees part of a slow
// disturbance. The sliding-mode gain of Eq. 130 grows with all four.
//
// Checks (each failure is a message naming the field):
//   * core::validate() of the updated vehicle (delta_a < a, delta_b < b, ...);
//   * EST needs N > 0 (the energy-saving ascent floats up with u = 0);
//   * u1 < N < u2 for both force pairs (planning is impossible otherwise, Eqs. 85-87);
//   * the Ch. 5.2 margins (core::thrust_margins, mu = 2 of Eq. 182) of the design descent
//     must fit the thruster capacity: u1 + nTM >= limits.low and u2 + pTM <= limits.high,
//     for the time-optimal and the energy-saving pair.
#pragma once

#include <string>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/ident/estimator.hpp"

namespace uuv::ident {

struct BoundsRule {
  double ci_factor = 2.0;      ///< delta = ci_factor x 95 % half-width
  double rel_floor = 0.05;     ///< delta_a, delta_b at least this fraction of a, b
  double D_floor_n = 0.5;      ///< D at least this [N]
  double force_floor = 0.02;   ///< D at least this fraction of max |applied force|
  double window_factor = 1.5;  ///< D at least this x max per-window missed force
};

/// delta_a, delta_b, delta_N and D from an accepted estimate.
core::UncertaintyBounds derive_bounds(const Estimate& e, const BoundsRule& rule = {});

struct CheckResult {
  bool flyable = true;                ///< false: the vehicle file would be invalid / unplannable
  std::vector<std::string> errors;    ///< make the file unusable (refuse to write it)
  std::vector<std::string> warnings;  ///< the file is valid, but something needs a redesign
  // the design-descent margins of the time-optimal pair (for the report)
  double u_high_needed_n = 0, u_low_needed_n = 0;
};

/// Checks `v` (the guess's thrust pairs and limits with the identified model and bounds).
/// `design_depth_m`: the descent the margins are computed for (the seed's 8 m).
CheckResult check_vehicle(const core::VehicleParams& v, double design_depth_m = 8.0,
                          double mu = 2.0);

}  // namespace uuv::ident

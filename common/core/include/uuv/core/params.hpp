// Plain parameter structs of the depth-control core. SI units everywhere; z is depth,
// positive down. Equation and table numbers refer to the seed dissertation
// (Design of Optimal Trajectories and Tracking Controller for UUVs, 2013).
#pragma once

#include <string>

namespace uuv::core {

/// Depth-plane model a*z'' + b*z'|z'| + N = u + d  [Eqs. 6-9, 88].
struct DepthModel {
  double a_kg = 89.0;        ///< a = m - Z_wdot > 0 (mass plus added mass) [kg]
  double b_kg_per_m = 52.0;  ///< b = -Z_w|w| > 0 (quadratic heave drag) [kg/m]
  double N_n = 6.0;          ///< N = B - W, net buoyancy (positive floats up) [N]

  /// Eq. 8/9 from rigid-body data (Table 6.1): a = m - Z_wdot, b = -Z_w|w|, N = B - W.
  static DepthModel from_rigid_body(double mass_kg, double Z_wdot_kg, double Z_wabsw_kg_per_m,
                                    double weight_n, double buoyancy_n) noexcept {
    return DepthModel{mass_kg - Z_wdot_kg, -Z_wabsw_kg_per_m, buoyancy_n - weight_n};
  }
};

/// Half-widths of the parameter intervals and disturbance bound [Eqs. 89-92, Table 6.3].
struct UncertaintyBounds {
  double delta_a_kg = 17.8;
  double delta_b_kg_per_m = 10.4;
  double delta_N_n = 0.0;
  double D_n = 5.0;  ///< |d| <= D
};

/// The two designed constant thrusts of a plan, in the *descent* convention of the seed:
/// u2 drives the vehicle down (acceleration and cruise), u1 is the braking thrust of the
/// deceleration period [Sec. 3.1, 3.2, Table 6.5].
struct ForcePair {
  double u1_n = -45.0;
  double u2_n = 58.0;
};

/// Thruster capacity [u_l, u_h] the command is saturated to.
struct ThrustLimits {
  double low_n = -100.0;
  double high_n = 100.0;
};

/// Sliding-mode controller parameters [Table 6.4].
struct ControllerParams {
  double lambda_per_s = 5.0;  ///< weight of the position error in s [Eq. 94]
  double phi_mps = 0.1;       ///< boundary-layer thickness [Eq. 109]
  double eta_mps2 = 0.001;    ///< reaching-condition margin [Eq. 103]
};

/// How Plan I joins segment I to the cruise.
///  - Paper:  exactly Eqs. 49-54: segment I ends at xi*v_m, the cruise runs at v_m, so the
///            desired velocity steps by (1-xi)*v_m at t1 (4 mm/s for the seed's vehicle).
///  - Smooth: the exact single-switch bang-bang solution of Eq. 12 (the f2 arc of Eq. 24
///            continued until the switch, then the f1 arc of Eq. 39); position, velocity
///            and the designed thrust are those of the ODE, with no step. t1 is kept as the
///            landmark where the velocity reaches xi*v_m.
enum class Continuity { Paper, Smooth };

/// Which pair of designed forces a plan uses.
enum class Mode { TimeOptimal, EnergySaving };

struct TrajectoryOptions {
  double xi = 0.996;  ///< lower edge of the critical-velocity band, Eq. 47-48, in (0,1)
  Continuity continuity = Continuity::Smooth;
};

/// Thruster electrical power model P = c * |u|^e (momentum theory gives e = 1.5 with
/// c = 1/(eta*sqrt(2*rho*A))). Used only to compare manoeuvres by number.
struct EnergyModel {
  double coefficient_w_per_n_pow = 0.5;  ///< c [W / N^e]
  double exponent = 1.5;                 ///< e
};

/// Everything the core needs to know about one vehicle.
struct VehicleParams {
  DepthModel model;
  UncertaintyBounds uncertainty;
  ForcePair time_optimal{-45.0, 58.0};
  ForcePair energy_saving{0.0, 46.0};
  ThrustLimits limits;
  ControllerParams controller;
  TrajectoryOptions trajectory;
  EnergyModel energy;
  double max_depth_m = 300.0;  ///< goals deeper than this are rejected

  const ForcePair& forces(Mode mode) const noexcept {
    return mode == Mode::TimeOptimal ? time_optimal : energy_saving;
  }
};

/// Checks the physical consistency of the parameters; returns an empty string when they
/// are valid, else a message that names the offending field (e.g. "model.a must be > 0").
std::string validate(const VehicleParams& p);

/// Checks that a force pair can plan both descents and ascents with the model:
/// u1 < N < u2 (the braking net force f1 = u1 - N is negative, the driving one positive).
std::string validate_forces(const DepthModel& m, const ForcePair& f, const char* what);

const char* to_string(Mode m) noexcept;
const char* to_string(Continuity c) noexcept;

}  // namespace uuv::core

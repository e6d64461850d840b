// The simulated vehicle of uuv_plant_simulator (pure: no DDS, no I/O): one interface over the
// depth-plane plant (core::DepthPlant, Eq. 88, with the Sec. 6.5.3 variation) and the 6-DOF rigid
// body (core::SixDofModel, Eqs. 1-5, heave thrust only). SI units, z positive down.
//
// The arithmetic of one step is exactly that of core::simulate:
//   u = applied force; a = acceleration(t, u); step(t, u, dt)   (RK4, zero-order hold)
// The force u comes from the thruster contract (uuv/vehicle/thruster_contract.hpp), which
// is the one clamp; the plant sits behind it as a ThrusterBackend (PlantThrusters).
// Both plants have the water surface of core::SurfaceParams (vehicle file `surface`).
// Nothing here allocates after construction (fixed-size state, Eigen fixed-size types).
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "uuv/core/params.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/six_dof.hpp"
#include "uuv/stack/stack.hpp"
#include "uuv/vehicle/command_intake.hpp"
#include "uuv/vehicle/sensor_model.hpp"
#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::vehicle {

class SimPlant {
 public:
  virtual ~SimPlant() = default;
  /// Depth acceleration z'' [m/s^2] of the current state at time t_s under thrust u [N].
  virtual double acceleration(double t_s, double thrust_n) const noexcept = 0;
  /// One RK4 step t_s -> t_s + dt_s with thrust u held constant.
  virtual void step(double t_s, double thrust_n, double dt_s) noexcept = 0;
  virtual double depth_m() const noexcept = 0;
  virtual double velocity_mps() const noexcept = 0;  ///< dz/dt (inertial, positive down)
  /// Writes depth, velocity and (6-DOF only) pose/twist into a state sample.
  virtual void fill(stack::StateSample& s) const noexcept = 0;
};

/// The simulated thrusters: the contract's backend. Holds the applied heave force of the
/// last tick, which the plant integrates over the next step (zero-order hold).
class PlantThrusters final : public ThrusterBackend {
 public:
  const char* name() const override { return "plant"; }
  void write(const ThrusterOutput& out) override { u_ = out.applied_heave_force_n; }
  void close() override { u_ = 0.0; }
  double heave_force_n() const noexcept { return u_; }

 private:
  double u_ = 0.0;
};

/// Depth-plane plant a z'' + b z'|z'| + N = u + d [Eq. 88] starting at (z0, v0).
std::unique_ptr<SimPlant> make_depth_plant(const core::VehicleParams& v,
                                           const core::PlantVariation& variation,
                                           const core::SurfaceParams& surface, double start_depth_m,
                                           double start_velocity_mps);

/// 6-DOF body (level attitude at the start, at depth z0 with heave velocity w0 = v0), driven
/// by tau_prop = (0, 0, u, 0, 0, 0). Reported depth = eta(2), velocity = (J1 nu_lin)(2).
/// Throws std::invalid_argument if the body parameters are invalid (see SixDofModel).
std::unique_ptr<SimPlant> make_six_dof_plant(const core::VehicleParams& v,
                                             const core::RigidBodyParams& body,
                                             const core::SurfaceParams& surface,
                                             double start_depth_m, double start_velocity_mps);

/// Plant options of uuv_plant_simulator (--model, --uncertainty, --disturbance, start).
struct PlantOptions {
  std::string model = "depth";  ///< depth | six-dof
  double uncertainty = 0.0;
  double disturbance = NAN;  ///< NaN: uncertainty.D of the vehicle when uncertainty > 0
  double start_depth_m = 0.0;
  double start_velocity_mps = 0.0;
};

/// The plant of a vehicle (model, optional rigid body, surface) and the options. Throws
/// std::invalid_argument with a message naming the option when they do not fit together.
/// `describe` receives one line per choice made (for the log).
std::unique_ptr<SimPlant> make_plant(const core::VehicleParams& v,
                                     const std::optional<core::RigidBodyParams>& rigid_body,
                                     const core::SurfaceParams& surface, const PlantOptions& o,
                                     const std::function<void(const std::string&)>& describe);

/// The simulated vehicle as the stack sees it: the hardware's thrust interface (trust
/// boundary, contract, status) in front of the plant, and the state samples a sensor would
/// publish. One tick k: thruster side (contract update at the contract's clock, status),
/// then advance() integrates k -> k+1 with the contract's output (zero-order hold).
/// dt_s = 1 / rate exactly (core::simulate's step), period_ns its stamp spacing.
/// state(k): stamp = stamp0 + k period, seq = k + 1, step_k = k, accel under the last u.
/// With set_sensor() (uuv_plant_simulator --sensor): depth, velocity and acceleration of
/// state(k) are the depth filter's estimate at t = k dt from the sensor model's readings
/// (uuv/vehicle/sensor_model.hpp), as uuv_depth_sensor publishes them; the 6-DOF pose and
/// twist stay true (they would come from other sensors). Before the first reading reached
/// the filter (only with latency > 0) the true depth is published. tick() stays the truth.
/// The filter predicts with the vehicle model (a^, b^, N^ of `v`, Eq. 88) and the contract's
/// applied force of every step, as uuv_depth_sensor does with the force from the bus.
class SimVehicle {
 public:
  SimVehicle(std::unique_ptr<SimPlant> plant, const ContractParams& contract,
             const core::VehicleParams& v, Nanos period_ns, double dt_s);

  /// What tick k did (also the trace row: k, t, z, v, a, u, neutral).
  struct Tick {
    double t_s = 0;
    double depth_m = 0;
    double velocity_mps = 0;
    double accel_mps2 = 0;
    double heave_force_n = 0;
    bool neutral = true;
    Event event = Event::kNone;
    bool status_due = false;
    stack::ThrusterStatusSample status{};
  };

  ThrusterInterface& thrust() noexcept { return thrust_; }
  const ThrusterInterface& thrust() const noexcept { return thrust_; }
  void set_stamp0(Nanos stamp0_ns) noexcept { stamp0_ = stamp0_ns; }
  /// Realtime, before tick k: the water does not wait for a late simulator. When the loop
  /// missed periods (an overrun: stamp(k + 1) is a period or more before `now_ns`), the plant
  /// coasts through them under the last tick's force (zero-order hold, as an ESC holds its
  /// last pulse), k advancing with it, so state k + 1 is the vehicle at stamp(k + 1) in
  /// (now - period, now]. Without it the simulated vehicle fell behind the wall-clock
  /// trajectory by every missed period (a tracking error the stack did not cause), and its
  /// stamps behind the wall clock until consumers rejected every state as stale (a
  /// soak showed it). Returns the periods coasted. The realtime loop waits until stamp(k + 1)
  /// before calling it (the stamp grid is the schedule), so no state is published before the
  /// instant it describes.
  std::uint64_t catch_up(Nanos now_ns) noexcept;
  Nanos stamp(std::uint64_t k) const noexcept {
    return stamp0_ + static_cast<Nanos>(k) * period_ns_;
  }
  std::uint64_t k() const noexcept { return k_; }
  /// The state sample of the current step k.
  stack::StateSample state() const noexcept;
  /// Thruster side of the current step at `contract_ns`; status stamped `status_stamp_ns`.
  const Tick& tick(Nanos contract_ns, Nanos status_stamp_ns) noexcept;
  /// Integrates k -> k+1 with the last tick's force.
  void advance() noexcept;
  std::uint64_t neutral_steps() const noexcept { return neutral_steps_; }
  /// Publish estimated instead of true depth states from now on (call before publishing).
  void set_sensor(const DepthSensorModel& m);
  /// The sensor path, nullptr without set_sensor().
  const SensedDepthPath* sensor() const noexcept { return sensor_.get(); }

 private:
  std::unique_ptr<SimPlant> plant_;
  PlantThrusters thrusters_;
  ThrusterInterface thrust_;
  Nanos period_ns_;
  double dt_s_;
  core::DepthModel model_;  // the sensor filter's model (nominal, like the controller's)
  Nanos stamp0_ = 0;
  std::uint64_t k_ = 0, neutral_steps_ = 0;
  double last_u_ = 0;
  Tick tick_{};
  std::unique_ptr<SensedDepthPath> sensor_;  // state() asks it (not logically part of the truth)
};

}  // namespace uuv::vehicle

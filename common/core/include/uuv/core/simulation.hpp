// Closed loop of planner + sliding-mode controller + depth plant in one process (no DDS).
// The distributed stack in lockstep mode performs exactly the same arithmetic per step.
#pragma once

#include <vector>

#include "uuv/core/controller.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/trajectory.hpp"

namespace uuv::core {

struct SimulationConfig {
  Mode mode = Mode::TimeOptimal;
  double target_m = 8.0;
  double start_depth_m = 0.0;
  double start_velocity_mps = 0.0;
  double dt_s = 0.001;       ///< control period = RK4 step
  double duration_s = -1.0;  ///< < 0: t_e + 3 s
  PlantVariation variation{};
};

struct SimulationSample {
  double t_s;
  Setpoint desired;
  double depth_m, velocity_mps, accel_mps2;  ///< plant state and z'' at t (under u)
  ControlOutput control;
};

struct SimulationSummary {
  Milestones milestones;
  double te_s = 0;
  double max_abs_err_acc = 0;    ///< [m/s^2] over the whole run
  double max_abs_err_vel = 0;    ///< [m/s]
  double max_abs_err_depth = 0;  ///< [m]
  double u_max = 0, u_min = 0;   ///< applied thrust extremes [N]
  double final_depth_m = 0;
  double energy_j = 0;        ///< thruster energy from start to t_e (the manoeuvre)
  double energy_total_j = 0;  ///< over the whole run (manoeuvre + hold)
  long steps = 0;
};

/// Runs the closed loop. Returns false and sets `error` when the plan cannot be made.
/// `trace`, when given, receives every step.
bool simulate(const VehicleParams& vehicle, const SimulationConfig& cfg, SimulationSummary& out,
              std::string& error, std::vector<SimulationSample>* trace = nullptr);

}  // namespace uuv::core

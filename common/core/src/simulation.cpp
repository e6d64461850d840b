#include "uuv/core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace uuv::core {

bool simulate(const VehicleParams& veh, const SimulationConfig& cfg, SimulationSummary& out,
              std::string& error, std::vector<SimulationSample>* trace) {
  if (!(cfg.dt_s > 0) || !std::isfinite(cfg.dt_s)) {
    error = "dt must be > 0";
    return false;
  }
  DepthPlan plan;
  const PlanError pe = DepthPlan::compute(veh.model, veh.forces(cfg.mode), veh.trajectory,
                                          PlanStart{0.0, cfg.start_depth_m, cfg.start_velocity_mps},
                                          cfg.target_m, plan);
  if (pe != PlanError::Ok) {
    error = describe(pe);
    return false;
  }
  const SlidingModeController ctl(veh);
  const DepthPlant plant(veh.model, cfg.variation, veh.limits);

  SimulationSummary s;
  s.milestones = plan.milestones();
  s.te_s = plan.end_time();
  const double duration = cfg.duration_s >= 0 ? cfg.duration_s : s.te_s + 3.0;
  const long steps = static_cast<long>(std::floor(duration / cfg.dt_s + 1e-9));
  if (trace) trace->reserve(static_cast<std::size_t>(steps + 1));

  DepthState x{cfg.start_depth_m, cfg.start_velocity_mps};
  s.u_max = -INFINITY;
  s.u_min = INFINITY;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * cfg.dt_s;
    const Setpoint sp = plan.evaluate(t);
    const ControlOutput c = ctl.update(x.depth_m, x.velocity_mps, sp);
    const double u = plant.clip(c.thrust_n);
    const double acc = plant.acceleration(t, x, u);
    s.max_abs_err_acc = std::max(s.max_abs_err_acc, std::fabs(acc - sp.accel_mps2));
    s.max_abs_err_vel = std::max(s.max_abs_err_vel, std::fabs(x.velocity_mps - sp.velocity_mps));
    s.max_abs_err_depth = std::max(s.max_abs_err_depth, std::fabs(x.depth_m - sp.depth_m));
    s.u_max = std::max(s.u_max, u);
    s.u_min = std::min(s.u_min, u);
    if (trace) trace->push_back(SimulationSample{t, sp, x.depth_m, x.velocity_mps, acc, c});
    if (k == steps) break;
    const double e = thruster_power_w(veh.energy, u) * cfg.dt_s;
    s.energy_total_j += e;
    if (t < s.te_s) s.energy_j += e;
    x = plant.step_rk4(t, x, u, cfg.dt_s);
  }
  s.final_depth_m = x.depth_m;
  s.steps = steps;
  out = s;
  return true;
}

}  // namespace uuv::core

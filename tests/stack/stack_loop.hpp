// In-process lockstep loop of the services' logic (shared by the stack tests):
// state k -> generator (a plan when it decides one) -> controller (evaluates the plan at the
// state's stamp) -> command k -> plant step.
#pragma once

#include <vector>

#include "uuv/core/plant.hpp"
#include "uuv/stack/stack.hpp"

namespace uuv::stack::testing {

inline TrajectoryGeneratorCore::Options loop_options(Nanos period_ns) {
  TrajectoryGeneratorCore::Options o;
  o.replan_threshold_m = 0.25;
  o.reference_start_delay_ns = period_ns;
  o.state_start_delay_ns = 0;
  return o;
}

struct Loop {
  core::VehicleParams v;
  Nanos period = 1'000'000;  // 1 ms
  double dt = 0.001;
  TrajectoryGeneratorCore gen;
  ControllerCore ctl;
  core::DepthPlant plant;
  core::DepthState x{};
  std::uint64_t k = 0;
  bool drop_plans = false;  ///< the generator's plans do not reach the controller
  std::uint32_t delivered_plan_id = 0;
  std::vector<GoalStatusUpdate> statuses;
  explicit Loop(core::VehicleParams vp, core::PlantVariation var = {},
                ControllerCore::GeneratorLoss loss = ControllerCore::GeneratorLoss::Hold)
      : v(vp), gen(vp, loop_options(1'000'000)), ctl(vp, loss), plant(vp.model, var, vp.limits) {}
  StateSample state() const {
    StateSample s;
    s.stamp_ns = static_cast<Nanos>(k) * period;
    s.step_k = k;
    s.seq = k + 1;
    s.depth_m = x.depth_m;
    s.velocity_mps = x.velocity_mps;
    return s;
  }
  /// The generator's current decision, as the controller receives it.
  void deliver() {
    if (drop_plans || gen.plan_id() == delivered_plan_id) return;
    ctl.on_plan(gen.plan_message());
    delivered_plan_id = gen.plan_id();
  }
  ControllerCore::Command step() {
    const StateSample s = state();
    gen.on_state(s, statuses);
    deliver();
    const auto c = ctl.on_state(s);
    const double u = plant.clip(c.heave_force_n);
    x = plant.step_rk4(static_cast<double>(k) * dt, x, u, dt);
    ++k;
    return c;
  }
};

}  // namespace uuv::stack::testing

#include "uuv/ident/synthetic.hpp"

#include <cmath>
#include <memory>

#include "uuv/core/controller.hpp"
#include "uuv/core/thrust_design.hpp"
#include "uuv/core/trajectory.hpp"

namespace uuv::ident {
namespace {

// The plant and the measurement path, stepped one control period at a time.
class World {
 public:
  World(const Truth& t, const DiveOptions& o)
      : plant_(t.model, t.variation, t.limits), o_(o), dt_(1.0 / o.rate_hz) {
    x_.depth_m = o.start_depth_m;
    x_.velocity_mps = o.start_velocity_mps;
    if (o.sensor) {
      path_ = std::make_unique<SensedDepthPath>(
          *o.sensor, o.filter ? *o.filter : filter_params_for(*o.sensor));
      path_->on_truth(0.0, x_.depth_m);
    }
  }
  double dt() const { return dt_; }
  const core::DepthState& truth() const { return x_; }
  DepthEstimate state(double t, double u) {
    if (!path_)
      return DepthEstimate{x_.depth_m, x_.velocity_mps, plant_.acceleration(t, x_, u), true};
    return path_->state_at(t);
  }
  double clip(double u) const { return plant_.clip(u); }
  void step(double t, double u) {
    const int n = std::max(1, o_.substeps);
    const double h = dt_ / n;
    for (int i = 0; i < n; ++i) {
      x_ = plant_.step_rk4(t + i * h, x_, u, h);
      if (path_) path_->on_truth(t + (i + 1) * h, x_.depth_m);
    }
  }

 private:
  core::DepthPlant plant_;
  DiveOptions o_;
  double dt_;
  core::DepthState x_{};
  std::unique_ptr<SensedDepthPath> path_;
};

}  // namespace

Dive fly_profile(const Truth& truth, const std::function<double(double)>& force, double duration_s,
                 const DiveOptions& o) {
  Dive d;
  World w(truth, o);
  const long steps = static_cast<long>(std::floor(duration_s * o.rate_hz + 1e-9));
  d.samples.reserve(static_cast<std::size_t>(steps + 1));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * w.dt();
    const double u = w.clip(force(t));
    const DepthEstimate e = w.state(t, u);
    d.samples.push_back({t, w.truth().depth_m, w.truth().velocity_mps, e.depth_m, e.velocity_mps,
                         e.accel_mps2, u, -1});
    w.step(t, u);
  }
  return d;
}

Dive fly_mission(const core::VehicleParams& v, const Truth& truth, const std::vector<Leg>& legs,
                 const DiveOptions& o) {
  Dive d;
  World w(truth, o);
  const core::SlidingModeController ctl(v);
  core::DepthPlan plan;
  bool have_plan = false;
  double plan_t0 = 0, within_since = -1;
  std::size_t leg = 0;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * w.dt();
    DepthEstimate e = w.state(t, 0.0);
    if (!e.valid) e = DepthEstimate{w.truth().depth_m, 0, 0, true};
    if (leg >= legs.size()) break;
    const Leg& L = legs[leg];
    if (!have_plan) {
      core::ForcePair forces = L.kind == LegKind::EnergySaving ? v.energy_saving : v.time_optimal;
      const core::PlanStart start{0.0, e.depth_m, e.velocity_mps};
      if (L.kind == LegKind::Timed) {
        const double N = v.model.N_n;
        const double gamma = (v.time_optimal.u2_n - N) / (N - v.time_optimal.u1_n);
        core::ThrustDesign td;
        std::string why;
        if (!core::design_thrust(v.model, v.trajectory, start, L.depth_m, L.arrival_time_s, gamma,
                                 v.limits, td, why)) {
          d.ok = false;
          d.error = "leg " + std::to_string(leg) + ": " + why;
          return d;
        }
        forces = td.forces;
      }
      const auto pe =
          core::DepthPlan::compute(v.model, forces, v.trajectory, start, L.depth_m, plan);
      if (pe != core::PlanError::Ok) {
        d.ok = false;
        d.error = "leg " + std::to_string(leg) + ": " + core::describe(pe);
        return d;
      }
      have_plan = true;
      plan_t0 = t;
      within_since = -1;
    }
    const double tp = t - plan_t0;
    const core::Setpoint sp = plan.evaluate(tp);
    const double u = w.clip(ctl.update(e.depth_m, e.velocity_mps, sp).thrust_n);
    if (o.sensor == std::nullopt) e.accel_mps2 = w.state(t, u).accel_mps2;
    d.samples.push_back({t, w.truth().depth_m, w.truth().velocity_mps, e.depth_m, e.velocity_mps,
                         e.accel_mps2, u, static_cast<int>(leg)});
    if (tp >= plan.end_time()) {
      const bool in = std::fabs(e.depth_m - L.depth_m) <= L.tolerance_m &&
                      (within_since >= 0 || std::fabs(e.velocity_mps) <= L.settle_velocity_mps);
      if (!in)
        within_since = -1;
      else if (within_since < 0)
        within_since = t;
      if (within_since >= 0 && t - within_since >= L.hold_s - 1e-9) {
        ++leg;
        ++d.legs_done;
        have_plan = false;
      } else if (tp > plan.end_time() + L.timeout_s) {
        d.ok = false;
        d.error = "leg " + std::to_string(leg) + ": not reached within its planned time + timeout";
        return d;
      }
    }
    w.step(t, u);
  }
  return d;
}

DiveRecord to_record(const Dive& d) {
  DiveRecord r;
  r.t_s.reserve(d.samples.size());
  for (const auto& s : d.samples) {
    r.t_s.push_back(s.t_s);
    r.depth_m.push_back(s.depth_m);
    r.velocity_mps.push_back(s.velocity_mps);
    r.force_t_s.push_back(s.t_s);
    r.force_n.push_back(s.force_n);
  }
  return r;
}

}  // namespace uuv::ident

#include "uuv/ident/commissioning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "uuv/core/margins.hpp"
#include "uuv/core/trajectory.hpp"

namespace uuv::ident {

core::UncertaintyBounds derive_bounds(const Estimate& e, const BoundsRule& r) {
  core::UncertaintyBounds u;
  const auto& m = e.model;
  u.delta_a_kg = std::max(r.ci_factor * e.a_ci.half(), r.rel_floor * m.a_kg);
  u.delta_b_kg_per_m = std::max(r.ci_factor * e.b_ci.half(), r.rel_floor * m.b_kg_per_m);
  u.delta_N_n = r.ci_factor * e.N_ci.half();
  double umax = 0;
  for (double f : e.trace.force_n) umax = std::max(umax, std::fabs(f));
  double dmax = 0;
  for (double d : e.window_force_n) dmax = std::max(dmax, std::fabs(d));
  dmax = std::max(dmax, e.local_force_max_n);
  u.D_n = std::max({r.D_floor_n, r.force_floor * umax, r.window_factor * dmax});
  return u;
}

namespace {
std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}
}  // namespace

CheckResult check_vehicle(const core::VehicleParams& v, double depth, double mu) {
  CheckResult c;
  const double N = v.model.N_n;
  if (!(N > 0))
    c.errors.push_back("model.N = " + num(N) +
                       " N: EST needs N > 0 (the energy-saving ascent floats up with u = 0); "
                       "the vehicle is heavy — add buoyancy (foam) and identify again");
  for (const auto* fp : {&v.time_optimal, &v.energy_saving}) {
    const char* name = fp == &v.time_optimal ? "thrust.time_optimal" : "thrust.energy_saving";
    const std::string e = core::validate_forces(v.model, *fp, name);
    if (!e.empty())
      c.errors.push_back(e + " with the identified N = " + num(N) +
                         " N: redesign the pair (uuv_design thrust) for the new model");
  }
  if (c.errors.empty()) {
    const std::string e = core::validate(v);
    if (!e.empty()) c.errors.push_back(e);
  }
  if (!c.errors.empty()) {
    c.flyable = false;
    return c;
  }
  const double d = std::min(depth, v.max_depth_m);
  for (const auto mode : {core::Mode::TimeOptimal, core::Mode::EnergySaving}) {
    const auto& f = v.forces(mode);
    const std::string name = std::string("thrust.") +
                             (mode == core::Mode::TimeOptimal ? "time_optimal" : "energy_saving");
    core::DepthPlan plan;
    if (core::DepthPlan::compute(v.model, f, v.trajectory, {}, d, plan) != core::PlanError::Ok) {
      c.warnings.push_back(name + ": cannot plan the " + num(d) + " m design descent");
      continue;
    }
    core::MarginResult m;
    std::string why;
    if (!core::thrust_margins(v, f, plan, mu, m, why)) {
      c.warnings.push_back(name + ": thrust margins (Ch. 5.2): " + why);
      continue;
    }
    if (mode == core::Mode::TimeOptimal) {
      c.u_high_needed_n = m.u_high_n;
      c.u_low_needed_n = m.u_low_n;
    }
    if (m.u_high_n > v.limits.high_n)
      c.warnings.push_back(name + ": u2 + pTM = " + num(m.u_high_n) +
                           " N exceeds thrust.limits.high = " + num(v.limits.high_n) +
                           " N (Ch. 5.2 margins, mu = " + num(mu) +
                           "): lower u2 or the bounds, or the tracking guarantee is lost");
    if (m.u_low_n < v.limits.low_n)
      c.warnings.push_back(name + ": u1 + nTM = " + num(m.u_low_n) +
                           " N is below thrust.limits.low = " + num(v.limits.low_n) +
                           " N (Ch. 5.2 margins, mu = " + num(mu) +
                           "): raise u1 or the bounds, or the tracking guarantee is lost");
  }
  return c;
}

}  // namespace uuv::ident

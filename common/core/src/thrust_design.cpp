#include "uuv/core/thrust_design.hpp"

#include <cmath>
#include <sstream>

namespace uuv::core {
namespace {

// Forces in the descent convention for a net-force scale f2 on the axis `sign`.
ForcePair forces_for(const DepthModel& m, double sign, double f2, double gamma) {
  const double f1 = -f2 / gamma;                  // Eq. 120
  if (sign > 0) return {f1 + m.N_n, f2 + m.N_n};  // Eqs. 121-122
  // Ascent axis: f2 = N - u1, f1 = N - u2.
  return {m.N_n - f2, m.N_n - f1};
}

// Largest net-force scale f2 the thrusters allow on the axis `sign` (Eqs. 120-122 solved for
// f2 with u1 >= low and u2 <= high; on the ascent axis the roles of the limits swap).
double f2_capacity(const DepthModel& m, double sign, double gamma, const ThrustLimits& lim) {
  const double Nn = m.N_n;
  return sign > 0 ? std::fmin(lim.high_n - Nn, gamma * (Nn - lim.low_n))
                  : std::fmin(Nn - lim.low_n, gamma * (lim.high_n - Nn));
}

// One message for an arrival time the thrusters cannot give, whichever continuity.
std::string infeasible_arrival(double T, const ThrustLimits& lim, double gamma, double te_fast) {
  std::ostringstream os;
  os << "arrival in " << T << " s is infeasible: the fastest plan within thrust limits ["
     << lim.low_n << ", " << lim.high_n << "] N with gamma " << gamma << " takes " << te_fast
     << " s";
  return os.str();
}

}  // namespace

bool design_thrust_closed_form(const DepthModel& m, double xi, double ze, double te, double gamma,
                               ThrustDesign& out, std::string& why) {
  if (!(ze > 0) || !std::isfinite(ze)) {
    why = "depth must be > 0";
    return false;
  }
  if (!(te > 0) || !std::isfinite(te)) {
    why = "time must be > 0";
    return false;
  }
  if (!(gamma > 0) || !std::isfinite(gamma)) {
    why = "gamma must be > 0";
    return false;
  }
  if (!(xi > 0 && xi < 1)) {
    why = "xi must be in (0, 1)";
    return false;
  }
  const double a = m.a_kg, b = m.b_kg_per_m;
  // Eq. 116: the Plan I threshold does not depend on the force scale.
  const double ze_star = (a / b) * std::log(std::sqrt((1.0 + gamma) / (1.0 - xi * xi)));
  if (!(ze > ze_star)) {
    std::ostringstream os;
    os << "not a Plan I case: depth " << ze << " m <= z_e* = " << ze_star
       << " m (Eq. 116); the closed form of Eq. 119 needs a cruise";
    why = os.str();
    return false;
  }
  // Eq. 119
  const double sg = std::sqrt(gamma);
  const double bracket =
      a * std::log((1.0 + xi) / std::sqrt(1.0 + gamma)) + a * sg * std::atan(sg) + b * ze;
  const double f2 = bracket * bracket / (b * te * te);
  out.f2_n = f2;
  out.f1_n = -f2 / gamma;
  out.forces = forces_for(m, 1.0, f2, gamma);
  TrajectoryOptions opt;
  opt.xi = xi;
  opt.continuity = Continuity::Paper;
  DepthPlan p;
  if (DepthPlan::compute(m, out.forces, opt, {}, ze, p) != PlanError::Ok) {
    why = "the designed forces do not give a valid plan";
    return false;
  }
  out.te_s = p.end_time();
  return true;
}

bool design_thrust_closed_form(const DepthModel& m, double xi, double ze, double te, double gamma,
                               const ThrustLimits& lim, ThrustDesign& out, std::string& why) {
  ThrustDesign d;
  if (!design_thrust_closed_form(m, xi, ze, te, gamma, d, why)) return false;
  const double f2_cap = f2_capacity(m, 1.0, gamma, lim);
  if (!(f2_cap > 0)) {
    why = "thrust limits leave no driving force";
    return false;
  }
  if (d.f2_n > f2_cap * (1.0 + 1e-12)) {
    // Eq. 119 solved for t_e at the capacity: t_e = bracket / sqrt(b f2); the Plan I
    // threshold (Eq. 116) does not depend on the force scale, so this plan is Plan I too.
    const double te_fast = te * std::sqrt(d.f2_n / f2_cap);
    why = infeasible_arrival(te, lim, gamma, te_fast);
    return false;
  }
  out = d;
  return true;
}

bool design_thrust(const DepthModel& m, const TrajectoryOptions& opt, const PlanStart& start,
                   double target, double T, double gamma, const ThrustLimits& lim,
                   ThrustDesign& out, std::string& why) {
  if (!std::isfinite(target) || !std::isfinite(start.depth_m) ||
      !std::isfinite(start.velocity_mps)) {
    why = "start and target must be finite";
    return false;
  }
  if (!(T > 0) || !std::isfinite(T)) {
    why = "arrival time must be > 0 s";
    return false;
  }
  if (!(gamma > 0) || !std::isfinite(gamma)) {
    why = "gamma must be > 0";
    return false;
  }
  const double err = target - start.depth_m;
  if (std::fabs(err) < 1e-12 && std::fabs(start.velocity_mps) < 1e-12) {
    why = "already at the target";
    return false;
  }
  const double sign = err != 0 ? (err > 0 ? 1.0 : -1.0) : (start.velocity_mps > 0 ? 1.0 : -1.0);
  auto te_of = [&](double f2, double& te) {
    DepthPlan p;
    if (DepthPlan::compute(m, forces_for(m, sign, f2, gamma), opt, start, target, p) !=
        PlanError::Ok)
      return false;
    te = p.end_time() - start.t_s;
    return true;
  };
  // Largest force scale the thrusters allow on this axis.
  const double f2_cap = f2_capacity(m, sign, gamma, lim);
  if (!(f2_cap > 0)) {
    why = "thrust limits leave no driving force";
    return false;
  }
  double te_fast = 0;
  if (!te_of(f2_cap, te_fast)) {
    why = "no plan at the thruster capacity";
    return false;
  }
  if (T < te_fast) {
    why = infeasible_arrival(T, lim, gamma, te_fast);
    return false;
  }
  // Bisection in log(f2): t_e is decreasing in f2.
  double lo = std::log(f2_cap) - 40.0, hi = std::log(f2_cap);
  double te = 0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!te_of(std::exp(mid), te)) {
      why = "planning failed during the design";
      return false;
    }
    if (te > T)
      lo = mid;
    else
      hi = mid;
  }
  const double f2 = std::exp(0.5 * (lo + hi));
  te_of(f2, te);
  if (std::fabs(te - T) > 1e-6 * std::fmax(1.0, T)) {
    std::ostringstream os;
    os << "arrival in " << T << " s is not reachable with gamma " << gamma << " (closest " << te
       << " s)";
    why = os.str();
    return false;
  }
  out.f2_n = f2;
  out.f1_n = -f2 / gamma;
  out.forces = forces_for(m, sign, f2, gamma);
  out.te_s = te;
  return true;
}

}  // namespace uuv::core

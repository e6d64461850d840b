#include "uuv/core/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace uuv::core {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
// A start speed within this relative distance of v_m is treated as the cruise itself.
constexpr double kCruiseRelTol = 1e-12;
// Positions/velocities below these are "at the target, at rest".
constexpr double kPosTol = 1e-12;
constexpr double kVelTol = 1e-12;

// ln cosh x without overflow.
double lncosh(double x) noexcept {
  const double ax = std::fabs(x);
  return ax + std::log1p(std::exp(-2.0 * ax)) - kLn2;
}
// ln sinh x for x > 0 without overflow and accurate for small x.
double lnsinh(double x) noexcept {
  if (x < 1.0) return std::log(std::sinh(x));
  return x + std::log1p(-std::exp(-2.0 * x)) - kLn2;
}
// sech^2 x and csch^2 x, stable for large |x|.
double sech2(double x) noexcept {
  const double e = std::exp(-2.0 * std::fabs(x));
  return 4.0 * e / ((1.0 + e) * (1.0 + e));
}
double csch2(double x) noexcept {
  if (x < 1.0) {
    const double s = std::sinh(x);
    return 1.0 / (s * s);
  }
  const double e = std::exp(-2.0 * x);
  return 4.0 * e / ((1.0 - e) * (1.0 - e));
}

// acosh(C) with C = (2 e^L + c) / (1 + g), computed in the log domain when e^L is large.
// This is the switching condition of Plan II generalised to any start [Eqs. 80-83].
double acosh_of(double L, double c, double g) noexcept {
  if (L < 30.0) {
    const double C = (2.0 * std::exp(L) + c) / (1.0 + g);
    return std::acosh(std::max(1.0, C));
  }
  // ln C = L + ln 2 - ln(1+g) + ln(1 + c e^-L / 2); acosh C = ln C + ln(1 + sqrt(1 - C^-2)).
  const double lnC = L + kLn2 - std::log1p(g) + std::log1p(0.5 * c * std::exp(-L));
  return lnC + std::log1p(std::sqrt(std::max(0.0, 1.0 - std::exp(-2.0 * lnC))));
}

// Net forces on an axis pointing `sign` (+1 down, -1 up): f = sign * (u - N) [Eq. 11].
struct AxisForces {
  double f2;  // driving (> 0)
  double f1;  // braking (< 0)
  double u2;  // thrust producing f2
  double u1;  // thrust producing f1
};
AxisForces axis_forces(const DepthModel& m, const ForcePair& f, double sign) noexcept {
  if (sign > 0) return {f.u2_n - m.N_n, f.u1_n - m.N_n, f.u2_n, f.u1_n};
  // Mirror y = -z: a y'' + b y'|y'| = N - u; driving up needs the reverse thrust u1.
  return {m.N_n - f.u1_n, m.N_n - f.u2_n, f.u1_n, f.u2_n};
}

class Builder {
 public:
  Builder(const DepthModel& m, std::array<Arc, DepthPlan::kMaxSegments>& arcs, int& n)
      : m_(m), arcs_(arcs), n_(n) {}

  double add(ArcKind kind, double t0, double dur, double z0, double sign, double vs, double k,
             double th0, double u) {
    Arc& a = arcs_[static_cast<std::size_t>(n_++)];
    a.kind = kind;
    a.t_start_s = t0;
    a.t_end_s = t0 + dur;
    a.z_start_m = z0;
    a.sign = sign;
    a.v_scale_mps = vs;
    a.rate_per_s = k;
    a.phase0 = th0;
    a.thrust_n = u;
    return a.t_end_s;
  }
  // Depth at the end of the last arc.
  double end_depth() const {
    return last().evaluate(last().t_end_s, m_.a_kg / m_.b_kg_per_m).depth_m;
  }
  const Arc& last() const { return arcs_[static_cast<std::size_t>(n_ - 1)]; }

 private:
  const DepthModel& m_;
  std::array<Arc, DepthPlan::kMaxSegments>& arcs_;
  int& n_;
};

}  // namespace

double stopping_distance(const DepthModel& m, double f1_n, double v_mps) noexcept {
  // Eq. 66 with v_m replaced by the current speed.
  return 0.5 * (m.a_kg / m.b_kg_per_m) * std::log1p(m.b_kg_per_m * v_mps * v_mps / (-f1_n));
}

const char* describe(PlanError e) noexcept {
  switch (e) {
    case PlanError::Ok:
      return "ok";
    case PlanError::NonFiniteInput:
      return "start state, time or target is not a finite number";
    case PlanError::InvalidModel:
      return "model parameters a and b must be > 0";
    case PlanError::InvalidForces:
      return "forces must satisfy u1 < N < u2 (braking net force < 0 < driving net force)";
    case PlanError::InvalidXi:
      return "xi must be in (0, 1)";
    case PlanError::InvalidArcs:
      return "arcs: count not in 1..6, a non-finite value, an unknown kind or sign, unordered "
             "times, or no final hold";
  }
  return "unknown";
}

Setpoint Arc::evaluate(double t_s, double a_over_b) const noexcept {
  const double tau = std::clamp(t_s, t_start_s, t_end_s) - t_start_s;
  double y = 0, yd = 0, ydd = 0;
  switch (kind) {
    case ArcKind::Accelerate: {  // Eqs. 24, 25, 27 (with c1 from th0)
      const double th = rate_per_s * tau + phase0;
      y = a_over_b * (lncosh(th) - lncosh(phase0));
      yd = v_scale_mps * std::tanh(th);
      ydd = v_scale_mps * rate_per_s * sech2(th);
      break;
    }
    case ArcKind::Decay: {
      const double th = rate_per_s * tau + phase0;
      y = a_over_b * (lnsinh(th) - lnsinh(phase0));
      yd = v_scale_mps / std::tanh(th);
      ydd = -v_scale_mps * rate_per_s * csch2(th);
      break;
    }
    case ArcKind::Brake: {  // Eqs. 39, 40, 42 (with c4 from th0)
      const double ps = std::max(0.0, phase0 - rate_per_s * tau);
      y = a_over_b * (std::log(std::cos(ps)) - std::log(std::cos(phase0)));
      yd = v_scale_mps * std::tan(ps);
      const double c = std::cos(ps);
      ydd = -v_scale_mps * rate_per_s / (c * c);
      break;
    }
    case ArcKind::Cruise:  // Eqs. 29-31
      y = v_scale_mps * tau;
      yd = v_scale_mps;
      break;
    case ArcKind::Hold:
      break;
  }
  Setpoint sp;
  sp.depth_m = z_start_m + sign * y;
  sp.velocity_mps = sign * yd;
  sp.accel_mps2 = sign * ydd;
  sp.thrust_n = thrust_n;
  return sp;
}

PlanError DepthPlan::compute(const DepthModel& model, const ForcePair& forces,
                             const TrajectoryOptions& options, const PlanStart& start,
                             double target_m, DepthPlan& out) noexcept {
  if (!std::isfinite(start.t_s) || !std::isfinite(start.depth_m) ||
      !std::isfinite(start.velocity_mps) || !std::isfinite(target_m))
    return PlanError::NonFiniteInput;
  if (!(model.a_kg > 0) || !(model.b_kg_per_m > 0) || !std::isfinite(model.N_n) ||
      !std::isfinite(model.a_kg) || !std::isfinite(model.b_kg_per_m))
    return PlanError::InvalidModel;
  if (!(forces.u1_n < model.N_n) || !(model.N_n < forces.u2_n) || !std::isfinite(forces.u1_n) ||
      !std::isfinite(forces.u2_n))
    return PlanError::InvalidForces;
  if (!(options.xi > 0 && options.xi < 1)) return PlanError::InvalidXi;

  DepthPlan p;
  p.a_over_b_ = model.a_kg / model.b_kg_per_m;
  p.target_m_ = target_m;
  const double aob = p.a_over_b_;
  const double a = model.a_kg, b = model.b_kg_per_m;
  Builder bld(model, p.arcs_, p.n_);

  double t = start.t_s;
  double z = start.depth_m;
  double v = start.velocity_mps;
  const double err = target_m - z;

  // --- 1. Brake to rest first when the target cannot be reached without reversing:
  //        moving away from it, or closer than the stopping distance (beyond the seed).
  if (std::fabs(v) > kVelTol) {
    const double sm = v > 0 ? 1.0 : -1.0;
    const AxisForces fm = axis_forces(model, forces, sm);
    const double stop = stopping_distance(model, fm.f1, std::fabs(v));
    const double ahead = sm * err;  // distance to the target along the motion
    if (ahead < stop - 1e-9) {
      const double vb = std::sqrt(-fm.f1 / b);
      const double k1 = std::sqrt(-b * fm.f1) / a;
      const double th0 = std::atan(std::fabs(v) / vb);
      t = bld.add(ArcKind::Brake, t, th0 / k1, z, sm, vb, k1, th0, fm.u1);
      z = z + sm * stop;
      v = 0.0;
    }
  }

  Milestones& ms = p.ms_;
  const double rem = target_m - z;
  if (std::fabs(rem) <= kPosTol && std::fabs(v) <= kVelTol) {
    // Already at rest at the target.
    ms = Milestones{};
    ms.t0_s = ms.t1_s = ms.t2_s = ms.te_s = t;
    ms.z1_m = ms.z2_m = target_m;
    bld.add(ArcKind::Hold, t, 0.0, target_m, 1.0, 0, 0, 0, model.N_n);
    out = p;
    return PlanError::Ok;
  }

  // --- 2. Main leg on the axis that points to the target; w0 >= 0 by construction of step 1
  //        (a start speed toward the target within the stopping distance is kept).
  const double sg = std::fabs(rem) > kPosTol ? (rem > 0 ? 1.0 : -1.0) : (v > 0 ? 1.0 : -1.0);
  const AxisForces f = axis_forces(model, forces, sg);
  const double w0 = std::max(0.0, sg * v);
  const double L = std::max(0.0, sg * rem);
  const double vm = std::sqrt(f.f2 / b);  // Eq. 29
  const double vb = std::sqrt(-f.f1 / b);
  const double k2 = std::sqrt(b * f.f2) / a;   // exponent rate of Eq. 24
  const double k1 = std::sqrt(-b * f.f1) / a;  // rate of Eq. 39
  const double gamma = f.f2 / (-f.f1);         // Eq. 77
  const double xi = options.xi;

  ms.direction = sg;
  ms.f1_n = f.f1;
  ms.f2_n = f.f2;
  ms.gamma = gamma;
  ms.vm_mps = vm;
  ms.t0_s = t;
  ms.dz3_star_m = 0.5 * aob * std::log1p(gamma);  // Eq. 66/115
  const double th_xi = std::atanh(xi);            // Eq. 49: -1/2 ln((1-xi)/(1+xi))

  enum class Start { Below, AtVm, Above } start_kind;
  if (std::fabs(w0 - vm) <= kCruiseRelTol * vm)
    start_kind = Start::AtVm;
  else
    start_kind = w0 < vm ? Start::Below : Start::Above;

  // Landmark z1*: distance from w0 to xi*v_m on the f2 arc [Eq. 51, 114 for w0 = 0].
  double th0 = 0;
  if (start_kind == Start::Below) {
    th0 = std::atanh(w0 / vm);
    ms.z1_star_m = w0 < xi * vm ? aob * (lncosh(th_xi) - lncosh(th0)) : 0.0;
  }
  ms.ze_star_m = ms.z1_star_m + ms.dz3_star_m;  // Eq. 44

  const bool paper_plan_one = options.continuity == Continuity::Paper &&
                              start_kind == Start::Below && w0 < xi * vm && L > ms.ze_star_m;
  double z_switch = z, v_switch = 0;
  if (paper_plan_one) {
    // Plan I exactly as Eqs. 49-54: segment I to xi*v_m, cruise at v_m, brake from v_m.
    const double t1 = bld.add(ArcKind::Accelerate, t, (th_xi - th0) / k2, z, sg, vm, k2, th0, f.u2);
    const double z1 = z + sg * ms.z1_star_m;
    const double t2 = bld.add(ArcKind::Cruise, t1, (L - ms.ze_star_m) / vm, z1, sg, vm, 0, 0, f.u2);
    ms.plan_one = true;
    ms.t1_s = t1;
    ms.v1_mps = sg * xi * vm;  // Eq. 50
    ms.z1_m = z1;
    ms.t2_s = t2;                             // Eq. 52
    ms.v2_mps = sg * vm;                      // Eq. 53
    ms.z2_m = target_m - sg * ms.dz3_star_m;  // Eq. 54
    z_switch = ms.z2_m;
    v_switch = vm;
    t = t2;
  } else {
    // Exact single switch: the f2 arc until the braking curve through the target is met.
    // Generalised Eqs. 73-84: with theta the arc phase at the switch,
    //   Below: cosh 2theta = (2 e^Lam - 1 + gamma)/(1 + gamma), Lam = 2bL/a + 2 ln cosh th0
    //   Above: cosh 2theta = (2 e^Lam + 1 - gamma)/(1 + gamma), Lam = 2bL/a + 2 ln sinh th0
    // For w0 = 0 the first is exactly Eq. 80-83 (cosh 2theta = n, x = e^{2 theta}).
    double t_sw = t, y_sw = 0;
    if (start_kind == Start::Below) {
      const double lam = 2.0 * L / aob + 2.0 * lncosh(th0);
      const double th_s = std::max(th0, 0.5 * acosh_of(lam, gamma - 1.0, gamma));
      v_switch = vm * std::tanh(th_s);
      y_sw = aob * (lncosh(th_s) - lncosh(th0));
      const bool crosses_xi = w0 < xi * vm && v_switch > xi * vm;
      if (crosses_xi) {
        // Segment I up to the landmark t1* (velocity xi*v_m), then the same arc continues
        // ("segment II", within the critical band) to the switch: no velocity step.
        const double t1 =
            bld.add(ArcKind::Accelerate, t, (th_xi - th0) / k2, z, sg, vm, k2, th0, f.u2);
        ms.t1_s = t1;
        ms.v1_mps = sg * xi * vm;
        ms.z1_m = z + sg * ms.z1_star_m;
        t_sw =
            bld.add(ArcKind::Accelerate, t1, (th_s - th_xi) / k2, ms.z1_m, sg, vm, k2, th_xi, f.u2);
      } else if (th_s > th0) {
        t_sw = bld.add(ArcKind::Accelerate, t, (th_s - th0) / k2, z, sg, vm, k2, th0, f.u2);
      }
    } else if (start_kind == Start::Above) {
      const double thA = std::atanh(vm / w0);  // acoth(w0/vm)
      const double lam = 2.0 * L / aob + 2.0 * lnsinh(thA);
      const double th_s = std::max(thA, 0.5 * acosh_of(lam, 1.0 - gamma, gamma));
      v_switch = vm / std::tanh(th_s);
      y_sw = aob * (lnsinh(th_s) - lnsinh(thA));
      if (th_s > thA)
        t_sw = bld.add(ArcKind::Decay, t, (th_s - thA) / k2, z, sg, vm, k2, thA, f.u2);
    } else {  // already at v_m: cruise, then brake from v_m
      const double lc = std::max(0.0, L - ms.dz3_star_m);
      v_switch = vm;
      y_sw = lc;
      if (lc > 0) t_sw = bld.add(ArcKind::Cruise, t, lc / vm, z, sg, vm, 0, 0, f.u2);
    }
    ms.plan_one = v_switch >= xi * vm;
    ms.t2_s = t_sw;
    ms.v2_mps = sg * v_switch;
    ms.z2_m = z + sg * y_sw;
    if (!(w0 < xi * vm && v_switch > xi * vm)) {  // no landmark t1 inside the leg
      if (ms.plan_one) {
        ms.t1_s = t;  // already in the critical band at the start of the leg
        ms.v1_mps = sg * w0;
        ms.z1_m = z;
      } else {  // Plan II: t1 = t2, v1 = v2, z1 = z2 (note to Eq. 67)
        ms.t1_s = ms.t2_s;
        ms.v1_mps = ms.v2_mps;
        ms.z1_m = ms.z2_m;
      }
    }
    z_switch = ms.z2_m;
    t = t_sw;
  }

  // --- 3. Braking arc to rest at the target [system (III), Eqs. 38-43, 56].
  if (v_switch > kVelTol) {
    const double thb = std::atan(v_switch / vb);
    t = bld.add(ArcKind::Brake, t, thb / k1, z_switch, sg, vb, k1, thb, f.u1);
  }
  ms.te_s = t;
  bld.add(ArcKind::Hold, t, 0.0, target_m, sg, 0, 0, 0, model.N_n);
  out = p;
  return PlanError::Ok;
}

Setpoint DepthPlan::evaluate(double t_s) const noexcept {
  int i = 0;
  while (i + 1 < n_ && t_s >= arcs_[static_cast<std::size_t>(i)].t_end_s) ++i;
  Setpoint sp = arcs_[static_cast<std::size_t>(i)].evaluate(t_s, a_over_b_);
  sp.segment = i;
  return sp;
}

PlanError DepthPlan::assemble(const Arc* arcs, int count, double a_over_b, double target_m,
                              double end_time_s, DepthPlan& out) noexcept {
  if (arcs == nullptr || count < 1 || count > kMaxSegments) return PlanError::InvalidArcs;
  if (!std::isfinite(a_over_b) || !(a_over_b > 0) || !std::isfinite(target_m) ||
      !std::isfinite(end_time_s))
    return PlanError::InvalidArcs;
  for (int i = 0; i < count; ++i) {
    const Arc& arc = arcs[i];
    const bool known_kind = arc.kind == ArcKind::Accelerate || arc.kind == ArcKind::Decay ||
                            arc.kind == ArcKind::Brake || arc.kind == ArcKind::Cruise ||
                            arc.kind == ArcKind::Hold;
    if (!known_kind || (arc.sign != 1.0 && arc.sign != -1.0)) return PlanError::InvalidArcs;
    const double values[] = {arc.t_start_s,  arc.t_end_s, arc.z_start_m, arc.v_scale_mps,
                             arc.rate_per_s, arc.phase0,  arc.thrust_n};
    for (const double v : values)
      if (!std::isfinite(v)) return PlanError::InvalidArcs;
    if (arc.t_end_s < arc.t_start_s) return PlanError::InvalidArcs;
    if (i > 0 && arc.t_start_s != arcs[i - 1].t_end_s) return PlanError::InvalidArcs;
  }
  if (arcs[count - 1].kind != ArcKind::Hold) return PlanError::InvalidArcs;
  DepthPlan p;
  for (int i = 0; i < count; ++i) p.arcs_[static_cast<std::size_t>(i)] = arcs[i];
  p.n_ = count;
  p.a_over_b_ = a_over_b;
  p.target_m_ = target_m;
  p.ms_.te_s = end_time_s;
  out = p;
  return PlanError::Ok;
}

}  // namespace uuv::core

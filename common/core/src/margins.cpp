#include "uuv/core/margins.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace uuv::core {
namespace {

// q(T, r) = c0 + cTT T^2 + cT T + crr r^2 + cr r + cTr T r on [T0,T1] x [r0,r1].
struct Quad {
  double c0 = 0, cTT = 0, cT = 0, crr = 0, cr = 0, cTr = 0;
  double operator()(double T, double r) const {
    return c0 + cTT * T * T + cT * T + crr * r * r + cr * r + cTr * T * r;
  }
};

struct Extremum {
  double value, T, r;
};

// Extremum (max if sign=+1, min if sign=-1) over the rectangle: the nine candidates.
Extremum extremum(const Quad& q, double T0, double T1, double r0, double r1, double sign) {
  Extremum best{-sign * INFINITY, T0, r0};
  auto consider = [&](double T, double r) {
    if (T < T0 || T > T1 || r < r0 || r > r1 || !std::isfinite(T) || !std::isfinite(r)) return;
    const double val = q(T, r);
    if (sign * val > sign * best.value) best = {val, T, r};
  };
  // corners (points 1-4)
  consider(T0, r0);
  consider(T0, r1);
  consider(T1, r0);
  consider(T1, r1);
  // edges T fixed: dq/dr = 2 crr r + cr + cTr T = 0 (points 5-6)
  if (q.crr != 0)
    for (double T : {T0, T1}) consider(T, -(q.cr + q.cTr * T) / (2.0 * q.crr));
  // edges r fixed: dq/dT = 2 cTT T + cT + cTr r = 0 (points 7-8)
  if (q.cTT != 0)
    for (double r : {r0, r1}) consider(-(q.cT + q.cTr * r) / (2.0 * q.cTT), r);
  // interior (point 9): [2cTT cTr; cTr 2crr] [T; r] = -[cT; cr]
  const double det = 4.0 * q.cTT * q.crr - q.cTr * q.cTr;
  if (det != 0) {
    const double T = (-q.cT * 2.0 * q.crr + q.cr * q.cTr) / det;
    const double r = (-q.cr * 2.0 * q.cTT + q.cT * q.cTr) / det;
    consider(T, r);
  }
  return best;
}

}  // namespace

double margin_g_high(const VehicleParams& v, double vd, double ad, double rho) noexcept {
  const auto& u = v.uncertainty;
  const double a_max = v.model.a_kg + u.delta_a_kg, b_max = v.model.b_kg_per_m + u.delta_b_kg_per_m;
  const double phi = v.controller.phi_mps, lam = v.controller.lambda_per_s;
  // Eq. 153
  return u.delta_a_kg * ad + u.delta_b_kg_per_m * vd * vd + b_max * phi * phi * rho * rho -
         (lam * a_max - 2.0 * b_max * vd) * phi * rho;
}

double margin_g_low(const VehicleParams& v, double vd, double ad, double rho) noexcept {
  const auto& u = v.uncertainty;
  const double a_max = v.model.a_kg + u.delta_a_kg, b_min = v.model.b_kg_per_m - u.delta_b_kg_per_m;
  const double phi = v.controller.phi_mps, lam = v.controller.lambda_per_s;
  // Eq. 166
  return u.delta_a_kg * ad - u.delta_b_kg_per_m * vd * vd + b_min * phi * phi * rho * rho -
         (lam * a_max - 2.0 * b_min * vd) * phi * rho;
}

bool thrust_margins(const VehicleParams& v, const ForcePair& forces, const DepthPlan& plan,
                    double mu, MarginResult& out, std::string& why) {
  if (!(mu > 0) || !std::isfinite(mu)) {
    why = "mu must be > 0";
    return false;
  }
  const Milestones& ms = plan.milestones();
  if (ms.direction < 0 || ms.te_s <= ms.t0_s) {
    why = "thrust margins are defined for a descent plan (the seed's Ch. 5 setting)";
    return false;
  }
  const auto& un = v.uncertainty;
  const double a = v.model.a_kg, b = v.model.b_kg_per_m;
  const double a_max = a + un.delta_a_kg, b_max = b + un.delta_b_kg_per_m,
               b_min = b - un.delta_b_kg_per_m;
  const double phi = v.controller.phi_mps, lam = v.controller.lambda_per_s;
  const double f2 = ms.f2_n, f1 = ms.f1_n;
  const double vm = std::sqrt(f2 / b), vb = std::sqrt(-f1 / b);
  const double common = un.delta_N_n + un.D_n + v.controller.eta_mps2 * a_max;

  // Find the f2 arcs (segments I-II) and the braking arc (III) of the main leg.
  double T_lo = 1, T_hi = 0, Tb_hi = 0;
  bool cruise_point = false;
  double t_acc0 = ms.t0_s, k2 = std::sqrt(b * f2) / a, th_acc0 = 0;
  double t_brk0 = ms.t2_s, k1 = std::sqrt(-b * f1) / a, th_brk0 = 0;
  bool have_acc = false;
  for (int i = 0; i < plan.segment_count(); ++i) {
    const Arc& arc = plan.segment(i);
    if (arc.t_start_s < ms.t0_s - 1e-12 || arc.sign < 0) continue;
    if (arc.kind == ArcKind::Accelerate) {
      const double Ta = std::tanh(arc.phase0);
      const double Tb = std::tanh(arc.rate_per_s * (arc.t_end_s - arc.t_start_s) + arc.phase0);
      if (!have_acc) {
        t_acc0 = arc.t_start_s;
        th_acc0 = arc.phase0;
      }
      have_acc = true;
      T_lo = std::min(T_lo, Ta);
      T_hi = std::max(T_hi, Tb);
    } else if (arc.kind == ArcKind::Cruise) {
      cruise_point = true;
    } else if (arc.kind == ArcKind::Brake) {
      Tb_hi = std::tan(arc.phase0);
      t_brk0 = arc.t_start_s;
      th_brk0 = arc.phase0;
    } else if (arc.kind == ArcKind::Decay) {
      why = "thrust margins need a plan that starts below the critical velocity";
      return false;
    }
  }

  // g_h with z'_d = v_m T, z''_d = (f2/a)(1 - T^2) [Eqs. 24-25], rho in [-mu, 0].
  Quad gh;
  gh.c0 = un.delta_a_kg * f2 / a;
  gh.cTT = un.delta_b_kg_per_m * vm * vm - un.delta_a_kg * f2 / a;
  gh.crr = b_max * phi * phi;
  gh.cr = -lam * a_max * phi;
  gh.cTr = 2.0 * b_max * phi * vm;
  Extremum hi{-INFINITY, 0, 0};
  if (have_acc) hi = extremum(gh, T_lo, T_hi, -mu, 0.0, +1.0);
  if (cruise_point) {
    const Extremum c = extremum(gh, 1.0, 1.0, -mu, 0.0, +1.0);
    if (c.value > hi.value) hi = c;
  }
  if (!std::isfinite(hi.value)) {
    why = "the plan has no driving segment";
    return false;
  }

  // g_l with z'_d = v_b T, z''_d = (f1/a)(1 + T^2) [Eqs. 39-40], rho in [0, mu].
  Quad gl;
  gl.c0 = un.delta_a_kg * f1 / a;
  gl.cTT = un.delta_a_kg * f1 / a - un.delta_b_kg_per_m * vb * vb;
  gl.crr = b_min * phi * phi;
  gl.cr = -lam * a_max * phi;
  gl.cTr = 2.0 * b_min * phi * vb;
  const Extremum lo = extremum(gl, 0.0, Tb_hi, 0.0, mu, -1.0);

  out.mu = mu;
  out.g_high = hi.value;
  out.rho_high = hi.r;
  out.t_high_s = hi.T >= 1.0 ? ms.t2_s : t_acc0 + (std::atanh(hi.T) - th_acc0) / k2;
  out.g_low = lo.value;
  out.rho_low = lo.r;
  out.t_low_s = t_brk0 + (th_brk0 - std::atan(lo.T)) / k1;
  out.ptm_n = hi.value + common;           // Eq. 155 (covers Eq. 147 at rho = -mu)
  out.ntm_n = lo.value - common;           // Eq. 168
  out.u_high_n = forces.u2_n + out.ptm_n;  // Eq. 183
  out.u_low_n = forces.u1_n + out.ntm_n;   // Eq. 184
  return true;
}

}  // namespace uuv::core

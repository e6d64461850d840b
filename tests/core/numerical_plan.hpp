// Independent numerical solution of the single-switch time-optimal descent from rest:
// RK4 integration of a z'' + b z'|z'| + N = u for each phase and bisection on the switching
// time (to 1e-9 s by default). Used as the reference in tests and as the baseline in the
// benchmark; it shares no code with the closed-form planner.
#pragma once

#include <cmath>

namespace uuv::testing {

struct NumericalPlan {
  double t_switch = 0;
  double v_switch = 0;
  double z_switch = 0;
  double te = 0;
};

inline double numerical_accel(double a, double b, double N, double u, double v) {
  return (u - b * v * std::fabs(v) - N) / a;
}

// One RK4 step of (z, v) under constant u.
inline void numerical_rk4(double a, double b, double N, double u, double h, double& z, double& v) {
  const double k1z = v, k1v = numerical_accel(a, b, N, u, v);
  const double k2z = v + 0.5 * h * k1v, k2v = numerical_accel(a, b, N, u, v + 0.5 * h * k1v);
  const double k3z = v + 0.5 * h * k2v, k3v = numerical_accel(a, b, N, u, v + 0.5 * h * k2v);
  const double k4z = v + h * k3v, k4v = numerical_accel(a, b, N, u, v + h * k3v);
  z += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
  v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

// Integrates under u for time T from (z, v).
inline void numerical_phase(double a, double b, double N, double u, double T, double h, double& z,
                            double& v) {
  const long n = static_cast<long>(T / h);
  for (long i = 0; i < n; ++i) numerical_rk4(a, b, N, u, h, z, v);
  const double rest = T - static_cast<double>(n) * h;
  if (rest > 0) numerical_rk4(a, b, N, u, rest, z, v);
}

// Brakes under u1 from (z, v > 0) until v = 0 (the last step found by bisection); returns the
// braking time, updates z.
inline double numerical_brake(double a, double b, double N, double u1, double h, double& z,
                              double v, double tol) {
  double t = 0;
  for (;;) {
    double z1 = z, v1 = v;
    numerical_rk4(a, b, N, u1, h, z1, v1);
    if (v1 > 0) {
      z = z1;
      v = v1;
      t += h;
      continue;
    }
    double lo = 0, hi = h;
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      double zm = z, vm = v;
      numerical_rk4(a, b, N, u1, mid, zm, vm);
      (vm > 0 ? lo : hi) = mid;
    }
    double zm = z, vm = v;
    numerical_rk4(a, b, N, u1, lo, zm, vm);
    z = zm;
    return t + lo;
  }
}

inline NumericalPlan numerical_descent(double a, double b, double N, double u1, double u2, double L,
                                       double h = 1e-3, double tol = 1e-9) {
  // Bracket the switching time: [0, hi] with the stop point beyond L at hi.
  auto stop_at = [&](double ts, double& v_sw, double& z_sw, double& tb) {
    double z = 0, v = 0;
    numerical_phase(a, b, N, u2, ts, h, z, v);
    v_sw = v;
    z_sw = z;
    tb = v > 0 ? numerical_brake(a, b, N, u1, h, z, v, tol) : 0.0;
    return z;
  };
  double lo = 0;
  double hi = 1.0;
  double vs = 0;
  double zs = 0;
  double tb = 0;
  while (stop_at(hi, vs, zs, tb) < L) hi *= 2;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (stop_at(mid, vs, zs, tb) < L ? lo : hi) = mid;
  }
  NumericalPlan p;
  p.t_switch = 0.5 * (lo + hi);
  stop_at(p.t_switch, p.v_switch, p.z_switch, tb);
  p.te = p.t_switch + tb;
  return p;
}

}  // namespace uuv::testing

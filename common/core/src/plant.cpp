#include "uuv/core/plant.hpp"

#include <algorithm>
#include <cmath>

namespace uuv::core {

double DepthPlant::clip(double u) const noexcept {
  return std::isfinite(u) ? std::clamp(u, lim_.low_n, lim_.high_n) : 0.0;
}

double DepthPlant::acceleration(double t, const DepthState& x, double u) const noexcept {
  const double v = x.velocity_mps;
  const double w = std::sin(2.0 * std::fabs(v) * t);  // Sec. 6.5.3
  const double a = m_.a_kg + var_.amp_a_kg * w;
  const double b = m_.b_kg_per_m + var_.amp_b_kg_per_m * w;
  const double N = m_.N_n + var_.offset_N_n;
  const double d = var_.disturbance_n * std::sin(2.0 * t + M_PI);
  if (x.depth_m < 0 && surface_.enabled()) {  // emerged hull (SurfaceParams)
    const double s = surface_.force_n(x.depth_m, v, m_.a_kg, m_.N_n);
    return (clip(u) + d - b * v * std::fabs(v) - N + s) / a;
  }
  return (clip(u) + d - b * v * std::fabs(v) - N) / a;  // Eq. 88 solved for z''
}

DepthState DepthPlant::step_rk4(double t, const DepthState& x, double u, double h) const noexcept {
  auto f = [&](double tt, const DepthState& s) {
    return DepthState{s.velocity_mps, acceleration(tt, s, u)};
  };
  auto add = [](const DepthState& s, const DepthState& k, double c) {
    return DepthState{s.depth_m + c * k.depth_m, s.velocity_mps + c * k.velocity_mps};
  };
  const DepthState k1 = f(t, x);
  const DepthState k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h));
  const DepthState k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h));
  const DepthState k4 = f(t + h, add(x, k3, h));
  DepthState next{
      x.depth_m + h / 6.0 * (k1.depth_m + 2.0 * k2.depth_m + 2.0 * k3.depth_m + k4.depth_m),
      x.velocity_mps +
          h / 6.0 *
              (k1.velocity_mps + 2.0 * k2.velocity_mps + 2.0 * k3.velocity_mps + k4.velocity_mps)};
  if (surface_.enabled() && next.depth_m < -surface_.hull_height_m) {
    next.depth_m = -surface_.hull_height_m;  // out of the water: outside the model
    next.velocity_mps = std::max(next.velocity_mps, 0.0);
  }
  return next;
}

double SurfaceParams::lost_buoyancy_n(double z, double N) const noexcept {
  if (!(z < 0) || !enabled()) return 0.0;
  const double f = std::min(1.0, -z / hull_height_m);  // emerged fraction of the hull
  return f * (weight_n + N);
}

double SurfaceParams::damping_kg_per_s(double m_eff, double N) const noexcept {
  if (!enabled()) return 0.0;
  return 2.0 * damping_ratio * std::sqrt(std::max(0.0, m_eff * (weight_n + N) / hull_height_m));
}

double SurfaceParams::force_n(double z, double v, double m_eff, double N) const noexcept {
  if (!(z < 0) || !enabled()) return 0.0;
  return lost_buoyancy_n(z, N) - damping_kg_per_s(m_eff, N) * v;
}

double SurfaceParams::float_depth_m(double N) const noexcept {
  if (!enabled() || N <= 0) return 0.0;
  return -hull_height_m * std::min(1.0, N / (weight_n + N));
}

std::string SurfaceParams::validate() const {
  if (!(std::isfinite(hull_height_m) && hull_height_m >= 0))
    return "surface.hull_height must be >= 0";
  if (hull_height_m > 0 && !(std::isfinite(weight_n) && weight_n > 0))
    return "surface.weight must be > 0";
  if (!(std::isfinite(damping_ratio) && damping_ratio >= 0)) return "surface.damping must be >= 0";
  return {};
}

double thruster_power_w(const EnergyModel& e, double u) noexcept {
  return e.coefficient_w_per_n_pow * std::pow(std::fabs(u), e.exponent);
}

}  // namespace uuv::core

// Depth Kalman filter of the depth sensor service, measurement = depth (from pressure). Two
// predictions, chosen per interval by whether the force the thrusters apply is known:
//
// Constant acceleration (no force known; the only one of a filter that is never given a force):
//   x = [z, v, a]^T  (depth [m], heave velocity [m/s], acceleration [m/s^2], z positive down)
//   x_{k+1} = F(dt) x_k + w,   F = [1 dt dt^2/2; 0 1 dt; 0 0 1]
//   Q(dt) = q [dt^5/20 dt^4/8 dt^3/6; dt^4/8 dt^3/3 dt^2/2; dt^3/6 dt^2/2 dt]
//           (exact discretisation of jerk white noise with PSD q [m^2/s^5]; Q(dt1 + dt2) =
//            F(dt2) Q(dt1) F(dt2)^T + Q(dt2), so predicting in pieces equals one prediction)
//
// Vehicle model (params.model.enabled and a force given by set_force()): the depth-plane model
//   a z'' + b z'|z'| + N = u + d   [Eq. 88]  with the vehicle file's a^, b^, N^ [Eqs. 89-92]
// and the applied heave force u (zero-order hold between set_force() calls):
//   x = [z, v, beta]^T,  z' = v,  v' = (u - b v|v| - N + s(z, v)) / a + beta  [Eq. 97],
//   beta' = w_beta, s = the vehicle file's water surface (core::SurfaceParams::force_n: the
//   emerged hull's lost buoyancy and wave damping, z < 0 only; none when not enabled)
//   beta = d / a + model error: the unmodelled acceleration, a random walk (PSD bias_psd
//   [m^2/s^5]); white acceleration noise of PSD accel_psd [m^2/s^3] on v' (thrust ripple,
//   the force's quantisation and latency). The mean is integrated with RK4 in sub-steps of
//   at most 5 ms, the covariance with the Jacobian F = I + A h + A^2 h^2/2 per sub-step,
//   A = [0 1 0; g_z g_v 1; 0 0 0] (g_v = -2 b|v|/a - c/a, g_z = ds/dz / a),
//   Q = bias_psd Q_ca(h) + accel_psd [h^3/3 h^2/2 0; h^2/2 h 0; 0 0 0].
//   accel_mps2() reports z'' = g(z, v, u) + beta, g = (u - b v|v| - N + s(z, v))/a.
// Switching keeps the estimate: at fixed u, beta = a_ca - g(z, v, u), a linear change of
// variables whose Jacobian T = [1 0 0; 0 1 0; -g_z -g_v 1] maps the
// covariance (P' = T P T^T; back with T^-1). The model is left for constant acceleration by
// clear_force() and when no set_force() came for force_timeout_s (the force is then unknown).
//
//   y = H x + r,  H = [1 0 0],  r ~ N(0, sigma_z^2)
// Covariance update in Joseph form (stays symmetric positive definite).
//
// Use: init() on the first good reading (z measured, v = a = 0 with the initial sigmas, constant
// acceleration), then predict_to(t) + update(z) per reading, set_force(t, u) whenever the
// applied force changes or is confirmed (optional), and predict_to(t_tick) to publish between
// readings. Time is in seconds on any monotonic time base (the caller's). Nothing allocates.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <string>

#include "uuv/core/plant.hpp"

namespace uuv::vehicle {

/// The vehicle model of the prediction [Eq. 88] (used only while a force is known).
struct DepthFilterModel {
  bool enabled = false;
  double a_kg = 0;               ///< a^ = m - Z_wdot [kg] (> 0)
  double b_kg_per_m = 0;         ///< b^ [kg/m] (>= 0)
  double N_n = 0;                ///< N^ = B - W [N]
  double accel_psd = 1e-3;       ///< white acceleration PSD [m^2/s^3]
  double bias_psd = 1e-2;        ///< random-walk PSD of beta = d/a [m^2/s^5]
  double force_timeout_s = 0.5;  ///< a force not renewed for this long is unknown [s]
  core::SurfaceParams surface;   ///< the water surface (hull_height 0: none)
};

struct DepthFilterParams {
  double measurement_sigma_m = 0.003;    ///< sigma_z of one depth reading [m]
  double jerk_psd = 0.02;                ///< q [m^2/s^5]: larger follows faster, noisier
  double init_velocity_sigma_mps = 0.5;  ///< initial sigma of v (v0 = 0) [m/s]
  double init_accel_sigma_mps2 = 0.5;    ///< initial sigma of a (a0 = 0) [m/s^2]
  DepthFilterModel model;                ///< disabled: constant acceleration only

  std::string validate() const;
};

class DepthFilter {
 public:
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;

  explicit DepthFilter(const DepthFilterParams& p = {}) : p_(p) {}

  /// (Re)starts the filter at time t_s with a measured depth.
  void init(double t_s, double depth_m);
  bool initialised() const { return init_; }

  /// Propagates the state to t_s (no-op if t_s <= time()); requires initialised().
  void predict_to(double t_s);
  /// The heave force applied from t_s on [N] (positive down). Predicts to t_s with the
  /// previous force first (t_s < time(): from time() on). Ignored when the model is disabled,
  /// before init() or for a non-finite force (then: clear_force). Enters the model prediction.
  void set_force(double t_s, double force_n);
  /// The force is unknown from t_s on: constant-acceleration prediction (no-op if already).
  void clear_force(double t_s);
  /// True while the prediction uses the vehicle model (a force is known).
  bool model_active() const { return model_; }
  /// Switches into / out of the model prediction since construction.
  std::uint64_t model_entries() const { return entries_; }
  std::uint64_t model_exits() const { return exits_; }
  /// Measurement update with a depth reading taken at the current filter time.
  /// Returns the innovation (measured - predicted depth) [m].
  double update(double depth_m);

  double time() const { return t_; }
  double depth_m() const { return x_(0); }
  double velocity_mps() const { return x_(1); }
  /// z'': the state's a (constant acceleration) or the model's (u - b v|v| - N)/a + beta.
  double accel_mps2() const { return model_ ? model_accel(x_(0), x_(1)) + x_(2) : x_(2); }
  /// The model's beta [m/s^2] (unmodelled acceleration); NaN under constant acceleration.
  double bias_mps2() const { return model_ ? x_(2) : NAN; }
  /// [z, v, a] (constant acceleration) or [z, v, beta] (model), and its covariance.
  const Vec3& state() const { return x_; }
  const Mat3& covariance() const { return P_; }
  const DepthFilterParams& params() const { return p_; }

  static Mat3 transition(double dt);
  static Mat3 process_noise(double q, double dt);

 private:
  double model_accel(double z, double v) const {  // g = (u - b v|v| - N + s) / a  [Eq. 97, d = 0]
    const DepthFilterModel& m = p_.model;
    return (u_ - m.b_kg_per_m * v * std::fabs(v) - m.N_n + m.surface.force_n(z, v, m.a_kg, m.N_n)) /
           m.a_kg;
  }
  /// dg/dz, dg/dv at (z, v).
  void model_jacobian(double z, double v, double& gz, double& gv) const;
  void predict_model(double dt);
  /// beta <-> a at the current u (to_model: a -> beta).
  void change_variables(bool to_model);

  DepthFilterParams p_;
  Vec3 x_ = Vec3::Zero();
  Mat3 P_ = Mat3::Identity();
  double t_ = 0, u_ = 0, force_t_ = 0;
  bool init_ = false, model_ = false;
  std::uint64_t entries_ = 0, exits_ = 0;
};

}  // namespace uuv::vehicle

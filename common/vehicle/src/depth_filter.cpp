#include "uuv/vehicle/depth_filter.hpp"

#include <algorithm>
#include <cmath>

namespace uuv::vehicle {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0; }
}  // namespace

std::string DepthFilterParams::validate() const {
  if (!positive(measurement_sigma_m)) return "measurement sigma must be > 0";
  if (!positive(jerk_psd)) return "jerk PSD must be > 0";
  if (!positive(init_velocity_sigma_mps)) return "initial velocity sigma must be > 0";
  if (!positive(init_accel_sigma_mps2)) return "initial acceleration sigma must be > 0";
  if (model.enabled) {
    if (!positive(model.a_kg)) return "model a must be > 0";
    if (!(std::isfinite(model.b_kg_per_m) && model.b_kg_per_m >= 0)) return "model b must be >= 0";
    if (!std::isfinite(model.N_n)) return "model N must be finite";
    if (!positive(model.accel_psd)) return "model acceleration PSD must be > 0";
    if (!positive(model.bias_psd)) return "model bias PSD must be > 0";
    if (!positive(model.force_timeout_s)) return "force timeout must be > 0";
    if (const std::string e = model.surface.validate(); !e.empty()) return "model surface: " + e;
  }
  return {};
}

DepthFilter::Mat3 DepthFilter::transition(double dt) {
  Mat3 F;
  F << 1.0, dt, 0.5 * dt * dt,  //
      0.0, 1.0, dt,             //
      0.0, 0.0, 1.0;
  return F;
}

DepthFilter::Mat3 DepthFilter::process_noise(double q, double dt) {
  const double dt2 = dt * dt, dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
  Mat3 Q;
  Q << dt5 / 20.0, dt4 / 8.0, dt3 / 6.0,  //
      dt4 / 8.0, dt3 / 3.0, dt2 / 2.0,    //
      dt3 / 6.0, dt2 / 2.0, dt;
  return q * Q;
}

void DepthFilter::init(double t_s, double depth_m) {
  t_ = t_s;
  x_ << depth_m, 0.0, 0.0;
  P_.setZero();
  P_(0, 0) = p_.measurement_sigma_m * p_.measurement_sigma_m;
  P_(1, 1) = p_.init_velocity_sigma_mps * p_.init_velocity_sigma_mps;
  P_(2, 2) = p_.init_accel_sigma_mps2 * p_.init_accel_sigma_mps2;
  init_ = true;
  model_ = false;  // a restart knows no force yet
}

void DepthFilter::predict_to(double t_s) {
  if (!(t_s - t_ > 0)) return;
  if (model_ && t_s - force_t_ > p_.model.force_timeout_s) {
    // The force expired at force_t_ + timeout: the model up to then, constant acceleration after.
    const double t_exp = force_t_ + p_.model.force_timeout_s;
    if (t_exp > t_) {
      predict_model(t_exp - t_);
      t_ = t_exp;
    }
    change_variables(false);
    model_ = false;
    ++exits_;
  }
  const double dt = t_s - t_;
  if (!(dt > 0)) return;
  if (model_) {
    predict_model(dt);
  } else {
    const Mat3 F = transition(dt);
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + process_noise(p_.jerk_psd, dt);
  }
  t_ = t_s;
}

void DepthFilter::model_jacobian(double z, double v, double& gz, double& gv) const {
  const DepthFilterModel& m = p_.model;
  gz = 0.0;
  gv = -2.0 * m.b_kg_per_m * std::fabs(v) / m.a_kg;
  if (m.surface.enabled() && z < 0) {  // s = f(z) (W + N) - c v, f = min(1, -z / h)
    if (-z < m.surface.hull_height_m)
      gz = -(m.surface.weight_n + m.N_n) / (m.surface.hull_height_m * m.a_kg);
    gv -= m.surface.damping_kg_per_s(m.a_kg, m.N_n) / m.a_kg;
  }
}

void DepthFilter::predict_model(double dt) {
  const DepthFilterModel& m = p_.model;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.005 - 1e-9)));
  const double h = dt / n, beta = x_(2);
  Mat3 Qa = Mat3::Zero();
  Qa(0, 0) = h * h * h / 3.0;
  Qa(0, 1) = Qa(1, 0) = h * h / 2.0;
  Qa(1, 1) = h;
  const Mat3 Q = process_noise(m.bias_psd, h) + m.accel_psd * Qa;
  for (int i = 0; i < n; ++i) {
    const double z = x_(0), v = x_(1);
    // Jacobian of [v, g(z, v, u) + beta, 0] at the start of the sub-step.
    double gz = 0, gv = 0;
    model_jacobian(z, v, gz, gv);
    Mat3 A;
    A << 0.0, 1.0, 0.0,  //
        gz, gv, 1.0,     //
        0.0, 0.0, 0.0;
    const Mat3 F = Mat3::Identity() + A * h + 0.5 * h * h * (A * A);
    // RK4 of z' = v, v' = g(z, v, u) + beta [Eq. 97] (u and beta held over the sub-step).
    const double k1z = v, k1v = model_accel(z, v) + beta;
    const double k2z = v + 0.5 * h * k1v, k2v = model_accel(z + 0.5 * h * k1z, k2z) + beta;
    const double k3z = v + 0.5 * h * k2v, k3v = model_accel(z + 0.5 * h * k2z, k3z) + beta;
    const double k4z = v + h * k3v, k4v = model_accel(z + h * k3z, k4z) + beta;
    x_(0) = z + h / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
    x_(1) = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    P_ = F * P_ * F.transpose() + Q;
  }
}

void DepthFilter::change_variables(bool to_model) {
  double gz = 0, gv = 0;
  model_jacobian(x_(0), x_(1), gz, gv);
  Mat3 T = Mat3::Identity();
  if (to_model) {
    x_(2) -= model_accel(x_(0), x_(1));  // beta = a - g(z, v, u)
    T(2, 0) = -gz;
    T(2, 1) = -gv;
  } else {
    x_(2) += model_accel(x_(0), x_(1));  // a = g(z, v, u) + beta
    T(2, 0) = gz;
    T(2, 1) = gv;
  }
  P_ = T * P_ * T.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

void DepthFilter::set_force(double t_s, double force_n) {
  if (!p_.model.enabled || !init_) return;
  if (!std::isfinite(force_n)) {
    clear_force(t_s);
    return;
  }
  predict_to(t_s);  // with the previous force (or none)
  u_ = force_n;
  if (!model_) {
    change_variables(true);
    model_ = true;
    ++entries_;
  }
  force_t_ = std::max(t_s, t_);
}

void DepthFilter::clear_force(double t_s) {
  if (!model_) return;
  predict_to(t_s);
  if (!model_) return;  // expired on the way
  change_variables(false);
  model_ = false;
  ++exits_;
}

double DepthFilter::update(double depth_m) {
  const double r = p_.measurement_sigma_m * p_.measurement_sigma_m;
  const double innovation = depth_m - x_(0);
  const double s = P_(0, 0) + r;
  const Vec3 K = P_.col(0) / s;
  x_ += K * innovation;
  // Joseph form: P = (I - K H) P (I - K H)^T + K r K^T
  Mat3 IKH = Mat3::Identity();
  IKH.col(0) -= K;
  P_ = IKH * P_ * IKH.transpose() + K * r * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return innovation;
}

}  // namespace uuv::vehicle

// 6-DOF rigid-body model of Chapter 2 [Eqs. 1-5]. See six_dof.hpp for the conventions.
#include "uuv/core/six_dof.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace uuv::core {

RigidBodyParams RigidBodyParams::seamor() {
  RigidBodyParams p;
  // --- From the seed (Table 6.1, Sec. 6.1) ---
  p.mass_kg = 20.4;
  p.weight_n = p.mass_kg * 9.81;    // W = m g = 200.124 N
  p.buoyancy_n = p.weight_n + 6.0;  // N = B - W = 6 N (slightly positively buoyant)
  HydroCoefficients& h = p.hydro;
  h.Z_wdot = -68.576;   // [kg]
  h.Z_wabsw = -51.724;  // [kg/m]

  // --- Illustrative values for a ~0.8 m open-frame ROV (NOT from the seed) ---
  // CG 2 cm below the CB on the centre line: passive roll/pitch stability, and
  // x_g = y_g = 0 so that heave does not couple into roll/pitch [Sec. 2.3].
  p.cg_m = Eigen::Vector3d(0.0, 0.0, 0.02);
  // Principal axes = body axes (no products of inertia).
  p.inertia_kgm2 = (Eigen::Matrix3d() << 0.50, 0.0, 0.0,  //
                    0.0, 0.80, 0.0,                       //
                    0.0, 0.0, 0.80)
                       .finished();
  // Added mass [kg, kg m, kg m^2]. Z_qdot = M_wdot = 0 (heave/pitch decoupled);
  // Y_rdot = N_vdot keeps the mass matrix symmetric.
  h.X_udot = -10.0;
  h.Y_vdot = -30.0;
  h.Y_rdot = -0.5;
  h.N_vdot = -0.5;
  h.K_pdot = -0.3;
  h.M_qdot = -1.0;
  h.N_rdot = -0.8;
  h.Z_qdot = 0.0;
  h.M_wdot = 0.0;
  // Quadratic drag [kg/m, kg m^2]. M_w|w| = 0 so that heave produces no pitch moment.
  h.X_uabsu = -25.0;
  h.Y_vabsv = -60.0;
  h.Y_rabsr = 0.0;
  h.N_vabsv = 0.0;
  h.K_pabsp = -0.5;
  h.M_qabsq = -2.0;
  h.N_rabsr = -1.5;
  h.Z_qabsq = 0.0;
  h.M_wabsw = 0.0;
  // Added-mass Coriolis cross terms derived from the added masses above as in Prestero's
  // REMUS model (2001), i.e. the entries of Fossen's (1994) -C_A(nu) nu; no body lift
  // (Y_uv = Z_uw = 0).
  h.X_wq = h.Z_wdot;
  h.X_qq = h.Z_qdot;
  h.X_vr = -h.Y_vdot;
  h.X_rr = -h.Y_rdot;
  h.Y_ur = h.X_udot;
  h.Y_wp = -h.Z_wdot;
  h.Y_pq = -h.Z_qdot;
  h.Z_uq = -h.X_udot;
  h.Z_vp = h.Y_vdot;
  h.Z_rp = h.Y_rdot;
  h.M_uq = -h.Z_qdot;
  h.M_vp = -h.Y_rdot;
  h.M_rp = h.K_pdot - h.N_rdot;
  h.M_uw = -(h.Z_wdot - h.X_udot);  // Munk moment
  h.N_ur = h.Y_rdot;
  h.N_wp = h.Z_qdot;
  h.N_pq = -(h.K_pdot - h.M_qdot);
  h.N_uv = -(h.X_udot - h.Y_vdot);  // Munk moment
  return p;
}

Eigen::Matrix3d J1(const Eigen::Vector3d& rpy) noexcept {
  const double sf = std::sin(rpy(0)), cf = std::cos(rpy(0));
  const double st = std::sin(rpy(1)), ct = std::cos(rpy(1));
  const double sp = std::sin(rpy(2)), cp = std::cos(rpy(2));
  Eigen::Matrix3d j;                                              // Eq. 1
  j << cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * st * cf,  //
      sp * ct, cp * cf + sp * st * sf, -cp * sf + sp * st * cf,   //
      -st, ct * sf, ct * cf;
  return j;
}

Eigen::Matrix3d J2(const Eigen::Vector3d& rpy) noexcept {
  const double sf = std::sin(rpy(0)), cf = std::cos(rpy(0));
  const double ct = std::cos(rpy(1)), tt = std::tan(rpy(1));
  Eigen::Matrix3d j;           // Eq. 2
  j << 1.0, sf * tt, cf * tt,  //
      0.0, cf, -sf,            //
      0.0, sf / ct, cf / ct;
  return j;
}

namespace {

// Products of inertia I_ab of Eq. 3 from the inertia tensor (off-diagonals are -I_ab).
struct Inertia {
  double xx, yy, zz, xy, xz, yz;
};

Inertia inertia_of(const RigidBodyParams& p) noexcept {
  const Eigen::Matrix3d& I = p.inertia_kgm2;
  return {I(0, 0), I(1, 1), I(2, 2), -I(0, 1), -I(0, 2), -I(1, 2)};
}

SixDofModel::Matrix6 build_mass_matrix(const RigidBodyParams& p) noexcept {
  const double m = p.mass_kg;
  const double xg = p.cg_m(0), yg = p.cg_m(1), zg = p.cg_m(2);
  const Inertia I = inertia_of(p);
  const HydroCoefficients& h = p.hydro;

  // Rigid body: the u'..r' terms of Eq. 3, rows (X,Y,Z,K,M,N), columns (u',v',w',p',q',r'):
  //   X: m[u' + y_g(-r') + z_g q']              K: I_xx p' - r' I_xz - q' I_xy + m[y_g w' - z_g v']
  //   Y: m[v' + z_g(-p') + x_g r']              M: I_yy q' - p' I_xy - r' I_yz + m[z_g u' - x_g w']
  //   Z: m[w' + x_g(-q') + y_g p']              N: I_zz r' - q' I_yz - p' I_xz + m[x_g v' - y_g u']
  SixDofModel::Matrix6 M;
  M << m, 0.0, 0.0, 0.0, m * zg, -m * yg,        //
      0.0, m, 0.0, -m * zg, 0.0, m * xg,         //
      0.0, 0.0, m, m * yg, -m * xg, 0.0,         //
      0.0, -m * zg, m * yg, I.xx, -I.xy, -I.xz,  //
      m * zg, 0.0, -m * xg, -I.xy, I.yy, -I.yz,  //
      -m * yg, m * xg, 0.0, -I.xz, -I.yz, I.zz;

  // Added mass: the X_udot.. terms of Eq. 4 moved to the left-hand side.
  M(0, 0) -= h.X_udot;
  M(1, 1) -= h.Y_vdot;
  M(1, 5) -= h.Y_rdot;
  M(2, 2) -= h.Z_wdot;
  M(2, 4) -= h.Z_qdot;
  M(3, 3) -= h.K_pdot;
  M(4, 2) -= h.M_wdot;
  M(4, 4) -= h.M_qdot;
  M(5, 1) -= h.N_vdot;
  M(5, 5) -= h.N_rdot;
  return M;
}

}  // namespace

SixDofModel::SixDofModel(RigidBodyParams params)
    : params_(std::move(params)), mass_(build_mass_matrix(params_)), lu_(mass_) {
  const RigidBodyParams& p = params_;
  if (!(std::isfinite(p.mass_kg) && p.mass_kg > 0.0))
    throw std::invalid_argument("SixDofModel: mass must be > 0");
  if (!(std::isfinite(p.weight_n) && std::isfinite(p.buoyancy_n)))
    throw std::invalid_argument("SixDofModel: weight and buoyancy must be finite");
  if (!p.cg_m.allFinite()) throw std::invalid_argument("SixDofModel: cg must be finite");
  if (!mass_.allFinite())
    throw std::invalid_argument("SixDofModel: inertia and added mass must be finite");
  // Every velocity coefficient enters hydrodynamic_terms() with weight 1 at nu = 1, so any
  // non-finite coefficient makes the result non-finite.
  if (!hydrodynamic_terms(Vector6::Ones()).allFinite())
    throw std::invalid_argument("SixDofModel: hydrodynamic coefficients must be finite");
  if (!(lu_.rcond() > 1e-12))
    throw std::invalid_argument("SixDofModel: mass matrix (rigid body + added mass) is singular");
}

SixDofModel::SixDofModel(RigidBodyParams params, const SurfaceParams& surface)
    : SixDofModel(std::move(params)) {
  if (!(std::isfinite(surface.hull_height_m) && surface.hull_height_m >= 0))
    throw std::invalid_argument("SixDofModel: surface hull height must be >= 0");
  surface_ = surface;
  surface_damping_ = 2.0 * surface.damping_ratio *
                     std::sqrt(std::max(0.0, mass_(2, 2) * params_.buoyancy_n /
                                                 std::max(surface.hull_height_m, 1e-12)));
}

SixDofModel::Vector6 SixDofModel::rigid_body_terms(const Vector6& nu) const noexcept {
  const double m = params_.mass_kg;
  const double xg = params_.cg_m(0), yg = params_.cg_m(1), zg = params_.cg_m(2);
  const Inertia I = inertia_of(params_);
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);

  // The non-acceleration parts of the bracketed kinematic groups of Eq. 3.
  const double ax = -v * r + w * q;  // from (u' - vr + wq)
  const double ay = -w * p + u * r;  // from (v' - wp + ur)
  const double az = -u * q + v * p;  // from (w' - uq + vp)

  Vector6 c;  // Eq. 3, velocity terms of the left-hand side, term by term
  c(0) = m * (ax - xg * (q * q + r * r) + yg * (p * q) + zg * (p * r));
  c(1) = m * (ay - yg * (r * r + p * p) + zg * (q * r) + xg * (q * p));
  c(2) = m * (az - zg * (p * p + q * q) + xg * (r * p) + yg * (r * q));
  c(3) = (I.zz - I.yy) * q * r - (p * q) * I.xz + (r * r - q * q) * I.yz + (p * r) * I.xy +
         m * (yg * az - zg * ay);
  c(4) = (I.xx - I.zz) * r * p - (q * r) * I.xy + (p * p - r * r) * I.xz + (q * p) * I.yz +
         m * (zg * ax - xg * az);
  c(5) = (I.yy - I.xx) * p * q - (r * p) * I.yz + (q * q - p * p) * I.xy + (r * q) * I.xz +
         m * (xg * ay - yg * ax);
  return c;
}

SixDofModel::Vector6 SixDofModel::hydrodynamic_terms(const Vector6& nu) const noexcept {
  const HydroCoefficients& h = params_.hydro;
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);
  const double au = std::abs(u), av = std::abs(v), aw = std::abs(w);
  const double ap = std::abs(p), aq = std::abs(q), ar = std::abs(r);

  Vector6 f;  // Eq. 4 without the _HS, _prop and acceleration terms.
  f(0) = h.X_uabsu * u * au + h.X_wq * w * q + h.X_qq * q * q + h.X_vr * v * r + h.X_rr * r * r;
  f(1) = h.Y_vabsv * v * av + h.Y_rabsr * r * ar + h.Y_ur * u * r + h.Y_wp * w * p +
         h.Y_pq * p * q + h.Y_uv * u * v;
  // The seed's OCR prints "Z_{q|q| q}|q|"; read as Z_{q|q|} q|q| (Prestero 2001 / the
  // M_{q|q|} q|q| term of the same equation).
  f(2) = h.Z_wabsw * w * aw + h.Z_qabsq * q * aq + h.Z_uq * u * q + h.Z_vp * v * p +
         h.Z_rp * r * p + h.Z_uw * u * w;
  f(3) = h.K_pabsp * p * ap;
  f(4) = h.M_wabsw * w * aw + h.M_qabsq * q * aq + h.M_uq * u * q + h.M_vp * v * p +
         h.M_rp * r * p + h.M_uw * u * w;
  f(5) = h.N_vabsv * v * av + h.N_rabsr * r * ar + h.N_ur * u * r + h.N_wp * w * p +
         h.N_pq * p * q + h.N_uv * u * v;
  return f;
}

SixDofModel::Vector6 SixDofModel::restoring(const Vector6& eta) const noexcept {
  const double W = params_.weight_n;
  double B = params_.buoyancy_n;
  if (eta(2) < 0 && surface_.enabled()) {  // emerged hull (SurfaceParams)
    B -= std::min(1.0, -eta(2) / surface_.hull_height_m) * params_.buoyancy_n;
  }
  const double xg = params_.cg_m(0), yg = params_.cg_m(1), zg = params_.cg_m(2);
  const double sf = std::sin(eta(3)), cf = std::cos(eta(3));
  const double st = std::sin(eta(4)), ct = std::cos(eta(4));

  // Eq. 5. The forces are as printed in the seed. For the moments we use Fossen (1994),
  // -g(eta): the moment r_g x (J1^T [0 0 W]^T) of the weight (the buoyancy acts at the
  // origin, so it has no moment). The seed prints the y_g term of K_HS and both terms of
  // N_HS with the opposite sign, which is not the moment of the weight. The two versions
  // agree in every term that is nonzero when x_g = y_g = 0 (RigidBodyParams::seamor()).
  Vector6 g;
  g(0) = -(W - B) * st;
  g(1) = (W - B) * ct * sf;
  g(2) = (W - B) * ct * cf;
  g(3) = yg * W * ct * cf - zg * W * ct * sf;
  g(4) = -zg * W * st - xg * W * ct * cf;
  g(5) = xg * W * ct * sf + yg * W * st;
  return g;
}

SixDofDerivative SixDofModel::derivative(const SixDofState& s,
                                         const Wrench& tau_prop) const noexcept {
  SixDofDerivative d;
  const Eigen::Vector3d rpy = s.eta.tail<3>();
  d.eta_dot.head<3>() = J1(rpy) * s.nu.head<3>();  // Eq. 1
  d.eta_dot.tail<3>() = J2(rpy) * s.nu.tail<3>();  // Eq. 2
  // Eqs. 3-5: M nu' = sum(forces) - (Eq. 3 velocity terms).
  Vector6 rhs = restoring(s.eta) + hydrodynamic_terms(s.nu) + tau_prop - rigid_body_terms(s.nu);
  if (s.eta(2) < 0 && surface_.enabled()) rhs(2) -= surface_damping_ * s.nu(2);  // SurfaceParams
  d.nu_dot = lu_.solve(rhs);
  return d;
}

void SixDofModel::step_rk4(SixDofState& s, const Wrench& tau, double dt_s) const noexcept {
  const double h = dt_s, h2 = 0.5 * dt_s;
  const SixDofDerivative k1 = derivative(s, tau);
  SixDofState x;
  x.eta = s.eta + h2 * k1.eta_dot;
  x.nu = s.nu + h2 * k1.nu_dot;
  const SixDofDerivative k2 = derivative(x, tau);
  x.eta = s.eta + h2 * k2.eta_dot;
  x.nu = s.nu + h2 * k2.nu_dot;
  const SixDofDerivative k3 = derivative(x, tau);
  x.eta = s.eta + h * k3.eta_dot;
  x.nu = s.nu + h * k3.nu_dot;
  const SixDofDerivative k4 = derivative(x, tau);
  s.eta += (h / 6.0) * (k1.eta_dot + 2.0 * k2.eta_dot + 2.0 * k3.eta_dot + k4.eta_dot);
  s.nu += (h / 6.0) * (k1.nu_dot + 2.0 * k2.nu_dot + 2.0 * k3.nu_dot + k4.nu_dot);
}

}  // namespace uuv::core

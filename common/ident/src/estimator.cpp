#include "uuv/ident/estimator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "uuv/ident/synthetic.hpp"

namespace uuv::ident {
namespace {

constexpr int kTheta = 3;  // a, b, N
constexpr double kZ95 = 1.959963984540054;

std::string fmt(const char* f, double x) {
  char b[256];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// The record prepared for simulation: samples, and per sample interval the force pieces.
struct Prepared {
  std::vector<double> t, z, v;
  std::vector<double> piece_dt, piece_u;  // flat list of constant-force pieces
  std::vector<std::size_t> piece_begin;  // pieces of interval k: [piece_begin[k], piece_begin[k+1])
  std::vector<double> u_at;              // force at each sample (for the trace)
  struct Window {
    std::size_t first, last;  // sample indices, inclusive
  };
  std::vector<Window> windows;
  std::size_t dropped_windows = 0;
};

double force_at(const DiveRecord& r, double t, double delay, std::size_t& cursor) {
  // last force with force_t + delay <= t; the first one before it
  while (cursor + 1 < r.force_t_s.size() && r.force_t_s[cursor + 1] + delay <= t + 1e-12) ++cursor;
  return r.force_n[cursor];
}

Prepared prepare(const DiveRecord& r, const EstimatorOptions& o) {
  Prepared p;
  const double delay = o.input_delay_s;
  const double t_first_force = r.force_t_s.front() + delay;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (r.t_s[k] < t_first_force - 1e-12) continue;
    p.t.push_back(r.t_s[k]);
    p.z.push_back(r.depth_m[k]);
    p.v.push_back(r.velocity_mps.empty() ? NAN : r.velocity_mps[k]);
  }
  const std::size_t n = p.t.size();
  if (n < 2) return p;
  // Force pieces between consecutive samples (a force change inside an interval splits it).
  std::size_t cur = 0, scan = 0;
  p.piece_begin.reserve(n);
  p.u_at.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.u_at[k] = force_at(r, p.t[k], delay, cur);
    p.piece_begin.push_back(p.piece_dt.size());
    if (k + 1 == n) break;
    double t = p.t[k];
    std::size_t c = cur;
    double u = r.force_n[c];
    scan = c;
    while (scan + 1 < r.force_t_s.size() && r.force_t_s[scan + 1] + delay < p.t[k + 1] - 1e-12) {
      const double tc = r.force_t_s[scan + 1] + delay;
      if (tc > t) {
        p.piece_dt.push_back(tc - t);
        p.piece_u.push_back(u);
        t = tc;
      }
      ++scan;
      u = r.force_n[scan];
    }
    p.piece_dt.push_back(p.t[k + 1] - t);
    p.piece_u.push_back(u);
  }
  p.piece_begin.push_back(p.piece_dt.size());
  // Windows.
  std::size_t s = 0;
  while (s < n) {
    std::size_t e = s;
    while (e + 1 < n && p.t[e + 1] - p.t[e] <= o.max_gap_s && p.t[e + 1] - p.t[s] < o.window_s) ++e;
    if (p.t[e] - p.t[s] >= o.min_window_s && e - s + 1 >= 10) {
      p.windows.push_back({s, e});
    } else {
      ++p.dropped_windows;
    }
    s = e + 1;
  }
  return p;
}

struct Params {
  double a, b, N;
};

// Simulates window w from (z0, v0); writes z (and v) at its samples.
void simulate(const Prepared& p, const Prepared::Window& w, const Params& th, double z0, double v0,
              double* z_out, double* v_out) {
  double z = z0, v = v0;
  const double inv_a = 1.0 / th.a;
  auto acc = [&](double vv, double u) { return (u - th.N - th.b * vv * std::fabs(vv)) * inv_a; };
  z_out[0] = z;
  if (v_out) v_out[0] = v;
  for (std::size_t k = w.first; k < w.last; ++k) {
    for (std::size_t i = p.piece_begin[k]; i < p.piece_begin[k + 1]; ++i) {
      const double u = p.piece_u[i];
      const int sub = std::max(1, static_cast<int>(std::ceil(p.piece_dt[i] / 0.02)));
      const double h = p.piece_dt[i] / sub;
      for (int s = 0; s < sub; ++s) {
        // RK4 of z' = v, v' = (u - N - b v|v|)/a with u held (Eq. 88, d = 0)
        const double k1v = acc(v, u), k1z = v;
        const double v2 = v + 0.5 * h * k1v;
        const double k2v = acc(v2, u), k2z = v2;
        const double v3 = v + 0.5 * h * k2v;
        const double k3v = acc(v3, u), k3z = v3;
        const double v4 = v + h * k3v;
        const double k4v = acc(v4, u), k4z = v4;
        z += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
        v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
    }
    z_out[k + 1 - w.first] = z;
    if (v_out) v_out[k + 1 - w.first] = v;
  }
}

// Everything one evaluation of the model gives.
struct Eval {
  Eigen::VectorXd r;     // z_sim - z_meas per sample (window order)
  Eigen::MatrixXd J;     // n x 5: d z_sim / d(a, b, N, z0_w, v0_w) (the window's own states)
  std::vector<int> win;  // window of each row
  double cost = 0;
};

Eval evaluate(const Prepared& p, const Eigen::VectorXd& x, bool jac) {
  Eval e;
  std::size_t n = 0;
  for (const auto& w : p.windows) n += w.last - w.first + 1;
  e.r.resize(static_cast<Eigen::Index>(n));
  if (jac) e.J.resize(static_cast<Eigen::Index>(n), 5);
  e.win.resize(n);
  std::vector<double> zb, zp;
  std::size_t row = 0;
  const Params th{x(0), x(1), x(2)};
  for (std::size_t j = 0; j < p.windows.size(); ++j) {
    const auto& w = p.windows[j];
    const std::size_t m = w.last - w.first + 1;
    zb.resize(m);
    zp.resize(m);
    const double z0 = x(static_cast<Eigen::Index>(kTheta + 2 * j));
    const double v0 = x(static_cast<Eigen::Index>(kTheta + 2 * j + 1));
    simulate(p, w, th, z0, v0, zb.data(), nullptr);
    for (std::size_t i = 0; i < m; ++i) {
      e.r(static_cast<Eigen::Index>(row + i)) = zb[i] - p.z[w.first + i];
      e.win[row + i] = static_cast<int>(j);
    }
    if (jac) {
      const double base[5] = {th.a, th.b, th.N, z0, v0};
      const double scale[5] = {std::max(std::fabs(th.a), 1.0), std::max(std::fabs(th.b), 1.0),
                               std::max(std::fabs(th.N), 1.0), 1.0, 1.0};
      for (int c = 0; c < 5; ++c) {
        const double h = 1e-6 * scale[c];
        double q[5] = {base[0], base[1], base[2], base[3], base[4]};
        q[c] += h;
        simulate(p, w, Params{q[0], q[1], q[2]}, q[3], q[4], zp.data(), nullptr);
        for (std::size_t i = 0; i < m; ++i)
          e.J(static_cast<Eigen::Index>(row + i), c) = (zp[i] - zb[i]) / h;
      }
    }
    row += m;
  }
  e.cost = e.r.squaredNorm();
  return e;
}

// Normal matrix and gradient of the full problem (theta + 2 states per window).
void normal(const Eval& e, std::size_t W, Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  const Eigen::Index P = static_cast<Eigen::Index>(kTheta + 2 * W);
  H.setZero(P, P);
  g.setZero(P);
  for (Eigen::Index k = 0; k < e.r.size(); ++k) {
    const Eigen::Index o = kTheta + 2 * e.win[static_cast<std::size_t>(k)];
    const Eigen::Index idx[5] = {0, 1, 2, o, o + 1};
    for (int i = 0; i < 5; ++i) {
      const double ji = e.J(k, i);
      g(idx[i]) += ji * e.r(k);
      for (int c = 0; c < 5; ++c) H(idx[i], idx[c]) += ji * e.J(k, c);
    }
  }
}

// Information of (a, b, N) with the window states profiled out (Schur complement).
Eigen::Matrix3d theta_information(const Eigen::MatrixXd& H) {
  const Eigen::Index P = H.rows();
  Eigen::Matrix3d F = H.topLeftCorner(3, 3);
  for (Eigen::Index o = kTheta; o + 1 < P; o += 2) {
    Eigen::Matrix2d Hnn = H.block(o, o, 2, 2);
    const Eigen::Matrix<double, 3, 2> Htn = H.block(0, o, 3, 2);
    if (std::fabs(Hnn.determinant()) < 1e-300) continue;
    F -= Htn * Hnn.inverse() * Htn.transpose();
  }
  return F;
}

void conditioning(const Eigen::Matrix3d& F, const Eigen::Vector3d& theta, Excitation& ex) {
  const Eigen::Vector3d s(std::max(std::fabs(theta(0)), 1e-9), std::max(std::fabs(theta(1)), 1e-9),
                          std::max(std::fabs(theta(2)), 1.0));
  const Eigen::Matrix3d Fs = s.asDiagonal() * F * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Fs);
  const double lmin = es.eigenvalues()(0), lmax = es.eigenvalues()(2);
  ex.condition_number = lmin > 0 ? lmax / lmin : INFINITY;
  Eigen::Index i = 0;
  es.eigenvectors().col(0).cwiseAbs().maxCoeff(&i);
  static const char* names[3] = {"a", "b", "N"};
  ex.weakest = names[i];
}

const char* what_is_missing(const std::string& weakest) {
  if (weakest == "a") return "accelerations (hard starts and stops: time-optimal legs)";
  if (weakest == "b") return "steady motion at several speeds (descents/ascents: timed legs)";
  return "holds and slow motion (the hover thrust)";
}

}  // namespace

std::string check_record(const DiveRecord& r) {
  if (r.t_s.size() != r.depth_m.size()) return "depth samples: t and depth differ in size";
  if (!r.velocity_mps.empty() && r.velocity_mps.size() != r.t_s.size())
    return "depth samples: velocity differs in size";
  if (r.force_t_s.size() != r.force_n.size()) return "force samples: t and force differ in size";
  if (r.t_s.empty()) return "no depth samples";
  if (r.force_t_s.empty()) return "no force samples (thruster status or thrust command)";
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (!std::isfinite(r.t_s[k]) || !std::isfinite(r.depth_m[k]))
      return "depth sample " + std::to_string(k) + " is not finite";
    if (k > 0 && !(r.t_s[k] > r.t_s[k - 1]))
      return "depth sample " + std::to_string(k) + ": time does not increase";
  }
  for (std::size_t k = 0; k < r.force_t_s.size(); ++k) {
    if (!std::isfinite(r.force_t_s[k]) || !std::isfinite(r.force_n[k]))
      return "force sample " + std::to_string(k) + " is not finite";
    if (k > 0 && r.force_t_s[k] < r.force_t_s[k - 1])
      return "force sample " + std::to_string(k) + ": time goes back";
  }
  return {};
}

namespace {
Estimate estimate_once(const DiveRecord& record, const core::DepthModel& guess,
                       const EstimatorOptions& o);
}

Estimate estimate(const DiveRecord& record, const core::DepthModel& guess,
                  const EstimatorOptions& o) {
  Estimate e = estimate_once(record, guess, o);
  if (!e.ok || !o.path) return e;
  // One noise-free parametric-bootstrap step through the measurement path.
  const auto& tr = e.trace;
  const double t0 = tr.t_s.front();
  const double duration = tr.t_s.back() - t0;
  const double rate = static_cast<double>(tr.t_s.size() - 1) / std::max(duration, 1e-9);
  std::vector<double> ft(record.force_t_s), fu(record.force_n);
  auto force = [&](double t) {
    const double ta = t + t0 - o.input_delay_s;
    auto it = std::upper_bound(ft.begin(), ft.end(), ta);
    if (it == ft.begin()) return fu.front();
    return fu[static_cast<std::size_t>(it - ft.begin() - 1)];
  };
  DiveOptions dopt;
  dopt.rate_hz = rate;
  dopt.substeps = 10;
  dopt.start_depth_m = tr.depth_sim_m.front();
  dopt.start_velocity_mps = tr.velocity_sim_mps.front();
  SensorModel clean;
  clean.noise_sigma_m = 0;
  clean.quantisation_m = 0;
  clean.rate_hz = o.path->rate_hz;
  clean.latency_s = o.path->latency_s;
  dopt.sensor = clean;
  dopt.filter = o.path->filter;
  const Truth truth{e.model, {}, core::ThrustLimits{-1e12, 1e12}};
  const Dive d = fly_profile(truth, force, duration, dopt);
  EstimatorOptions ob = o;
  ob.path.reset();
  const Estimate b = estimate_once(to_record(d), e.model, ob);
  if (!b.ok) {
    e.warnings.push_back("the measurement-path bias could not be estimated (" + b.reason +
                         "); not corrected");
    return e;
  }
  e.path_bias =
      core::DepthModel{b.model.a_kg - e.model.a_kg, b.model.b_kg_per_m - e.model.b_kg_per_m,
                       b.model.N_n - e.model.N_n};
  auto shift = [](Interval& i, double bias, double center) {
    const double h = std::hypot(i.half(), 0.5 * bias);
    i = {center - bias - h, center - bias + h};
  };
  shift(e.a_ci, e.path_bias.a_kg, e.model.a_kg);
  shift(e.b_ci, e.path_bias.b_kg_per_m, e.model.b_kg_per_m);
  shift(e.N_ci, e.path_bias.N_n, e.model.N_n);
  e.model.a_kg -= e.path_bias.a_kg;
  e.model.b_kg_per_m -= e.path_bias.b_kg_per_m;
  e.model.N_n -= e.path_bias.N_n;
  return e;
}

namespace {
Estimate estimate_once(const DiveRecord& record, const core::DepthModel& guess,
                       const EstimatorOptions& o) {
  Estimate est;
  est.model = guess;
  if (auto e = check_record(record); !e.empty()) {
    est.reason = e;
    return est;
  }
  if (!(guess.a_kg > 0 && guess.b_kg_per_m > 0 && std::isfinite(guess.N_n))) {
    est.reason = "the guess needs a > 0, b > 0 and a finite N";
    return est;
  }
  const Prepared p = prepare(record, o);
  std::size_t n = 0;
  for (const auto& w : p.windows) n += w.last - w.first + 1;
  est.samples = n;
  est.windows = p.windows.size();
  if (p.dropped_windows > 0)
    est.warnings.push_back(std::to_string(p.dropped_windows) +
                           " stretches shorter than the minimum window (gaps) were not used");
  const double duration = p.t.empty() ? 0.0 : p.t.back() - p.t.front();
  if (n < o.min_samples || duration < o.min_duration_s || p.windows.empty()) {
    est.reason = "too little data: " + std::to_string(n) + " usable depth samples over " +
                 fmt("%.1f s", duration) + " with force (need " + std::to_string(o.min_samples) +
                 fmt(" samples and %.0f s)", o.min_duration_s);
    return est;
  }

  // Start: the guess, each window from its measured depth and a local slope.
  const std::size_t W = p.windows.size();
  Eigen::VectorXd x(static_cast<Eigen::Index>(kTheta + 2 * W));
  x(0) = guess.a_kg;
  x(1) = guess.b_kg_per_m;
  x(2) = guess.N_n;
  for (std::size_t j = 0; j < W; ++j) {
    const auto& w = p.windows[j];
    std::size_t e = w.first;
    while (e < w.last && p.t[e] - p.t[w.first] < 0.3) ++e;
    double v0 = std::isfinite(p.v[w.first]) ? p.v[w.first]
                                            : (p.z[e] - p.z[w.first]) / (p.t[e] - p.t[w.first]);
    x(static_cast<Eigen::Index>(kTheta + 2 * j)) = p.z[w.first];
    x(static_cast<Eigen::Index>(kTheta + 2 * j + 1)) = v0;
  }

  // Excitation seen by the record (before fitting anything).
  Excitation& ex = est.excitation;
  {
    double vmax = 0, amax = 0;
    std::size_t fast = 0;
    std::vector<double> zsim, vsim;
    const Params th{x(0), x(1), x(2)};
    for (std::size_t j = 0; j < W; ++j) {
      const auto& w = p.windows[j];
      const std::size_t m = w.last - w.first + 1;
      zsim.resize(m);
      vsim.resize(m);
      simulate(p, w, th, x(static_cast<Eigen::Index>(kTheta + 2 * j)),
               x(static_cast<Eigen::Index>(kTheta + 2 * j + 1)), zsim.data(), vsim.data());
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t k = w.first + i;
        const double v = std::isfinite(p.v[k]) ? p.v[k] : vsim[i];
        vmax = std::max(vmax, std::fabs(v));
        if (std::fabs(v) >= o.min_speed_mps) ++fast;
        const double acc = (p.u_at[k] - th.N - th.b * vsim[i] * std::fabs(vsim[i])) / th.a;
        amax = std::max(amax, std::fabs(acc));
      }
    }
    ex.max_speed_mps = vmax;
    ex.speed_fraction = static_cast<double>(fast) / static_cast<double>(n);
    ex.max_accel_mps2 = amax;
    double mean = 0;
    for (double u : p.u_at) mean += u;
    mean /= static_cast<double>(p.u_at.size());
    double var = 0;
    for (double u : p.u_at) var += (u - mean) * (u - mean);
    ex.force_std_n = std::sqrt(var / static_cast<double>(p.u_at.size()));
  }
  std::vector<std::string> missing;
  if (ex.max_speed_mps < o.min_speed_mps || ex.speed_fraction < o.min_speed_fraction)
    missing.push_back(
        fmt("no velocity above %.2f m/s", o.min_speed_mps) +
        fmt(" (max |z'| %.3f m/s", ex.max_speed_mps) +
        fmt(", %.1f %% of the samples above): b not identifiable", 100.0 * ex.speed_fraction));
  if (ex.max_accel_mps2 < o.min_accel_mps2 || ex.force_std_n < 0.5)
    missing.push_back(fmt("no acceleration above %.2f m/s^2", o.min_accel_mps2) +
                      fmt(" (force std %.2f N): a not identifiable", ex.force_std_n));

  Eval ev = evaluate(p, x, true);
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  normal(ev, W, H, g);
  conditioning(theta_information(H), x.head<3>(), ex);
  if (ex.condition_number > o.max_condition)
    missing.push_back(fmt("the (a, b, N) information is ill-conditioned (condition number %.3g",
                          ex.condition_number) +
                      fmt(" > %.3g); weakest: ", o.max_condition) + ex.weakest +
                      " — the record lacks " + what_is_missing(ex.weakest));
  if (!missing.empty()) {
    est.reason = "the record does not excite the model: ";
    for (std::size_t i = 0; i < missing.size(); ++i) est.reason += (i ? "; " : "") + missing[i];
    return est;
  }

  // Levenberg-Marquardt.
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < o.max_iterations; ++it) {
    Eigen::MatrixXd A = H;
    A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
    const Eigen::VectorXd dx = A.ldlt().solve(-g);
    Eigen::VectorXd xn = x + dx;
    if (!(xn(0) > 0 && xn(1) > 0) || !dx.allFinite()) {
      lambda *= 10;
      if (lambda > 1e12) break;
      continue;
    }
    Eval en = evaluate(p, xn, true);
    if (en.cost < ev.cost) {
      const double rel =
          (dx.head<3>().array() / x.head<3>().array().abs().max(1.0)).abs().maxCoeff();
      const double dc = (ev.cost - en.cost) / std::max(ev.cost, 1e-300);
      x = xn;
      ev = std::move(en);
      normal(ev, W, H, g);
      lambda = std::max(lambda / 4, 1e-9);
      if (rel < 1e-9 || dc < 1e-13) {
        converged = true;
        ++it;
        break;
      }
    } else {
      lambda *= 4;
      if (lambda > 1e12) {
        converged = true;  // no further decrease possible: at the minimum to precision
        break;
      }
    }
  }
  est.iterations = it;
  if (!converged) est.warnings.push_back("the fit stopped at the iteration limit");
  est.model = core::DepthModel{x(0), x(1), x(2)};
  est.fit_rmse_m = std::sqrt(ev.cost / static_cast<double>(n));

  // Covariance: sandwich H^-1 S H^-1 with a Newey-West S of the projected score.
  const Eigen::MatrixXd Hinv = H.ldlt().solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));
  const Eigen::MatrixXd A = Hinv.topRows(3);
  std::vector<Eigen::Vector3d> c(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Index o2 = kTheta + 2 * ev.win[k];
    const Eigen::Index kk = static_cast<Eigen::Index>(k);
    Eigen::Vector3d ck = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) ck += A.col(i) * ev.J(kk, i);
    ck += A.col(o2) * ev.J(kk, 3) + A.col(o2 + 1) * ev.J(kk, 4);
    c[k] = ck * ev.r(kk);
  }
  // Correlation length of the residual: first lag where its autocorrelation drops below 1/e.
  double r0 = ev.r.squaredNorm();
  std::size_t lag_e = 1;
  for (std::size_t l = 1; l < n / 2; ++l) {
    double s = 0;
    for (std::size_t k = 0; k + l < n; ++k)
      s += ev.r(static_cast<Eigen::Index>(k)) * ev.r(static_cast<Eigen::Index>(k + l));
    if (s / r0 < std::exp(-1.0)) {
      lag_e = l;
      break;
    }
    lag_e = l;
  }
  const double dt_mean = duration / static_cast<double>(std::max<std::size_t>(p.t.size() - 1, 1));
  est.residual_corr_s = static_cast<double>(lag_e) * dt_mean;
  const std::size_t L = std::min<std::size_t>(std::max<std::size_t>(10, 6 * lag_e), n / 4);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) S += c[k] * c[k].transpose();
  for (std::size_t l = 1; l <= L; ++l) {
    const double wgt = 1.0 - static_cast<double>(l) / static_cast<double>(L + 1);
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k + l < n; ++k) G += c[k] * c[k + l].transpose();
    S += wgt * (G + G.transpose());
  }
  // The cluster-robust alternative (one cluster per window: any correlation inside a window,
  // e.g. an unmodelled disturbance the controller fights) — the larger of the two is used.
  {
    Eigen::Matrix3d Sc = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Gj = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      Gj += c[k];
      if (k + 1 == n || ev.win[k + 1] != ev.win[k]) {
        Sc += Gj * Gj.transpose();
        Gj.setZero();
      }
    }
    const double Wd = static_cast<double>(W);
    if (W > 3) Sc *= Wd / (Wd - 3.0);  // small-sample correction for the 3 parameters
    for (int i = 0; i < 3; ++i)
      if (Sc(i, i) > S(i, i)) {
        S(i, i) = Sc(i, i);
      }
  }
  // S is already the covariance of theta (A H A^T structure folded into c).
  est.sigma_a = std::sqrt(std::max(S(0, 0), 0.0));
  est.sigma_b = std::sqrt(std::max(S(1, 1), 0.0));
  est.sigma_N = std::sqrt(std::max(S(2, 2), 0.0));
  auto half = [&](double sigma, double sys) { return std::hypot(kZ95 * sigma, sys); };
  const double ha = half(est.sigma_a, o.systematic_rel * x(0));
  const double hb = half(est.sigma_b, o.systematic_rel * x(1));
  const double hN = half(est.sigma_N, o.systematic_N_n + o.systematic_rel * std::fabs(x(2)));
  est.a_ci = {x(0) - ha, x(0) + ha};
  est.b_ci = {x(1) - hb, x(1) + hb};
  est.N_ci = {x(2) - hN, x(2) + hN};
  conditioning(theta_information(H), x.head<3>(), ex);

  // Per-window constant force the model misses: LS of the residual on (N, z0, v0).
  est.window_force_n.assign(W, 0.0);
  {
    std::size_t row = 0;
    for (std::size_t j = 0; j < W; ++j) {
      const auto& w = p.windows[j];
      const Eigen::Index m = static_cast<Eigen::Index>(w.last - w.first + 1);
      Eigen::MatrixXd Jw(m, 3);
      Jw.col(0) = ev.J.block(static_cast<Eigen::Index>(row), 2, m, 1);
      Jw.col(1) = ev.J.block(static_cast<Eigen::Index>(row), 3, m, 1);
      Jw.col(2) = ev.J.block(static_cast<Eigen::Index>(row), 4, m, 1);
      const Eigen::VectorXd rw = -ev.r.segment(static_cast<Eigen::Index>(row), m);
      const Eigen::Vector3d d = (Jw.transpose() * Jw).ldlt().solve(Jw.transpose() * rw);
      est.window_force_n[j] = -d(0);  // an N larger by dN = a disturbance of -dN
      row += static_cast<std::size_t>(m);
    }
  }

  // Trace for plots.
  {
    auto& tr = est.trace;
    std::vector<double> zs, vs;
    for (std::size_t j = 0; j < W; ++j) {
      const auto& w = p.windows[j];
      const std::size_t m = w.last - w.first + 1;
      zs.resize(m);
      vs.resize(m);
      simulate(p, w, Params{x(0), x(1), x(2)}, x(static_cast<Eigen::Index>(kTheta + 2 * j)),
               x(static_cast<Eigen::Index>(kTheta + 2 * j + 1)), zs.data(), vs.data());
      for (std::size_t i = 0; i < m; ++i) {
        const std::size_t k = w.first + i;
        tr.t_s.push_back(p.t[k]);
        tr.depth_meas_m.push_back(p.z[k]);
        tr.depth_sim_m.push_back(zs[i]);
        tr.velocity_sim_mps.push_back(vs[i]);
        tr.velocity_meas_mps.push_back(p.v[k]);
        tr.force_n.push_back(p.u_at[k]);
        tr.window.push_back(static_cast<int>(j));
      }
    }
  }

  // Missed force seen locally: a quadratic fitted to the residual over ~1 s pieces of each
  // window (80th percentile of |d| over the pieces); an extra force d adds d t^2 / (2a) to the
  // depth, so d = 2 a c2. A smoothed local fit of the residual for the bound D only (the estimate
  // never differentiates the depth); it sees zero-mean disturbances (waves, the seed's d = D sin
  // 2t) the per-window constant force averages out.
  {
    const auto& tr = est.trace;
    std::vector<double> dl;
    std::size_t k = 0;
    const std::size_t m = tr.t_s.size();
    while (k < m) {
      std::size_t e2 = k;
      while (e2 + 1 < m && tr.window[e2 + 1] == tr.window[k] && tr.t_s[e2 + 1] - tr.t_s[k] <= 1.0)
        ++e2;
      if (e2 - k + 1 >= 20 && tr.t_s[e2] - tr.t_s[k] >= 0.8) {
        Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
        Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
        const double tm = 0.5 * (tr.t_s[k] + tr.t_s[e2]);
        for (std::size_t i = k; i <= e2; ++i) {
          const double t = tr.t_s[i] - tm;
          const Eigen::Vector3d row(1.0, t, t * t);
          AtA += row * row.transpose();
          Atb += row * (tr.depth_meas_m[i] - tr.depth_sim_m[i]);
        }
        const Eigen::Vector3d cf = AtA.ldlt().solve(Atb);
        dl.push_back(std::fabs(2.0 * x(0) * cf(2)));
      }
      k = e2 + 1;
    }
    // 80th percentile: robust to the few pieces where the depth filter lags a thrust switch
    if (!dl.empty()) {
      const std::size_t q = static_cast<std::size_t>(0.8 * static_cast<double>(dl.size() - 1));
      std::nth_element(dl.begin(), dl.begin() + static_cast<std::ptrdiff_t>(q), dl.end());
      est.local_force_max_n = dl[q];
    }
  }

  // Refusals after the fit.
  if (!(x(0) > 0 && x(1) > 0)) {
    est.reason = "the fit gave a non-physical model (a or b <= 0)";
    return est;
  }
  if (ex.condition_number > o.max_condition) {
    est.reason = fmt("the (a, b, N) information at the estimate is ill-conditioned (condition "
                     "number %.3g); weakest: ",
                     ex.condition_number) +
                 ex.weakest + " — the record lacks " + what_is_missing(ex.weakest);
    return est;
  }
  if (est.a_ci.half() > o.max_rel_halfwidth * x(0) ||
      est.b_ci.half() > o.max_rel_halfwidth * x(1)) {
    est.reason =
        fmt("the 95 %% intervals are too wide to back the numbers: a +- %.3g kg", est.a_ci.half()) +
        fmt(", b +- %.3g kg/m", est.b_ci.half()) +
        fmt(" (limit %.0f %% of the value)", 100 * o.max_rel_halfwidth);
    return est;
  }
  est.ok = true;
  return est;
}
}  // namespace

}  // namespace uuv::ident

// The depth filter's vehicle-model prediction (a z'' + b z'|z'| + N = u + d, Eq. 88) and the
// applied-force rule of the depth sensor (vehicle::AppliedForce). Seeded randomized property
// tests against an independent solution of the model: the test's own RK4 at 1 kHz of the
// plant with random forces, random parameter errors within the seed's Table 6.3 bounds and a
// random disturbance, read through a Bar30-class sensor (2 mm noise, 1 mm steps, 80 Hz).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "uuv/vehicle/applied_force.hpp"
#include "uuv/vehicle/depth_filter.hpp"

namespace uuv::vehicle {
namespace {

constexpr double kA = 89.0, kB = 52.0, kN = 6.0;  // configs/vehicles/seamor.yaml (Table 6.2)

DepthFilterParams model_params() {
  DepthFilterParams p;
  p.measurement_sigma_m = 0.003;  // configs/vehicle/depth_sensor.yaml
  p.model.enabled = true;
  p.model.a_kg = kA;
  p.model.b_kg_per_m = kB;
  p.model.N_n = kN;
  return p;
}

/// The plant, independently of the filter: a z'' + b z'|z'| + N = u + d, RK4 step h.
struct Plant {
  double a = kA;
  double b = kB;
  double N = kN;
  double d = 0;
  double z = 5.0, v = 0.0;
  double acc(double vv, double u) const { return (u + d - b * vv * std::fabs(vv) - N) / a; }
  void step(double u, double h) {
    const double k1z = v, k1v = acc(v, u);
    const double k2z = v + h / 2 * k1v, k2v = acc(k2z, u);
    const double k3z = v + h / 2 * k2v, k3v = acc(k3z, u);
    const double k4z = v + h * k3v, k4v = acc(k4z, u);
    z += h / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
};

struct Errors {
  double z_rms = 0;
  double v_rms = 0;
  double z_max = 0;
  double v_max = 0;
  double beta_last = 0;
  int n = 0;
  void add(double ez, double ev) {
    z_rms += ez * ez;
    v_rms += ev * ev;
    ++n;
    z_max = std::max(z_max, std::fabs(ez));
    v_max = std::max(v_max, std::fabs(ev));
  }
  void finish() {
    z_rms = std::sqrt(z_rms / n);
    v_rms = std::sqrt(v_rms / n);
  }
};

struct DiveErrors {
  Errors model, ca;
};

/// 30 s at 1 kHz: a new random force every 0.1..0.8 s in [-45, 58] N (the seed's u1..u2,
/// Table 6.5), the model filter told each force (at the step it starts, and every 10 ms
/// as the commands renew it: force_timeout), the constant-
/// acceleration filter not; both read the same sensor. Errors at the 100 Hz ticks after 3 s.
DiveErrors dive(std::uint64_t seed, double noise_m, double quant_m, bool plant_errors) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Plant p;
  if (plant_errors) {  // within Table 6.3: |a - a^| <= 17.8, |b - b^| <= 10.4, |d| <= D = 5
    p.a = kA + 17.8 * (2 * uni(rng) - 1);
    p.b = kB + 10.4 * (2 * uni(rng) - 1);
    p.d = 5.0 * (2 * uni(rng) - 1);
  }
  DepthFilterParams mp = model_params(), cp = model_params();
  cp.model.enabled = false;
  DepthFilter fm(mp), fc(cp);
  const double h = 0.001;
  double u = kN, next_change = 0;
  DiveErrors r;
  for (int i = 0; i <= 30000; ++i) {
    const double t = i * h;
    if (t >= next_change) {
      u = -45.0 + 103.0 * uni(rng);
      next_change = t + 0.1 + 0.7 * uni(rng);
      fm.set_force(t, u);
    }
    if (i % 10 == 0) fm.set_force(t, u);  // renewed every control tick, like the commands
    if ((2 * i) % 25 <= 1) {              // 80 Hz readings (every 12.5 ms, arriving at once)
      double y = p.z + noise_m * normal(rng);
      if (quant_m > 0) y = quant_m * std::round(y / quant_m);
      for (DepthFilter* f : {&fm, &fc}) {
        if (!f->initialised()) {
          f->init(t, y);
        } else {
          f->predict_to(t);
          f->update(y);
        }
      }
      if (i == 0) fm.set_force(t, u);  // the force known from the first reading on
    }
    if (i % 10 == 0 && t > 3.0) {  // 100 Hz ticks
      fm.predict_to(t);
      fc.predict_to(t);
      r.model.add(fm.depth_m() - p.z, fm.velocity_mps() - p.v);
      r.ca.add(fc.depth_m() - p.z, fc.velocity_mps() - p.v);
    }
    p.step(u, h);
  }
  r.model.beta_last = fm.bias_mps2();
  r.model.finish();
  r.ca.finish();
  return r;
}

bool symmetric_pd(const DepthFilter::Mat3& P) {
  if (!P.isApprox(P.transpose(), 1e-9)) return false;
  return Eigen::SelfAdjointEigenSolver<DepthFilter::Mat3>(P).eigenvalues().minCoeff() > 0;
}

TEST(DepthModelFilter, NoiseFreeModelPredictionFollowsTheRk4Solution) {
  // Exact model, no noise, a tiny measurement sigma: the prediction is the model's solution,
  // so the estimate stays on the truth through every random force step.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const DiveErrors r = dive(seed, 0.0, 0.0, false);
    EXPECT_LT(r.model.z_max, 2e-4) << "seed " << seed;
    EXPECT_LT(r.model.v_max, 2e-3) << "seed " << seed;
  }
}

TEST(DepthModelFilter, SeededNoisyDivesWithPlantErrorsBeatConstantAcceleration) {
  // Bar30-class sensor; plant parameters and a disturbance off the model within Table 6.3.
  double worst_z = 0, worst_v = 0, worst_ratio = 0;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    const DiveErrors r = dive(seed, 0.002, 0.001, true);
    worst_z = std::max(worst_z, r.model.z_rms);
    worst_v = std::max(worst_v, r.model.v_rms);
    worst_ratio = std::max(worst_ratio, r.model.v_rms / r.ca.v_rms);
    EXPECT_LT(r.model.z_rms, 0.0015) << "seed " << seed;
    EXPECT_LT(r.model.v_rms, 0.015) << "seed " << seed;
    EXPECT_LT(r.model.v_max, 0.06) << "seed " << seed;
    EXPECT_LT(r.model.v_rms, 0.5 * r.ca.v_rms)
        << "seed " << seed << ": constant acceleration " << r.ca.v_rms;
  }
  std::printf(
      "model filter, 20 seeded dives: worst depth RMS %.2f mm, velocity RMS %.1f mm/s, "
      "velocity RMS / constant acceleration's %.2f\n",
      1e3 * worst_z, 1e3 * worst_v, worst_ratio);
}

TEST(DepthModelFilter, BiasConvergesToTheDisturbance) {
  // Exact a, b, N; a constant disturbance d: beta -> d / a (the unmodelled acceleration).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (double d : {-5.0, 2.0, 5.0}) {
    Plant p;
    p.d = d;
    DepthFilter f(model_params());
    f.init(0.0, p.z);
    f.set_force(0.0, kN);
    double beta_sum = 0;
    int n = 0;
    for (int i = 1; i <= 20000; ++i) {
      p.step(kN, 0.001);
      if (i % 10 == 0) f.set_force(i * 0.001, kN);
      if ((2 * i) % 25 <= 1) {  // 80 Hz
        f.predict_to(i * 0.001);
        f.update(p.z + 0.002 * normal(rng));
        if (i > 10000) {
          beta_sum += f.bias_mps2();
          ++n;
        }
      }
    }
    // Averaged over the last 10 s (one estimate wanders by ~0.015 m/s^2 = 1.3 N).
    EXPECT_NEAR(beta_sum / n, d / kA, 0.008) << "d " << d;
    EXPECT_TRUE(symmetric_pd(f.covariance()));
  }
}

TEST(DepthModelFilter, TheWaterSurfaceIsPartOfTheModel) {
  // Floating at the surface (configs/vehicles/seamor.yaml: hull 0.2 m, W 200.124 N, damping
  // ratio 0.5), then diving at u2 = 58 N. The test's own surface: emerged fraction
  // min(1, -z/h) of the buoyancy W + N lost, damping c = 2 zeta sqrt(a (W + N) / h), z < 0 only.
  const double h = 0.2, W = 200.124, zeta = 0.5;
  const double c = 2 * zeta * std::sqrt(kA * (W + kN) / h);
  const double z_float = -h * kN / (W + kN);
  auto acc = [&](double z, double v, double u) {
    double s = 0;
    if (z < 0) s = std::min(1.0, -z / h) * (W + kN) - c * v;
    return (u - kB * v * std::fabs(v) - kN + s) / kA;
  };
  DepthFilterParams with = model_params(), without = model_params();
  with.model.surface.hull_height_m = h;
  with.model.surface.weight_n = W;
  with.model.surface.damping_ratio = zeta;
  DepthFilter fs(with), fn(without);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 0.002);
  double z = z_float;
  double v = 0;
  double beta_s = NAN;
  double beta_n = NAN;
  double ev_s = 0;
  double ev_n = 0;
  int n = 0;
  for (int i = 0; i <= 6000; ++i) {
    const double t = i * 0.001, u = t < 2.0 ? 0.0 : 58.0;
    if (i % 10 == 0) {
      for (DepthFilter* f : {&fs, &fn}) f->set_force(t, u);
    }
    if ((2 * i) % 25 <= 1) {
      const double y = 0.001 * std::round((z + normal(rng)) / 0.001);
      for (DepthFilter* f : {&fs, &fn}) {
        if (!f->initialised()) {
          f->init(t, y);
          f->set_force(t, u);
        } else {
          f->predict_to(t);
          f->update(y);
        }
      }
    }
    if (i % 10 == 0 && t > 1.0) {
      fs.predict_to(t);
      fn.predict_to(t);
      if (i == 1900) {  // floating
        beta_s = fs.bias_mps2();
        beta_n = fn.bias_mps2();
      }
      if (t > 2.0 && t < 3.0) {
        ev_s += std::pow(fs.velocity_mps() - v, 2);
        ev_n += std::pow(fn.velocity_mps() - v, 2);
        ++n;
      }
    }
    const double dt = 0.001;  // RK4
    const double k1z = v;
    const double k1v = acc(z, v, u);
    const double k2z = v + dt / 2 * k1v;
    const double k2v = acc(z + dt / 2 * k1z, k2z, u);
    const double k3z = v + dt / 2 * k2v;
    const double k3v = acc(z + dt / 2 * k2z, k3z, u);
    const double k4z = v + dt * k3v;
    const double k4v = acc(z + dt * k3z, k4z, u);
    z += dt / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  EXPECT_GT(z, 0.5) << "the vehicle dived";
  // Floating: with the surface in the model nothing is left unexplained; without it the
  // filter needs beta = N/a to hold the float (one reading's noise moves the surface's
  // spring force by (W + N)/h x 2 mm = 2 N, so beta wanders by ~0.02 m/s^2).
  EXPECT_NEAR(beta_s, 0.0, 0.03);
  EXPECT_NEAR(beta_n, kN / kA, 0.03);
  const double rms_s = std::sqrt(ev_s / n), rms_n = std::sqrt(ev_n / n);
  EXPECT_LT(rms_s, 0.7 * rms_n) << "leaving the surface: velocity RMS " << rms_s << " vs " << rms_n
                                << " without the surface";
}

TEST(DepthModelFilter, WithoutAForceItIsTheConstantAccelerationFilter) {
  DepthFilterParams off = model_params();
  off.model.enabled = false;
  DepthFilter with_model(model_params()), without(off);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 0.002);
  for (DepthFilter* f : {&with_model, &without}) f->init(0.0, 1.0);
  for (int i = 1; i < 500; ++i) {
    const double t = i * 0.0125;
    const double y = 1.0 + 0.1 * t + normal(rng);
    for (DepthFilter* f : {&with_model, &without}) {
      f->predict_to(t);
      f->update(y);
    }
    ASSERT_EQ(with_model.state(), without.state()) << i;
    ASSERT_EQ(with_model.accel_mps2(), without.accel_mps2()) << i;
  }
  EXPECT_FALSE(with_model.model_active());
  EXPECT_EQ(with_model.model_entries(), 0u);
  // A disabled model ignores forces.
  without.set_force(10.0, 30.0);
  EXPECT_FALSE(without.model_active());
}

TEST(DepthModelFilter, UnknownForceFallsBackToConstantAccelerationContinuously) {
  DepthFilter f(model_params());
  f.init(0.0, 2.0);
  f.set_force(0.0, 40.0);
  ASSERT_TRUE(f.model_active());
  f.predict_to(0.3);
  const double a_model = f.accel_mps2(), v = f.velocity_mps();
  EXPECT_NEAR(a_model, (40.0 - kB * v * std::fabs(v) - kN) / kA + f.bias_mps2(), 1e-12);
  // No force for force_timeout (0.5 s): constant acceleration from 0.5 s on, same state there.
  f.predict_to(0.5);
  const double a_at_expiry = f.accel_mps2(), v_at_expiry = f.velocity_mps();
  f.predict_to(0.5 + 1e-9);
  EXPECT_FALSE(f.model_active());
  EXPECT_EQ(f.model_exits(), 1u);
  EXPECT_NEAR(f.accel_mps2(), a_at_expiry, 1e-6);
  EXPECT_NEAR(f.velocity_mps(), v_at_expiry, 1e-6);
  EXPECT_TRUE(std::isnan(f.bias_mps2()));
  EXPECT_TRUE(symmetric_pd(f.covariance()));
  // Back to the model, then cleared explicitly; a non-finite force clears too.
  f.set_force(1.0, 10.0);
  EXPECT_TRUE(f.model_active());
  EXPECT_EQ(f.model_entries(), 2u);
  f.clear_force(1.1);
  EXPECT_FALSE(f.model_active());
  f.set_force(1.2, 10.0);
  f.set_force(1.3, NAN);
  EXPECT_FALSE(f.model_active());
  EXPECT_EQ(f.model_exits(), 3u);
  // A restart (after a dropout) knows no force.
  f.set_force(1.4, 10.0);
  f.init(2.0, 3.0);
  EXPECT_FALSE(f.model_active());
}

TEST(DepthModelFilter, ModelParametersAreValidated) {
  EXPECT_EQ(model_params().validate(), "");
  DepthFilterParams p = model_params();
  p.model.a_kg = 0;
  EXPECT_NE(p.validate().find("model a"), std::string::npos);
  p = model_params();
  p.model.bias_psd = -1;
  EXPECT_NE(p.validate().find("bias PSD"), std::string::npos);
  p.model.enabled = false;
  EXPECT_EQ(p.validate(), "") << "a disabled model is not checked";
}

TEST(AppliedForce, StatusGatesTheCommand) {
  AppliedForce f;
  f.on_command(30.0);
  EXPECT_FALSE(f.at(0.0)) << "no status yet: unknown";
  f.on_status(1.0, false, true, false, 0.0);  // arming
  EXPECT_EQ(f.at(1.0), 0.0);
  f.on_status(3.0, true, false, false, 30.0);  // armed, active
  EXPECT_EQ(f.at(3.1), 30.0);
  f.on_command(-12.5);
  EXPECT_EQ(f.at(3.2), -12.5);
  f.on_command(95.0);
  f.on_status(3.25, true, false, true, 79.82);  // the allocation's limit
  EXPECT_EQ(f.at(3.3), 79.82);
  f.on_status(3.4, true, true, false, 0.0);  // watchdog: neutral
  EXPECT_EQ(f.at(3.5), 0.0);
  EXPECT_EQ(f.at(3.4 + 0.34), 0.0);
  EXPECT_FALSE(f.at(3.4 + 0.36)) << "no status for status_timeout: the driver may be gone";
  f.on_command(NAN);
  f.on_status(4.0, true, false, false, 0.0);
  EXPECT_EQ(f.at(4.0), 95.0) << "a non-finite command is ignored";
}

}  // namespace
}  // namespace uuv::vehicle

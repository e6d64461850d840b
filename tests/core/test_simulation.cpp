// Closed loop (planner + sliding-mode controller + plant) against the seed's Chapter 6.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "uuv/core/margins.hpp"
#include "uuv/core/simulation.hpp"

using namespace uuv::core;

namespace {

SimulationSummary run(Continuity c, Mode mode, double depth, double frac, double dt = 0.001,
                      std::vector<SimulationSample>* trace = nullptr) {
  VehicleParams v;
  v.trajectory.continuity = c;
  SimulationConfig cfg;
  cfg.mode = mode;
  cfg.target_m = depth;
  cfg.dt_s = dt;
  cfg.variation = PlantVariation::seed(v.model, frac, frac > 0 ? v.uncertainty.D_n : 0.0);
  SimulationSummary s;
  std::string why;
  EXPECT_TRUE(simulate(v, cfg, s, why, trace)) << why;
  return s;
}

void within(double ours, double seed, double rel, const char* what) {
  EXPECT_LE(std::fabs(ours - seed), rel * std::fabs(seed))
      << what << ": ours " << ours << " seed " << seed;
}

}  // namespace

// Simulation 3 (20 % uncertainty, Fig. 6.3), paper continuity, 1 ms: the five figures within 15 %.
TEST(SeedReproduction, Simulation3FiveFigures) {
  const auto s = run(Continuity::Paper, Mode::TimeOptimal, 8, 0.2);
  within(s.max_abs_err_acc, 0.444, 0.15, "acc");
  within(s.max_abs_err_vel, 0.0282, 0.15, "vel");
  within(s.max_abs_err_depth, 0.0137, 0.15, "depth");
  within(s.u_max, 73.06, 0.15, "u_max");
  within(s.u_min, -70.4, 0.15, "u_min");
}

// Simulations 1 (TOT) and 4 (EST): acc/vel errors within 15 %, depth error no larger.
TEST(SeedReproduction, Simulations1And4) {
  const auto s1 = run(Continuity::Paper, Mode::TimeOptimal, 8, 0.0);
  within(s1.max_abs_err_acc, 0.0264, 0.15, "sim1 acc");
  within(s1.max_abs_err_vel, 0.004, 0.15, "sim1 vel");
  EXPECT_LE(s1.max_abs_err_depth, 0.0025);
  const auto s4 = run(Continuity::Paper, Mode::EnergySaving, 8, 0.0);
  within(s4.max_abs_err_acc, 0.0244, 0.15, "sim4 acc");
  within(s4.max_abs_err_vel, 0.0035, 0.15, "sim4 vel");
  EXPECT_LE(s4.max_abs_err_depth, 0.0014);
  EXPECT_NEAR(s1.final_depth_m, 8.0, 0.001);
  EXPECT_NEAR(s4.final_depth_m, 8.0, 0.001);
}

// Beyond the seed: smooth continuity at the same 1 ms step removes the 4 mm/s step and with
// it >= 10x of the velocity and acceleration error of Simulation 1.
TEST(BeatTheSeed, SmoothContinuityIsTenTimesBetter) {
  const auto s = run(Continuity::Smooth, Mode::TimeOptimal, 8, 0.0);
  EXPECT_LE(s.max_abs_err_vel, 0.004 / 10);
  EXPECT_LE(s.max_abs_err_acc, 0.0264 / 10);
  const auto e = run(Continuity::Smooth, Mode::EnergySaving, 8, 0.0);
  EXPECT_LE(e.max_abs_err_vel, 0.0035 / 10);
  EXPECT_LE(e.max_abs_err_acc, 0.0244 / 10);
}

TEST(Energy, EnergySavingSpendsLessThanTimeOptimal) {
  const auto tot = run(Continuity::Smooth, Mode::TimeOptimal, 8, 0.0);
  const auto est = run(Continuity::Smooth, Mode::EnergySaving, 8, 0.0);
  EXPECT_LT(est.energy_j, 0.8 * tot.energy_j);
  EXPECT_GT(est.te_s, tot.te_s);
  // Energy check by hand for TOT: P = 0.5 |u|^1.5, u = 58 N until t2, -45 N to t_e.
  const double t2 = tot.milestones.t2_s, te = tot.te_s;
  const double expect = 0.5 * std::pow(58, 1.5) * t2 + 0.5 * std::pow(45, 1.5) * (te - t2);
  EXPECT_NEAR(tot.energy_j, expect, 0.01 * expect);
}

// Property: within the uncertainty bounds the boundary layer is reached and kept
// (|s| <= phi, Eq. 139), position error <= phi/lambda (Eq. 179), and the command stays inside
// the thrust range [u_l, u_h] of Ch. 5 computed with mu = 2 (Eq. 182).
TEST(ClosedLoopProperties, BoundsOfChapter5HoldUnderRandomUncertainty) {
  std::mt19937_64 rng(424242);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 12; ++k) {
    VehicleParams v;
    v.limits = ThrustLimits{-1000, 1000};
    v.trajectory.continuity = Continuity::Smooth;
    SimulationConfig cfg;
    cfg.target_m = 1 + 15 * U(rng);
    cfg.dt_s = 0.0005;
    cfg.variation = PlantVariation{17.8 * U(rng), 10.4 * U(rng), 0.0, 5.0 * U(rng)};
    std::vector<SimulationSample> trace;
    SimulationSummary s;
    std::string why;
    ASSERT_TRUE(simulate(v, cfg, s, why, &trace));
    DepthPlan p;
    ASSERT_EQ(DepthPlan::compute(v.model, v.time_optimal, v.trajectory, {}, cfg.target_m, p),
              PlanError::Ok);
    MarginResult m;
    ASSERT_TRUE(thrust_margins(v, v.time_optimal, p, 2.0, m, why)) << why;
    for (const auto& x : trace) {
      ASSERT_LE(std::fabs(x.control.s_mps), v.controller.phi_mps * 1.001) << "t=" << x.t_s;
      ASSERT_LE(std::fabs(x.depth_m - x.desired.depth_m),
                v.controller.phi_mps / v.controller.lambda_per_s);
      ASSERT_LE(x.control.thrust_n, m.u_high_n) << "t=" << x.t_s;
      ASSERT_GE(x.control.thrust_n, m.u_low_n) << "t=" << x.t_s;
    }
  }
}

TEST(Simulation, RejectsBadInput) {
  VehicleParams v;
  SimulationConfig cfg;
  cfg.dt_s = 0;
  SimulationSummary s;
  std::string why;
  EXPECT_FALSE(simulate(v, cfg, s, why));
  cfg.dt_s = 0.001;
  cfg.target_m = NAN;
  EXPECT_FALSE(simulate(v, cfg, s, why));
}

// Trajectory planner against the seed's tables and an independent numerical solution.
#include <gtest/gtest.h>

#include <cmath>

#include "numerical_plan.hpp"
#include "uuv/core/trajectory.hpp"

using namespace uuv::core;

namespace {

DepthPlan plan(double ze, ForcePair f, Continuity c, double z0 = 0, double v0 = 0) {
  TrajectoryOptions o;
  o.continuity = c;
  DepthPlan p;
  EXPECT_EQ(DepthPlan::compute(DepthModel{}, f, o, {0, z0, v0}, ze, p), PlanError::Ok);
  return p;
}
const ForcePair kTot{-45, 58}, kEst{0, 46};

}  // namespace

// GIVEN the seed's vehicle (Table 6.2) and forces (Table 6.5)
// WHEN the landmarks are computed THEN Table 6.6 is reproduced to its printed digits.
TEST(SeedTables, Table66TimeOptimal) {
  for (auto c : {Continuity::Paper, Continuity::Smooth}) {
    const auto m = plan(8, kTot, c).milestones();
    EXPECT_NEAR(m.vm_mps, 1.0, 0.05);
    EXPECT_NEAR(m.t1_s, 5.32, 0.005);
    EXPECT_NEAR(0.996 * m.vm_mps, 0.996, 0.0005);
    EXPECT_NEAR(m.z1_star_m, 4.13, 0.005);
    EXPECT_NEAR(m.dz3_star_m, 0.6, 0.05);
    EXPECT_NEAR(m.ze_star_m, 4.74, 0.005);
  }
}

TEST(SeedTables, Table67EnergySaving) {
  const auto m = plan(8, kEst, Continuity::Paper).milestones();
  EXPECT_NEAR(m.vm_mps, 0.877, 0.0005);
  EXPECT_NEAR(m.t1_s, 6.06, 0.005);
  EXPECT_NEAR(m.v1_mps, 0.874, 0.0005);
  EXPECT_NEAR(m.z1_star_m, 4.13, 0.005);
  EXPECT_NEAR(m.dz3_star_m, 1.74, 0.005);
  EXPECT_NEAR(m.ze_star_m, 5.88, 0.005);
}

TEST(SeedSimulations, PlanIEndTimes) {
  const auto tot = plan(8, kTot, Continuity::Paper).milestones();
  EXPECT_TRUE(tot.plan_one);
  EXPECT_NEAR(tot.te_s, 9.95, 0.005);
  EXPECT_NEAR(tot.t2_s, 8.58, 0.005);  // Sim 1: segment II ends at 8.58 s
  const auto est = plan(8, kEst, Continuity::Paper).milestones();
  EXPECT_NEAR(est.te_s, 14.54, 0.005);
  EXPECT_NEAR(est.t2_s, 8.48, 0.005);
  // Smooth continuity changes t_e by a few ms only.
  EXPECT_NEAR(plan(8, kTot, Continuity::Smooth).end_time(), 9.95, 0.005);
  EXPECT_NEAR(plan(8, kEst, Continuity::Smooth).end_time(), 14.54, 0.005);
}

// Plan II to 2 m (Sim 2). t_e = 3.8649 s; the seed prints 3.87 (one unit in the last digit,
// see README "Where the seed is loose").
TEST(SeedSimulations, PlanIITwoMetres) {
  for (auto c : {Continuity::Paper, Continuity::Smooth}) {
    const auto m = plan(2, kTot, c).milestones();
    EXPECT_FALSE(m.plan_one);
    EXPECT_NEAR(m.t1_s, 2.58, 0.005);
    EXPECT_NEAR(m.v1_mps, 0.91, 0.005);
    EXPECT_NEAR(m.te_s, 3.87, 0.0051);
    EXPECT_DOUBLE_EQ(m.t1_s, m.t2_s);
  }
}

// The closed-form Plan II equals Eqs. 77-84 written out literally.
TEST(PlanII, MatchesEquations77To84) {
  const double a = 89;
  const double b = 52;
  const double f2 = 52;
  const double f1 = -51;
  const double ze = 2;
  const double gamma = f2 / -f1;  // Eq. 77
  const double h =
      std::exp(2 * b / a * (ze + a / b * std::log(2)));         // Eq. 78 with c1=0, c2=-a/b ln2
  const double n = (gamma + 0.5 * h - 1) / (gamma + 1);         // Eq. 81
  const double x = n + std::sqrt(n * n - 1);                    // Eq. 83
  const double t1 = a / (2 * std::sqrt(b * f2)) * std::log(x);  // Eq. 84
  const double v1 = std::sqrt(f2 / b) * (x - 1) / (x + 1);      // Eq. 70
  const double t3 = a / std::sqrt(-b * f1) * std::atan(v1 / std::sqrt(-f1 / b)) + t1;  // Eq. 71
  const auto m = plan(ze, kTot, Continuity::Paper).milestones();
  EXPECT_NEAR(m.t1_s, t1, 1e-12);
  EXPECT_NEAR(m.v1_mps, v1, 1e-12);
  EXPECT_NEAR(m.te_s, t3, 1e-12);
}

// Paper continuity has exactly the seed's velocity step (1 - xi) v_m at t1; smooth has none.
TEST(Continuity, PaperStepAndSmooth) {
  const auto p = plan(8, kTot, Continuity::Paper);
  const double t1 = p.milestones().t1_s;
  const double step = p.evaluate(t1 + 1e-12).velocity_mps - p.evaluate(t1 - 1e-12).velocity_mps;
  EXPECT_NEAR(step, (1 - 0.996) * 1.0, 1e-9);
  const auto s = plan(8, kTot, Continuity::Smooth);
  const double t1s = s.milestones().t1_s;
  EXPECT_NEAR(s.evaluate(t1s + 1e-12).velocity_mps, s.evaluate(t1s - 1e-12).velocity_mps, 1e-9);
}

// Independent check: RK4 + bisection on the switching time (no shared code) gives the same
// switching time and end time as the smooth closed form.
TEST(NumericalReference, SmoothPlanMatchesRk4Bisection) {
  for (double ze : {0.3, 2.0, 8.0, 25.0}) {
    for (const ForcePair& f : {kTot, kEst}) {
      const auto m = plan(ze, f, Continuity::Smooth).milestones();
      const auto n = uuv::testing::numerical_descent(89, 52, 6, f.u1_n, f.u2_n, ze);
      EXPECT_NEAR(m.t2_s, n.t_switch, 1e-7) << "ze=" << ze;
      EXPECT_NEAR(m.te_s, n.te, 1e-7) << "ze=" << ze;
      EXPECT_NEAR(m.v2_mps, n.v_switch, 1e-8) << "ze=" << ze;
    }
  }
}

TEST(BeyondSeed, AscentEnergySavingFloatsUpThenBrakesWithEfficientForce) {
  const auto p = plan(0, kEst, Continuity::Smooth, 8, 0);
  const auto& m = p.milestones();
  EXPECT_EQ(m.direction, -1);
  EXPECT_NEAR(m.f2_n, 6.0, 1e-12);    // N - u1' = N: thrusters off
  EXPECT_NEAR(m.f1_n, -40.0, 1e-12);  // N - u2'
  EXPECT_DOUBLE_EQ(p.evaluate(1.0).thrust_n, 0.0);
  EXPECT_DOUBLE_EQ(p.evaluate(m.te_s - 1e-6).thrust_n, 46.0);
  EXPECT_NEAR(p.evaluate(m.te_s).depth_m, 0.0, 1e-9);
}

TEST(BeyondSeed, MovingAwayBrakesFirst) {
  // At 3 m moving up at 0.8 m/s, target 5 m: first brake (u2 pushes down), then descend.
  const auto p = plan(5, kTot, Continuity::Smooth, 3, -0.8);
  EXPECT_EQ(p.segment(0).kind, ArcKind::Brake);
  EXPECT_LT(p.evaluate(0.5).depth_m, 3.0);  // keeps rising while braking
  EXPECT_DOUBLE_EQ(p.evaluate(0.1).thrust_n, 58.0);
  EXPECT_NEAR(p.evaluate(p.end_time()).depth_m, 5.0, 1e-9);
}

TEST(BeyondSeed, TargetInsideStoppingDistanceOvershootsAndReturns) {
  // Descending at 1.5 m/s, target 0.2 m below: cannot stop in time, passes, returns.
  const auto p = plan(0.2, kTot, Continuity::Smooth, 0, 1.5);
  const double stop = stopping_distance(DepthModel{}, -51, 1.5);
  EXPECT_GT(stop, 0.2);
  EXPECT_EQ(p.milestones().direction, -1);
  EXPECT_NEAR(p.milestones().t0_s, p.segment(0).t_end_s, 1e-12);
  EXPECT_NEAR(p.evaluate(p.segment(0).t_end_s).depth_m, stop, 1e-9);
  EXPECT_NEAR(p.evaluate(p.end_time()).depth_m, 0.2, 1e-9);
}

TEST(BeyondSeed, FasterThanCriticalVelocityDecays) {
  const auto p = plan(30, kTot, Continuity::Smooth, 0, 2.0);
  EXPECT_EQ(p.segment(0).kind, ArcKind::Decay);
  EXPECT_LT(p.evaluate(1.0).velocity_mps, 2.0);
  EXPECT_GT(p.evaluate(1.0).velocity_mps, 1.0);
  EXPECT_NEAR(p.evaluate(p.end_time()).depth_m, 30.0, 1e-9);
}

TEST(BeyondSeed, VeryLongDescentIsFinite) {
  const auto p = plan(5000, kTot, Continuity::Smooth);
  EXPECT_TRUE(std::isfinite(p.end_time()));
  EXPECT_NEAR(p.end_time(), 5000 + 1.95, 0.1);  // ~ cruise at 1 m/s plus the transients
  EXPECT_NEAR(p.evaluate(p.end_time()).depth_m, 5000, 1e-7);
}

TEST(Errors, RejectsBadInput) {
  DepthPlan p;
  TrajectoryOptions o;
  EXPECT_EQ(DepthPlan::compute(DepthModel{}, kTot, o, {0, 0, 0}, NAN, p),
            PlanError::NonFiniteInput);
  EXPECT_EQ(DepthPlan::compute(DepthModel{}, kTot, o, {0, INFINITY, 0}, 1, p),
            PlanError::NonFiniteInput);
  EXPECT_EQ(DepthPlan::compute(DepthModel{-1, 52, 6}, kTot, o, {}, 1, p), PlanError::InvalidModel);
  EXPECT_EQ(DepthPlan::compute(DepthModel{}, ForcePair{7, 58}, o, {}, 1, p),
            PlanError::InvalidForces);
  o.xi = 1.0;
  EXPECT_EQ(DepthPlan::compute(DepthModel{}, kTot, o, {}, 1, p), PlanError::InvalidXi);
  EXPECT_STRNE(describe(PlanError::InvalidForces), "");
}

TEST(Hold, AlreadyThere) {
  const auto p = plan(4, kTot, Continuity::Smooth, 4, 0);
  EXPECT_EQ(p.segment_count(), 1);
  EXPECT_DOUBLE_EQ(p.evaluate(10).depth_m, 4);
  EXPECT_DOUBLE_EQ(p.evaluate(10).thrust_n, 6);  // u = N holds depth
}

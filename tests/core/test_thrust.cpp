// Thrust design [Ch. 5.1] and thrust margins [Ch. 5.2-5.3].
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "uuv/core/margins.hpp"
#include "uuv/core/thrust_design.hpp"

using namespace uuv::core;

TEST(ThrustDesign, SeedExampleClosedForm) {
  // GIVEN z_e = 8 m, t_e = 9.95 s, gamma = 1.0196 WHEN Eq. 119-122 THEN u1 ~ -45, u2 ~ 58.
  ThrustDesign d;
  std::string why;
  ASSERT_TRUE(design_thrust_closed_form(DepthModel{}, 0.996, 8, 9.95, 1.0196, d, why)) << why;
  EXPECT_NEAR(d.forces.u1_n, -45.0, 0.1);
  EXPECT_NEAR(d.forces.u2_n, 58.0, 0.1);
  EXPECT_NEAR(d.te_s, 9.95, 1e-9);  // the designed forces really arrive at t_e (paper plan)
}

TEST(ThrustDesign, SmoothNumericalDesignArrivesExactly) {
  const VehicleParams v;
  ThrustDesign d;
  std::string why;
  ASSERT_TRUE(design_thrust(v.model, v.trajectory, {}, 8, 9.95, 1.0196, v.limits, d, why)) << why;
  EXPECT_NEAR(d.forces.u1_n, -45.0, 0.1);
  EXPECT_NEAR(d.forces.u2_n, 58.0, 0.1);
  DepthPlan p;
  ASSERT_EQ(DepthPlan::compute(v.model, d.forces, v.trajectory, {}, 8, p), PlanError::Ok);
  EXPECT_NEAR(p.end_time(), 9.95, 1e-9);
}

TEST(ThrustDesign, ClosedFormAndNumericalAgreeInPaperContinuity) {
  VehicleParams v;
  v.trajectory.continuity = Continuity::Paper;
  for (double ze : {6.0, 10.0, 40.0})
    for (double te : {ze + 3, ze * 1.5 + 4}) {
      ThrustDesign a, b;
      std::string why;
      ASSERT_TRUE(design_thrust_closed_form(v.model, 0.996, ze, te, 1.2, a, why)) << why;
      ThrustLimits wide{-1e4, 1e4};
      ASSERT_TRUE(design_thrust(v.model, v.trajectory, {}, ze, te, 1.2, wide, b, why)) << why;
      EXPECT_NEAR(a.forces.u2_n, b.forces.u2_n, 1e-6 * std::fabs(a.forces.u2_n));
      EXPECT_NEAR(a.forces.u1_n, b.forces.u1_n, 1e-6 * std::fabs(a.forces.u1_n));
    }
}

TEST(ThrustDesign, InfeasibleRequestsSayWhy) {
  ThrustDesign d;
  std::string why;
  EXPECT_FALSE(design_thrust_closed_form(DepthModel{}, 0.996, 2, 5, 1.0196, d, why));
  EXPECT_NE(why.find("not a Plan I case"), std::string::npos) << why;
  EXPECT_FALSE(design_thrust_closed_form(DepthModel{}, 0.996, 8, -1, 1.0196, d, why));
  EXPECT_NE(why.find("time"), std::string::npos);
  const VehicleParams v;
  EXPECT_FALSE(design_thrust(v.model, v.trajectory, {}, 8, 3.0, 1.0196, v.limits, d, why));
  EXPECT_NE(why.find("infeasible"), std::string::npos) << why;
  EXPECT_FALSE(design_thrust(v.model, v.trajectory, {}, 8, NAN, 1.0, v.limits, d, why));
}

TEST(ThrustDesign, PaperClosedFormRefusesWhatTheThrustersCannotGive) {
  // Regression: `uuv_design thrust --continuity paper --depth 8 --time 0.5 --gamma 1.02`
  // answered u1 = -20172 N, u2 = 20588 N for thrusters of +-100 N. Eq. 119 has no limits:
  // the paper path must refuse like the smooth one, with the same message.
  VehicleParams v;
  ThrustDesign unlimited, d, smooth;
  std::string why, why_smooth;
  ASSERT_TRUE(design_thrust_closed_form(v.model, 0.996, 8, 0.5, 1.02, unlimited, why)) << why;
  EXPECT_GT(unlimited.forces.u2_n, 1e4);  // what the unlimited closed form answers
  EXPECT_FALSE(design_thrust_closed_form(v.model, 0.996, 8, 0.5, 1.02, v.limits, d, why));
  EXPECT_FALSE(
      design_thrust(v.model, v.trajectory, {}, 8, 0.5, 1.02, v.limits, smooth, why_smooth));
  const std::string prefix =
      "arrival in 0.5 s is infeasible: the fastest plan within thrust limits [-100, 100] N with "
      "gamma 1.02 takes ";
  EXPECT_EQ(why.rfind(prefix, 0), 0u) << why;
  EXPECT_EQ(why_smooth.rfind(prefix, 0), 0u) << why_smooth;
  // The time it names is the fastest the limits allow: designing for it is accepted and puts
  // one force at its limit.
  const double te_fast = std::stod(why.substr(prefix.size()));
  ASSERT_TRUE(
      design_thrust_closed_form(v.model, 0.996, 8, te_fast * (1 + 1e-9), 1.02, v.limits, d, why))
      << why;
  EXPECT_NEAR(std::max(d.forces.u2_n, -d.forces.u1_n), 100.0, 1e-3);
  EXPECT_FALSE(
      design_thrust_closed_form(v.model, 0.996, 8, te_fast * 0.999, 1.02, v.limits, d, why));
}

TEST(ThrustDesign, PaperClosedFormWithinLimitsIsUnchanged) {
  // Seeded property: with limits, the closed form either returns exactly the unlimited
  // answer (when both forces are within the limits) or refuses it with the limits message.
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> U(0, 1);
  const VehicleParams v;
  int accepted = 0, refused = 0;
  for (int k = 0; k < 2000; ++k) {
    const double ze = 4 + 60 * U(rng), te = 0.3 + 40 * U(rng), gamma = 0.5 + 1.5 * U(rng);
    ThrustDesign a, b;
    std::string why_a, why_b;
    if (!design_thrust_closed_form(v.model, 0.996, ze, te, gamma, a, why_a)) {
      EXPECT_FALSE(design_thrust_closed_form(v.model, 0.996, ze, te, gamma, v.limits, b, why_b));
      continue;
    }
    const bool fits =
        a.forces.u1_n >= v.limits.low_n - 1e-9 && a.forces.u2_n <= v.limits.high_n + 1e-9;
    const bool ok = design_thrust_closed_form(v.model, 0.996, ze, te, gamma, v.limits, b, why_b);
    ASSERT_EQ(ok, fits) << "ze " << ze << " te " << te << " gamma " << gamma << ": " << why_b;
    if (ok) {
      ++accepted;
      EXPECT_EQ(a.forces.u1_n, b.forces.u1_n);
      EXPECT_EQ(a.forces.u2_n, b.forces.u2_n);
    } else {
      ++refused;
      EXPECT_NE(why_b.find("is infeasible: the fastest plan within thrust limits"),
                std::string::npos)
          << why_b;
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 100);
}

TEST(ThrustDesign, AscentAndFromMotion) {
  const VehicleParams v;
  ThrustDesign d;
  std::string why;
  ASSERT_TRUE(design_thrust(v.model, v.trajectory, {0, 20, 0.3}, 5, 25, 1.0, v.limits, d, why))
      << why;
  DepthPlan p;
  ASSERT_EQ(DepthPlan::compute(v.model, d.forces, v.trajectory, {0, 20, 0.3}, 5, p), PlanError::Ok);
  EXPECT_NEAR(p.end_time(), 25, 1e-9);
}

// --- margins -------------------------------------------------------------------------

namespace {
struct Brute {
  double gh = -INFINITY, gl = INFINITY;
};
// Brute force over a dense (t, rho) grid on the actual plan (Eqs. 153, 166).
Brute brute(const VehicleParams& v, const DepthPlan& p, double mu) {
  Brute b;
  const auto& m = p.milestones();
  const int nt = 4000, nr = 400;
  // Separate grids (end points included) over segments I-II [t0, t2] and III [t2, t_e].
  for (int i = 0; i <= nt; ++i) {
    const double th = m.t0_s + (m.t2_s - m.t0_s) * i / nt;
    const double tl = m.t2_s + (m.te_s - m.t2_s) * i / nt;
    // Just before t2 the plan is still on the driving arc (f2).
    const Setpoint sh = p.evaluate(i == nt ? std::nextafter(m.t2_s, 0.0) : th);
    const Setpoint sl = p.evaluate(tl);
    for (int j = 0; j <= nr; ++j) {
      const double r = mu * j / nr;
      b.gh = std::max(b.gh, margin_g_high(v, sh.velocity_mps, sh.accel_mps2, -r));
      b.gl = std::min(b.gl, margin_g_low(v, sl.velocity_mps, sl.accel_mps2, r));
    }
  }
  return b;
}
}  // namespace

TEST(Margins, NineCandidatesEqualBruteForce) {
  // Seed vehicle plus random vehicles/uncertainties/controller settings (seeded).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 60; ++k) {
    VehicleParams v;
    if (k > 0) {
      v.model = DepthModel{20 + 200 * U(rng), 10 + 100 * U(rng), 10 * U(rng) - 2};
      v.uncertainty = UncertaintyBounds{0.4 * v.model.a_kg * U(rng),
                                        0.4 * v.model.b_kg_per_m * U(rng), 2 * U(rng), 10 * U(rng)};
      v.controller = ControllerParams{0.5 + 10 * U(rng), 0.02 + 0.3 * U(rng), 0.001};
      v.time_optimal = ForcePair{v.model.N_n - 10 - 80 * U(rng), v.model.N_n + 10 + 80 * U(rng)};
      v.trajectory.continuity = U(rng) < 0.5 ? Continuity::Paper : Continuity::Smooth;
    }
    const double mu = k == 0 ? 2.0 : 0.2 + 2 * U(rng);
    const double ze = k == 0 ? 8.0 : 0.5 + 20 * U(rng);
    DepthPlan p;
    ASSERT_EQ(DepthPlan::compute(v.model, v.time_optimal, v.trajectory, {}, ze, p), PlanError::Ok);
    MarginResult r;
    std::string why;
    ASSERT_TRUE(thrust_margins(v, v.time_optimal, p, mu, r, why)) << why;
    const Brute b = brute(v, p, mu);
    // The candidates are exact; the grid can only fall short of the true extremum.
    EXPECT_GE(r.g_high, b.gh - 1e-9) << "case " << k;
    EXPECT_LE(r.g_high - b.gh, 2e-3 * std::max(1.0, std::fabs(b.gh))) << "case " << k;
    EXPECT_LE(r.g_low, b.gl + 1e-9) << "case " << k;
    EXPECT_LE(b.gl - r.g_low, 2e-3 * std::max(1.0, std::fabs(b.gl))) << "case " << k;
  }
}

TEST(Margins, SeedVehicleFormula147) {
  // For the seed's vehicle (lambda a_max - 2 b_max z'_d >= 0) the maximum is Eq. 146-147:
  // g_h1 at t = 0 is da f2/a; pTM = that + dN + D + eta a_max + mu phi lambda a_max + mu^2 phi^2
  // b_max.
  VehicleParams v;
  DepthPlan p;
  ASSERT_EQ(DepthPlan::compute(v.model, v.time_optimal, v.trajectory, {}, 8, p), PlanError::Ok);
  MarginResult r;
  std::string why;
  ASSERT_TRUE(thrust_margins(v, v.time_optimal, p, 2.0, r, why));
  const double a_max = 106.8, b_max = 62.4;
  const double expect =
      17.8 * 52 / 89 + 0 + 5 + 0.001 * a_max + 2 * 0.1 * 5 * a_max + 4 * 0.01 * b_max;
  EXPECT_NEAR(r.ptm_n, expect, 1e-9);
  EXPECT_NEAR(r.u_high_n, 58 + expect, 1e-9);    // Eq. 183
  EXPECT_NEAR(r.u_low_n, -45 + r.ntm_n, 1e-12);  // Eq. 184
  EXPECT_LT(r.ntm_n, 0);
}

TEST(Margins, RejectsAscentAndBadMu) {
  VehicleParams v;
  DepthPlan p;
  ASSERT_EQ(DepthPlan::compute(v.model, v.time_optimal, v.trajectory, {0, 8, 0}, 0, p),
            PlanError::Ok);
  MarginResult r;
  std::string why;
  EXPECT_FALSE(thrust_margins(v, v.time_optimal, p, 2.0, r, why));
  EXPECT_FALSE(thrust_margins(v, v.time_optimal, p, -1.0, r, why));
}

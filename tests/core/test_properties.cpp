// Seeded randomized property tests of the planner. Count and seed from the environment:
//   UUV_PROPERTY_COUNT (default 20000), UUV_PROPERTY_SEED (default 20261212).
// Every failure prints the seed and case index so it can be replayed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "uuv/core/trajectory.hpp"

using namespace uuv::core;

namespace {

long env_long(const char* name, long dflt) {
  const char* s = std::getenv(name);
  return s ? std::strtol(s, nullptr, 10) : dflt;
}

struct Case {
  DepthModel m;
  ForcePair f;
  TrajectoryOptions o;
  PlanStart start;
  double target;
};

Case random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * U(rng); };
  Case c;
  c.m = DepthModel{in(5, 500), in(2, 300), in(-30, 30)};
  c.f = ForcePair{c.m.N_n - in(0.5, 300), c.m.N_n + in(0.5, 300)};
  c.o.xi = in(0.9, 0.9999);
  c.o.continuity = U(rng) < 0.5 ? Continuity::Paper : Continuity::Smooth;
  const double kind = U(rng);
  c.start = PlanStart{in(-5, 5), in(0, 200), kind < 0.2 ? 0.0 : in(-4, 4)};
  c.target = kind < 0.1 ? c.start.depth_m + in(-1e-3, 1e-3) : in(0, 200);
  return c;
}

// Scale of the forces on a case, for residual tolerances.
double force_scale(const Case& c) {
  return std::max({1.0, std::fabs(c.f.u1_n), std::fabs(c.f.u2_n), std::fabs(c.m.N_n)});
}

}  // namespace

TEST(PlannerProperties, RandomVehiclesForcesAndStates) {
  const long count = env_long("UUV_PROPERTY_COUNT", 20000);
  const auto seed = static_cast<std::uint64_t>(env_long("UUV_PROPERTY_SEED", 20261212));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  long failures = 0;
  for (long i = 0; i < count && failures < 10; ++i) {
    const Case c = random_case(rng);
    DepthPlan p;
    ASSERT_EQ(DepthPlan::compute(c.m, c.f, c.o, c.start, c.target, p), PlanError::Ok);
    const auto ctx = [&] {
      return ::testing::Message() << "seed " << seed << " case " << i << " a=" << c.m.a_kg
                                  << " b=" << c.m.b_kg_per_m << " N=" << c.m.N_n
                                  << " u1=" << c.f.u1_n << " u2=" << c.f.u2_n
                                  << " z0=" << c.start.depth_m << " v0=" << c.start.velocity_mps
                                  << " ze=" << c.target << " cont=" << to_string(c.o.continuity);
    };
    const long before = ::testing::UnitTest::GetInstance()->failed_test_count();
    (void)before;
    bool ok = true;
    auto check = [&](bool cond, const char* what, double got) {
      if (!cond) {
        ADD_FAILURE() << what << " (" << got << ") " << ctx();
        ok = false;
      }
    };
    // Starts at the given state.
    const Setpoint s0 = p.evaluate(c.start.t_s);
    check(std::fabs(s0.depth_m - c.start.depth_m) < 1e-9, "start depth",
          s0.depth_m - c.start.depth_m);
    check(std::fabs(s0.velocity_mps - c.start.velocity_mps) < 1e-9, "start velocity",
          s0.velocity_mps - c.start.velocity_mps);
    // Ends at rest at the target (at t_e, from the last moving arc, and in the hold).
    const double te = p.end_time();
    check(te >= c.start.t_s, "t_e before start", te - c.start.t_s);
    const Arc& last_moving = p.segment(std::max(0, p.segment_count() - 2));
    const Setpoint se = last_moving.evaluate(te, p.a_over_b());
    const double tol_end = 1e-9 * std::max(1.0, std::fabs(c.target - c.start.depth_m) / 100.0);
    if (p.segment_count() > 1) {
      check(std::fabs(se.depth_m - c.target) < tol_end, "end depth", se.depth_m - c.target);
      check(std::fabs(se.velocity_mps) < 1e-9, "end velocity", se.velocity_mps);
    }
    const Setpoint sh = p.evaluate(te + 1.0);
    check(sh.depth_m == c.target && sh.velocity_mps == 0 && sh.accel_mps2 == 0, "hold", sh.depth_m);
    // Continuity at every boundary (paper: the documented step (1-xi) v_m at Accelerate->Cruise).
    for (int k = 0; k + 1 < p.segment_count(); ++k) {
      const Arc& A = p.segment(k);
      const Arc& B = p.segment(k + 1);
      const Setpoint ea = A.evaluate(A.t_end_s, p.a_over_b());
      const Setpoint sb = B.evaluate(B.t_start_s, p.a_over_b());
      check(std::fabs(A.t_end_s - B.t_start_s) < 1e-12, "time gap", A.t_end_s - B.t_start_s);
      check(std::fabs(ea.depth_m - sb.depth_m) < tol_end, "position jump", ea.depth_m - sb.depth_m);
      double allowed = 1e-9;
      if (c.o.continuity == Continuity::Paper && A.kind == ArcKind::Accelerate &&
          B.kind == ArcKind::Cruise)
        allowed = (1 - c.o.xi) * B.v_scale_mps + 1e-9;
      check(std::fabs(ea.velocity_mps - sb.velocity_mps) <= allowed, "velocity jump",
            ea.velocity_mps - sb.velocity_mps);
    }
    // ODE of each phase: a z'' + b z'|z'| + N = u (closed-form derivatives).
    for (int k = 0; k < p.segment_count(); ++k) {
      const Arc& A = p.segment(k);
      for (int j = 0; j < 3; ++j) {
        const double t = A.t_start_s + (A.t_end_s - A.t_start_s) * U(rng);
        const Setpoint s = A.evaluate(t, p.a_over_b());
        const double res = c.m.a_kg * s.accel_mps2 +
                           c.m.b_kg_per_m * s.velocity_mps * std::fabs(s.velocity_mps) + c.m.N_n -
                           s.thrust_n;
        check(std::fabs(res) < 1e-9 * force_scale(c), "ODE residual", res);
      }
    }
    // The designed thrust only takes the two designed values (and N when holding).
    for (int k = 0; k < p.segment_count(); ++k) {
      const double u = p.segment(k).thrust_n;
      check(u == c.f.u1_n || u == c.f.u2_n || u == c.m.N_n, "thrust value", u);
    }
    if (!ok) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

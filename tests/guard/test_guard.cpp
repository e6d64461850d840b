// uuv::guard — the trust boundary of the stack's inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "uuv/config/vehicle_config.hpp"
#include "uuv/core/controller.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/trajectory.hpp"
#include "uuv/guard/input_guard.hpp"

using namespace uuv;
using namespace uuv::guard;

namespace {

constexpr Nanos kMs = 1'000'000;
constexpr Nanos kS = 1'000'000'000;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

WriterId writer(std::uint8_t n) {
  WriterId w;
  w.bytes.fill(0x42);
  w.bytes[15] = n;
  return w;
}
const WriterId kReal = writer(1), kOther = writer(2);

core::VehicleParams seed_vehicle() {
  return config::load_vehicle(std::string(UUV_SOURCE_DIR) + "/configs/vehicles/seamor.yaml");
}

stack::StateSample state(std::uint64_t seq, Nanos stamp, double z, double v = 0, double a = 0) {
  stack::StateSample s;
  s.seq = seq;
  s.step_k = seq;
  s.stamp_ns = stamp;
  s.depth_m = z;
  s.velocity_mps = v;
  s.accel_mps2 = a;
  return s;
}

StateGuard make_state_guard() {
  return StateGuard(Envelope::from_vehicle(seed_vehicle()), TimeRules{});
}

}  // namespace

// ---- Envelope ------------------------------------------------------------------------------

// GIVEN the seed vehicle WHEN deriving the envelope THEN the margins are those documented.
TEST(Envelope, FromSeedVehicleFile) {
  const Envelope e = Envelope::from_vehicle(seed_vehicle());
  EXPECT_DOUBLE_EQ(e.min_depth_m, -1.0);
  EXPECT_DOUBLE_EQ(e.max_depth_m, 315.0);
  const double v_t = std::sqrt((100.0 + 6.0 + 0.0 + 5.0) / (52.0 - 10.4));
  EXPECT_NEAR(e.max_speed_mps, 2.0 * v_t, 1e-12);
  EXPECT_NEAR(e.max_accel_mps2, 2.0 * (111.0 + 62.4 * 4.0 * v_t * v_t) / (89.0 - 17.8), 1e-9);
  EXPECT_NEAR(e.force_low_n, -100.0, 1e-5);
  EXPECT_NEAR(e.force_high_n, 100.0, 1e-5);
  EXPECT_LT(e.force_low_n, -100.0);
  EXPECT_GT(e.force_high_n, 100.0);
}

TEST(Reason, Names) {
  EXPECT_STREQ(to_string(Reason::kNonFinite), "non_finite");
  EXPECT_STREQ(to_string(Reason::kEnvelope), "envelope");
  EXPECT_STREQ(to_string(Reason::kSequence), "sequence");
  EXPECT_STREQ(to_string(Reason::kStale), "stale");
  EXPECT_STREQ(to_string(Reason::kFuture), "future");
  EXPECT_STREQ(to_string(Reason::kInnovation), "innovation");
}

// ---- StateGuard: each reason ---------------------------------------------------------------

// GIVEN a fresh state guard WHEN the injector's values arrive THEN each is rejected
// with the reason that names it, and nothing of them reaches the track.
TEST(StateGuard, RejectsTheInjectedAttackValues) {
  StateGuard g = make_state_guard();
  const Nanos now = 10 * kS;
  ASSERT_TRUE(g.check(state(1, now, 2.0), kReal, now).ok);
  struct Case {
    double z, v, a;
    Reason why;
  } cases[] = {
      {kNaN, 0, 0, Reason::kNonFinite},    {kInf, 0, 0, Reason::kNonFinite},
      {-kInf, 0, 0, Reason::kNonFinite},   {2.0, kNaN, 0, Reason::kNonFinite},
      {2.0, 0, -kInf, Reason::kNonFinite}, {1e9, 0, 0, Reason::kEnvelope},
      {-1e9, 0, 0, Reason::kEnvelope},     {1e308, 0, 0, Reason::kEnvelope},
      {-5000, 0, 0, Reason::kEnvelope},    {2.0, 1e9, 0, Reason::kEnvelope},
      {2.0, 0, -1e308, Reason::kEnvelope}, {2.0, -4.0, 0, Reason::kEnvelope},
      {2.0, 0, 30.0, Reason::kEnvelope},   {316.0, 0, 0, Reason::kEnvelope},
      {-1.5, 0, 0, Reason::kEnvelope},
  };
  std::uint64_t seq = 100;
  for (const auto& c : cases) {
    const Verdict v = g.check(state(++seq, now, c.z, c.v, c.a), kOther, now);
    EXPECT_FALSE(v.ok) << c.z << " " << c.v << " " << c.a;
    EXPECT_EQ(v.reason, c.why) << c.z << " " << c.v << " " << c.a << ": " << v.detail;
    EXPECT_NE(std::string(v.detail), "");
  }
  // A NaN in the 6-DOF part is caught too.
  stack::StateSample s = state(++seq, now, 2.0);
  s.has_six_dof = true;
  s.twist_mps_rps[4] = kNaN;
  EXPECT_EQ(g.check(s, kOther, now).reason, Reason::kNonFinite);
  // The real stream goes on untouched.
  EXPECT_TRUE(g.check(state(2, now + 10 * kMs, 2.0), kReal, now + 10 * kMs).ok);
  EXPECT_EQ(g.counters().count(Reason::kNonFinite), 6u);
  EXPECT_EQ(g.counters().count(Reason::kEnvelope), 10u);
  EXPECT_EQ(g.counters().total(), 16u);
  EXPECT_EQ(g.counters().accepted(), 2u);
}

// GIVEN an accepted state WHEN the same writer repeats or regresses its seq THEN sequence.
TEST(StateGuard, SequenceDuplicatesAndRegressions) {
  StateGuard g = make_state_guard();
  Nanos t = 5 * kS;
  ASSERT_TRUE(g.check(state(10, t, 1.0), kReal, t).ok);
  t += 10 * kMs;
  EXPECT_EQ(g.check(state(10, t, 1.0), kReal, t).reason, Reason::kSequence);  // duplicate
  EXPECT_EQ(g.check(state(9, t, 1.0), kReal, t).reason, Reason::kSequence);   // regression
  EXPECT_EQ(g.check(state(1, t, 1.0), kReal, t).reason, Reason::kSequence);   // replay
  EXPECT_TRUE(g.check(state(11, t, 1.0), kReal, t).ok);
  // Gaps forward are fine (lost samples).
  t += 10 * kMs;
  EXPECT_TRUE(g.check(state(20, t, 1.0), kReal, t).ok);
  EXPECT_EQ(g.counters().count(Reason::kSequence), 3u);
}

// GIVEN a writer WHEN its stamp goes back with a higher seq THEN sequence (time travel).
TEST(StateGuard, TimeTravelPerWriter) {
  StateGuard g = make_state_guard();
  const Nanos t = 5 * kS;
  ASSERT_TRUE(g.check(state(1, t, 1.0), kReal, t).ok);
  const Verdict v = g.check(state(2, t - 20 * kMs, 1.0), kReal, t);
  EXPECT_EQ(v.reason, Reason::kSequence);
  EXPECT_NE(std::string(v.detail).find("time travel"), std::string::npos);
  // Equal stamps with a higher seq are accepted (a re-sent state).
  EXPECT_TRUE(g.check(state(3, t, 1.0), kReal, t).ok);
}

// GIVEN the receiver's clock WHEN stamps are older than max_age or later than max_future
// THEN stale / future; just inside both windows is accepted.
TEST(StateGuard, StaleAndFutureStamps) {
  const TimeRules rules{200 * kMs, 50 * kMs};
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
  const Nanos now = 100 * kS;
  EXPECT_EQ(g.check(state(1, now - 201 * kMs, 1.0), kReal, now).reason, Reason::kStale);
  EXPECT_EQ(g.check(state(2, now + 51 * kMs, 1.0), kReal, now).reason, Reason::kFuture);
  EXPECT_EQ(g.check(state(3, std::numeric_limits<Nanos>::max(), 1.0), kReal, now).reason,
            Reason::kFuture);
  EXPECT_EQ(g.check(state(4, std::numeric_limits<Nanos>::min(), 1.0), kReal, now).reason,
            Reason::kStale);
  EXPECT_EQ(g.check(state(5, 0, 1.0), kReal, now).reason, Reason::kStale);
  EXPECT_TRUE(g.check(state(6, now - 200 * kMs, 1.0), kReal, now).ok);
  EXPECT_TRUE(g.check(state(7, now + 50 * kMs, 1.0), kReal, now).ok);
  EXPECT_EQ(g.counters().count(Reason::kStale), 3u);
  EXPECT_EQ(g.counters().count(Reason::kFuture), 2u);
}

// GIVEN the real writer at 100 Hz WHEN a second writer with the vehicle's id interleaves
// (valid copies, then its own replayed seq, then plausible-but-wrong depths) THEN its valid
// copies are accepted, its replays are sequence, its wrong depths are innovation, and every
// real sample is accepted.
TEST(StateGuard, InterleavedSecondWriter) {
  StateGuard g = make_state_guard();
  Nanos t = 3 * kS;
  double z = 1.0;
  const double v = 0.5;
  std::uint64_t other_seq = 1000;
  int real_rejected = 0;
  for (std::uint64_t k = 1; k <= 300; ++k) {
    t += 10 * kMs;
    z += v * 0.01;
    if (!g.check(state(k, t, z, v), kReal, t).ok) ++real_rejected;
    if (k % 3 == 0) {
      EXPECT_TRUE(g.check(state(++other_seq, t, z, v), kOther, t).ok) << k;  // a valid copy
    } else if (k % 3 == 1 && k > 1) {
      EXPECT_EQ(g.check(state(other_seq - 5, t, z, v), kOther, t).reason, Reason::kSequence) << k;
    } else if (k % 3 == 2) {
      EXPECT_EQ(g.check(state(++other_seq, t, z + 0.6, v), kOther, t).reason, Reason::kInnovation)
          << k;
    }
  }
  EXPECT_EQ(real_rejected, 0);
  EXPECT_EQ(g.writers().size(), 2u);
  EXPECT_EQ(g.track_acquisitions(), 1u);
}

// GIVEN a writer that stops WHEN it comes back under the same GUID with seq 1 after being
// silent for restart_after (= max_age) THEN it is re-acquired; before that it is rejected.
TEST(StateGuard, RestartedWriterIsReacquiredAfterSilence) {
  const TimeRules rules{300 * kMs, 50 * kMs};
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
  Nanos t = 10 * kS;
  for (std::uint64_t k = 1; k <= 50; ++k) {
    t += 10 * kMs;
    ASSERT_TRUE(g.check(state(k, t, 2.0), kReal, t).ok);
  }
  // Restart right away (silent only 100 ms): seq 1 is a regression.
  t += 100 * kMs;
  EXPECT_EQ(g.check(state(1, t, 2.0), kReal, t).reason, Reason::kSequence);
  // Silent for 300 ms since that sample: re-acquired; its new history counts from here.
  t += 300 * kMs;
  EXPECT_TRUE(g.check(state(1, t, 2.0), kReal, t).ok);
  EXPECT_EQ(g.writers().restarts(), 1u);
  t += 10 * kMs;
  EXPECT_TRUE(g.check(state(2, t, 2.0), kReal, t).ok);
  EXPECT_EQ(g.check(state(2, t, 2.0), kReal, t).reason, Reason::kSequence);
}

// GIVEN a replayer that keeps sending old seqs WHEN it never falls silent THEN it is never
// re-acquired (silence is measured on every sample heard, not only accepted ones).
TEST(StateGuard, PersistentReplayIsNeverReacquired) {
  const TimeRules rules{300 * kMs, 50 * kMs};
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
  Nanos t = 10 * kS;
  ASSERT_TRUE(g.check(state(100, t, 2.0), kOther, t).ok);
  for (int i = 0; i < 200; ++i) {
    t += 10 * kMs;
    EXPECT_EQ(g.check(state(50, t, 2.0), kOther, t).reason, Reason::kSequence);
  }
  EXPECT_EQ(g.writers().restarts(), 0u);
}

// GIVEN a track WHEN the sensor restarts and its first depth is far from the old track THEN
// it is rejected while the track is fresh and accepted once the track is stale (max_age
// without an accepted state): a vehicle is never locked out forever.
TEST(StateGuard, StaleTrackIsReacquired) {
  const TimeRules rules{250 * kMs, 50 * kMs};
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
  Nanos t = 10 * kS;
  ASSERT_TRUE(g.check(state(1, t, 5.0), kReal, t).ok);
  t += 10 * kMs;
  EXPECT_EQ(g.check(state(2, t, 7.0), kReal, t).reason, Reason::kInnovation);
  // Nothing but jumped states: each rejected, until the track is older than max_age.
  std::uint64_t seq = 2;
  int rejected = 0;
  Verdict v;
  do {
    t += 10 * kMs;
    v = g.check(state(++seq, t, 7.0), kReal, t);
    if (!v.ok) ++rejected;
  } while (!v.ok && rejected < 1000);
  EXPECT_TRUE(v.ok);
  EXPECT_EQ(rejected, 24);  // t0 + 20 .. t0 + 250 ms: the track is fresh up to max_age
  EXPECT_EQ(g.track_acquisitions(), 2u);
  t += 10 * kMs;
  EXPECT_TRUE(g.check(state(++seq, t, 7.0), kReal, t).ok);
}

// GIVEN the gate disabled WHEN a 5 m jump arrives THEN only the other checks apply.
TEST(StateGuard, InnovationGateCanBeDisabled) {
  InnovationGate off;
  off.enabled = false;
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), TimeRules{}, off);
  ASSERT_TRUE(g.check(state(1, kS, 5.0), kReal, kS).ok);
  EXPECT_TRUE(g.check(state(2, kS + 10 * kMs, 10.0), kReal, kS + 10 * kMs).ok);
}

// ---- Innovation gate on a simulated descent -----------------------------------------------

namespace {

struct Descent {
  std::vector<stack::StateSample> states;  // the real sensor stream (with noise)
};

/// An 8 m (or `target`) time-optimal descent of the seed vehicle, closed loop (plan + SMC +
/// DepthPlant with the seed's 20 % variation and disturbance), states at `rate` with Gaussian
/// depth noise sigma_z and velocity noise sigma_v, flown to the end of the plan + 3 s.
Descent fly(double z0, double target, double rate_hz, double sigma_z, double sigma_v,
            std::mt19937_64& rng, double variation = 0.2) {
  const core::VehicleParams v = seed_vehicle();
  core::DepthPlan plan;
  EXPECT_EQ(core::DepthPlan::compute(v.model, v.time_optimal, v.trajectory,
                                     core::PlanStart{0.0, z0, 0.0}, target, plan),
            core::PlanError::Ok);
  const core::SlidingModeController smc(v);
  const core::DepthPlant plant(
      v.model, core::PlantVariation::seed(v.model, variation, variation > 0 ? 5.0 : 0.0), v.limits);
  std::normal_distribution<double> nz(0.0, sigma_z), nv(0.0, sigma_v);
  const double dt = 1.0 / rate_hz;
  core::DepthState x{z0, 0.0};
  Descent d;
  const Nanos t_base = 1000 * kS;
  const int steps = static_cast<int>((plan.end_time() + 3.0) * rate_hz);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const core::Setpoint sp = plan.evaluate(t);
    const double u = smc.update(x.depth_m, x.velocity_mps, sp).thrust_n;
    const double acc = plant.acceleration(t, x, u);
    d.states.push_back(state(static_cast<std::uint64_t>(k + 1),
                             t_base + static_cast<Nanos>(std::llround(t * 1e9)),
                             x.depth_m + nz(rng), x.velocity_mps + nv(rng), acc));
    x = plant.step_rk4(t, x, u, dt);
  }
  return d;
}

}  // namespace

// GIVEN an 8 m time-optimal descent at 100 Hz with 2 mm depth noise WHEN every state passes
// the gate THEN none is rejected; WHEN a second writer injects a 0.5 m jump (either sign)
// every 10th step THEN every jump is rejected as innovation and the real stream stays clean.
TEST(InnovationGate, EightMetreDescentNoFalseRejectionsEveryJumpRejected) {
  std::mt19937_64 rng(11);
  const Descent d = fly(0.0, 8.0, 100.0, 0.002, 0.01, rng);
  ASSERT_GT(d.states.size(), 1000u);
  EXPECT_NEAR(d.states.back().depth_m, 8.0, 0.05);
  StateGuard g = make_state_guard();
  std::uint64_t jumps = 0, jumps_rejected = 0, other_seq = 0;
  for (std::size_t k = 0; k < d.states.size(); ++k) {
    const auto& s = d.states[k];
    const Verdict v = g.check(s, kReal, s.stamp_ns);
    ASSERT_TRUE(v.ok) << "false rejection at step " << k << " z=" << s.depth_m << ": " << v.detail;
    if (k % 10 == 5) {
      stack::StateSample j = s;
      j.seq = ++other_seq;
      j.depth_m += (k % 20 == 5) ? 0.5 : -0.5;
      if (j.depth_m < -1.0) j.depth_m = s.depth_m + 0.5;
      ++jumps;
      const Verdict vj = g.check(j, kOther, s.stamp_ns);
      if (!vj.ok && vj.reason == Reason::kInnovation) ++jumps_rejected;
    }
  }
  EXPECT_EQ(g.counters().accepted(), d.states.size());
  EXPECT_GT(jumps, 100u);
  EXPECT_EQ(jumps_rejected, jumps);
  EXPECT_EQ(g.track_acquisitions(), 1u);
}

// GIVEN a descent WHEN a velocity 0.5 m/s off the track is injected THEN innovation.
TEST(InnovationGate, VelocityJumpRejected) {
  std::mt19937_64 rng(12);
  const Descent d = fly(0.0, 8.0, 100.0, 0.002, 0.01, rng);
  StateGuard g = make_state_guard();
  std::uint64_t other_seq = 0, rejected = 0, injected = 0;
  for (std::size_t k = 0; k < d.states.size(); ++k) {
    ASSERT_TRUE(g.check(d.states[k], kReal, d.states[k].stamp_ns).ok);
    if (k % 25 == 0) {
      stack::StateSample j = d.states[k];
      j.seq = ++other_seq;
      j.velocity_mps += 0.5;
      ++injected;
      if (g.check(j, kOther, j.stamp_ns).reason == Reason::kInnovation) ++rejected;
    }
  }
  EXPECT_EQ(rejected, injected);
}

// ---- Randomized property test --------------------------------------------------------------

// GIVEN seeded random closed-loop dives (start, target, rate 10-200 Hz, noise up to 3 mm,
// parameter variation, dropped samples) WHEN they pass the guard THEN no valid state is ever
// rejected; WHEN a random corruption (non-finite, out of envelope, >= 0.5 m jump, replayed
// seq, stale or future stamp) replaces a random sample THEN it is always rejected with its
// reason and the stream after it is still accepted.
TEST(GuardProperty, RandomValidNeverRejectedRandomCorruptionAlwaysRejected) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const TimeRules rules{};  // 500 ms / 100 ms
  int corruptions = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double z0 = 30.0 * U(rng);
    double target = 30.0 * U(rng);
    if (std::fabs(target - z0) < 0.3) target = z0 + 1.0;
    const double rates[] = {10.0, 20.0, 50.0, 100.0, 200.0};
    const double rate = rates[static_cast<std::size_t>(U(rng) * 5) % 5];
    const Descent d = fly(z0, target, rate, 0.003 * U(rng), 0.01 * U(rng), rng, 0.2 * U(rng));
    StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
    std::uint64_t bad_seq = 0;
    for (std::size_t k = 0; k < d.states.size(); ++k) {
      stack::StateSample s = d.states[k];
      const Nanos now = s.stamp_ns + static_cast<Nanos>(U(rng) * 20 * kMs);  // transport delay
      if (k > 5 && U(rng) < 0.05) continue;                                  // dropped sample
      if (k > 5 && U(rng) < 0.05) {
        // A corruption from the same GUID as the real writer or from a second one.
        const bool same = U(rng) < 0.5;
        stack::StateSample c = s;
        c.seq = same ? s.seq : ++bad_seq + 1'000'000;
        Reason expect = Reason::kCount;
        const int kind = static_cast<int>(U(rng) * 9);
        const double sign = U(rng) < 0.5 ? -1.0 : 1.0;
        switch (kind) {
          case 0:
            c.depth_m = kNaN;
            expect = Reason::kNonFinite;
            break;
          case 1:
            c.velocity_mps = sign * kInf;
            expect = Reason::kNonFinite;
            break;
          case 2:
            c.depth_m = sign * (U(rng) < 0.5 ? 1e9 : 1e308);
            expect = Reason::kEnvelope;
            break;
          case 3:
            c.depth_m = -5000.0;
            expect = Reason::kEnvelope;
            break;
          case 4:
            c.accel_mps2 = sign * 1e9;
            expect = Reason::kEnvelope;
            break;
          case 5: {  // plausible but wrong: a jump of 0.5 .. 3 m that stays in the envelope
            const double jump = 0.5 + 2.5 * U(rng);
            c.depth_m = s.depth_m + ((s.depth_m - jump < -0.9) ? jump : sign * jump);
            expect = Reason::kInnovation;
            break;
          }
          case 6:  // replayed seq of the real writer
            c.seq = s.seq > 3 ? s.seq - 1 - static_cast<std::uint64_t>(U(rng) * 3) : 0;
            if (!same) {
              c.seq = s.seq;
            }
            expect = same ? Reason::kSequence : Reason::kCount;
            break;
          case 7:
            c.stamp_ns = now - rules.max_age_ns - kMs - static_cast<Nanos>(U(rng) * 1e12);
            expect = Reason::kStale;
            break;
          default:
            c.stamp_ns = now + rules.max_future_ns + kMs + static_cast<Nanos>(U(rng) * 1e12);
            expect = Reason::kFuture;
            break;
        }
        if (kind == 6 && !same) continue;  // a second writer's first seq is legitimately new
        if (kind == 7 && same) expect = Reason::kSequence;  // same writer: time travel first
        if (kind == 6 && same && c.seq + 0 >= s.seq) continue;
        // The replay of the same writer must come after an accepted sample of it.
        if (kind == 6 && g.counters().accepted() == 0) continue;
        if (same && kind == 6) {
          // Feed the real sample first so the replay is a regression of an accepted seq.
          ASSERT_TRUE(g.check(s, kReal, now).ok) << "trial " << trial << " k " << k;
          const Verdict v = g.check(c, kReal, now);
          EXPECT_EQ(v.reason, expect)
              << "trial " << trial << " k " << k << " kind " << kind << ": " << v.detail;
          ++corruptions;
          continue;
        }
        const Verdict v = g.check(c, same ? kReal : kOther, now);
        EXPECT_FALSE(v.ok) << "trial " << trial << " k " << k << " kind " << kind;
        EXPECT_EQ(v.reason, expect)
            << "trial " << trial << " k " << k << " kind " << kind << ": " << v.detail;
        ++corruptions;
      }
      const Verdict v = g.check(s, kReal, now);
      ASSERT_TRUE(v.ok) << "trial " << trial << " rate " << rate << " k " << k << " z " << s.depth_m
                        << ": " << v.detail;
    }
    EXPECT_EQ(g.track_acquisitions(), 1u) << "trial " << trial;
  }
  EXPECT_GT(corruptions, 200);
}

// ---- SetpointGuard -------------------------------------------------------------------------

namespace {
stack::SetpointSample setpoint(std::uint64_t seq, Nanos stamp, double z, double v = 0,
                               double u = 6.0) {
  stack::SetpointSample s;
  s.seq = seq;
  s.stamp_ns = stamp;
  s.valid_until_ns = stamp + 50 * kMs;
  s.goal_id = 1;
  s.sp.depth_m = z;
  s.sp.velocity_mps = v;
  s.sp.thrust_n = u;
  return s;
}
}  // namespace

// GIVEN the controller's observations (one per answered state, stamped with the state)
// WHEN checked at a monitor THEN all accepted.
TEST(SetpointGuard, OneObservationPerStateAccepted) {
  const Nanos period = 10 * kMs;
  SetpointGuard g(Envelope::from_vehicle(seed_vehicle()), TimeRules{});
  std::uint64_t seq = 0;
  for (Nanos k = 100; k < 400; ++k) {
    const Nanos now = k * period + 2 * kMs;  // received a little after the state's stamp
    const Verdict v = g.check(setpoint(++seq, k * period, 1.0), kReal, now);
    ASSERT_TRUE(v.ok) << k << ": " << v.detail;
  }
  EXPECT_EQ(g.counters().total(), 0u);
}

// GIVEN a setpoint guard WHEN bad setpoints arrive THEN each is rejected with its reason.
TEST(SetpointGuard, EachReason) {
  const Nanos period = 10 * kMs;
  SetpointGuard g(Envelope::from_vehicle(seed_vehicle()), TimeRules{500 * kMs, 100 * kMs});
  const Nanos now = 50 * kS;
  ASSERT_TRUE(g.check(setpoint(10, now, 3.0), kReal, now).ok);
  EXPECT_EQ(g.check(setpoint(11, now, kNaN), kOther, now).reason, Reason::kNonFinite);
  stack::SetpointSample s = setpoint(11, now, 3.0);
  s.sp.thrust_n = kInf;
  EXPECT_EQ(g.check(s, kOther, now).reason, Reason::kNonFinite);
  EXPECT_EQ(g.check(setpoint(11, now, 1e9), kOther, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(setpoint(11, now, -5000), kOther, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(setpoint(11, now, 3.0, 1e9), kOther, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(setpoint(11, now, 3.0, 0, 150.0), kOther, now).reason, Reason::kEnvelope);
  s = setpoint(11, now, 3.0);
  s.valid_until_ns = s.stamp_ns - 1;
  EXPECT_EQ(g.check(s, kOther, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(setpoint(10, now + period, 3.0), kReal, now).reason, Reason::kSequence);
  // Time travel: one ns before the writer's latest accepted stamp.
  EXPECT_EQ(g.check(setpoint(12, now - 1, 3.0), kReal, now).reason, Reason::kSequence);
  EXPECT_EQ(g.check(setpoint(13, now - 501 * kMs, 3.0), kOther, now).reason, Reason::kStale);
  // Future: max_future is allowed, beyond is not.
  EXPECT_TRUE(g.check(setpoint(14, now + 100 * kMs, 3.0), kOther, now).ok);
  EXPECT_EQ(g.check(setpoint(15, now + 101 * kMs, 3.0), kOther, now).reason, Reason::kFuture);
  EXPECT_EQ(g.counters().count(Reason::kNonFinite), 2u);
  EXPECT_EQ(g.counters().count(Reason::kEnvelope), 5u);
  EXPECT_EQ(g.counters().count(Reason::kSequence), 2u);
  EXPECT_EQ(g.counters().count(Reason::kStale), 1u);
  EXPECT_EQ(g.counters().count(Reason::kFuture), 1u);
  EXPECT_EQ(g.counters().accepted(), 2u);
}

// ---- CommandGuard --------------------------------------------------------------------------

namespace {
stack::ThrustSample command(std::uint64_t seq, Nanos stamp, double u) {
  stack::ThrustSample c;
  c.seq = seq;
  c.stamp_ns = stamp;
  c.heave_force_n = u;
  return c;
}
}  // namespace

// GIVEN the thrust limits [-100, 100] N WHEN commands arrive THEN the limits themselves (and
// rounding beyond them) are accepted, anything else outside is envelope, NaN/inf non_finite.
TEST(CommandGuard, EachReason) {
  CommandGuard g(Envelope::from_vehicle(seed_vehicle()), TimeRules{500 * kMs, 100 * kMs});
  const Nanos now = 7 * kS;
  EXPECT_TRUE(g.check(command(1, now, 100.0), kReal, now).ok);
  EXPECT_TRUE(g.check(command(2, now, -100.0 - 1e-9), kReal, now).ok);
  EXPECT_TRUE(g.check(command(3, now, 0.0), kReal, now).ok);
  EXPECT_EQ(g.check(command(4, now, 100.001), kReal, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(command(4, now, -1e9), kReal, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(command(4, now, 1e308), kReal, now).reason, Reason::kEnvelope);
  EXPECT_EQ(g.check(command(4, now, kNaN), kReal, now).reason, Reason::kNonFinite);
  EXPECT_EQ(g.check(command(4, now, -kInf), kReal, now).reason, Reason::kNonFinite);
  stack::ThrustSample c = command(4, now, 1.0);
  c.s_mps = kNaN;
  EXPECT_EQ(g.check(c, kReal, now).reason, Reason::kNonFinite);
  EXPECT_EQ(g.check(command(3, now, 1.0), kReal, now).reason, Reason::kSequence);
  EXPECT_EQ(g.check(command(4, now - 1 * kMs, 1.0), kReal, now).reason, Reason::kSequence);
  EXPECT_EQ(g.check(command(1, now - kS, 1.0), kOther, now).reason, Reason::kStale);
  EXPECT_EQ(g.check(command(2, now + kS, 1.0), kOther, now).reason, Reason::kFuture);
  EXPECT_TRUE(g.check(command(4, now, 1.0), kReal, now).ok);
  EXPECT_EQ(g.counters().accepted(), 4u);
  EXPECT_EQ(g.counters().total(), 10u);
}

// ---- WriterTable capacity ------------------------------------------------------------------

// GIVEN more writers than the table holds WHEN a new one arrives THEN the least recently heard
// one is replaced (and, if it comes back, starts a new history).
TEST(WriterTable, EvictsLeastRecentlyHeard) {
  WriterTable t;
  for (std::uint8_t i = 0; i < WriterTable::kMaxWriters; ++i) {
    ASSERT_TRUE(t.check(writer(i), 10, 1000, 0, kS, 100 + i).ok);
    t.accept(writer(i), 10, 1000);
  }
  EXPECT_EQ(t.size(), WriterTable::kMaxWriters);
  EXPECT_EQ(t.check(writer(3), 10, 1000, 0, kS, 200).reason, Reason::kSequence);
  ASSERT_TRUE(t.check(writer(100), 1, 1000, 0, kS, 300).ok);  // evicts writer 0
  EXPECT_EQ(t.size(), WriterTable::kMaxWriters);
  EXPECT_TRUE(t.check(writer(0), 10, 1000, 0, kS, 301).ok);  // forgotten: new history
  EXPECT_EQ(t.check(writer(3), 10, 1000, 0, kS, 302).reason, Reason::kSequence);  // kept
}

// ---- RejectLog -----------------------------------------------------------------------------

// GIVEN a 1 s period WHEN rejections arrive every 10 ms THEN one log per reason per second,
// with the number suppressed in between.
TEST(RejectLog, OncePerPeriodPerReason) {
  RejectLog log(kS);
  int logged_nf = 0, logged_env = 0;
  for (Nanos t = 0; t < 3 * kS; t += 10 * kMs) {
    if (log.should_log(Reason::kNonFinite, t)) {
      ++logged_nf;
      if (t > 0) {
        EXPECT_EQ(log.suppressed(Reason::kNonFinite), 99u);
      }
    }
    if (t % (100 * kMs) == 0 && log.should_log(Reason::kEnvelope, t)) ++logged_env;
  }
  EXPECT_EQ(logged_nf, 3);
  EXPECT_EQ(logged_env, 3);
  EXPECT_FALSE(log.should_log(Reason::kCount, 0));
}

// GIVEN a writer with history WHEN it sends nothing but non-finite samples for longer than
// restart_after and then replays an old seq THEN it is not taken for a restarted writer
// (any sample heard counts, also the rejected ones).
TEST(StateGuard, BadValuesKeepAWriterAliveNoRestartAfterThem) {
  const TimeRules rules{300 * kMs, 50 * kMs};
  StateGuard g(Envelope::from_vehicle(seed_vehicle()), rules);
  Nanos t = 10 * kS;
  ASSERT_TRUE(g.check(state(100, t, 2.0), kOther, t).ok);
  for (int i = 0; i < 100; ++i) {
    t += 10 * kMs;
    EXPECT_EQ(g.check(state(101 + i, t, kNaN), kOther, t).reason, Reason::kNonFinite);
  }
  EXPECT_EQ(g.check(state(50, t, 2.0), kOther, t).reason, Reason::kSequence);
  EXPECT_EQ(g.writers().restarts(), 0u);
}

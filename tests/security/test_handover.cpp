// The hot-standby handover against the thruster contract's command watchdog:
// a model of EXCLUSIVE ownership at the consumer (the owner's commands are taken while it
// keeps its requested deadline; once it misses it, the next command of the standby is taken)
// feeding uuv::vehicle::ThrusterContract. Seeded random phases of the primary, the standby,
// the consumer's ticks, the moment the primary dies, delivery latency and deadline-timer
// lateness. Property: with the default watchdog (handover_watchdog_ns) no handover passes
// through neutral; with the former watchdog = one deadline, handovers do (so it can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::vehicle {
namespace {

constexpr Nanos kMs = 1'000'000;
constexpr Nanos kPeriod = 10 * kMs;    // 100 Hz control loop
constexpr Nanos kDeadline = 25 * kMs;  // 2.5 periods (configs/dds/profiles.xml)
constexpr Nanos kLatency = 2 * kMs;    // delivery, at most
constexpr Nanos kTimerLate = 3 * kMs;  // deadline-missed event, at most this late

struct Trial {
  std::uint64_t neutral_events = 0;
  bool standby_took_over = false;
};

Trial handover(std::mt19937_64& rng, Nanos watchdog_ns) {
  std::uniform_int_distribution<Nanos> phase(0, kPeriod - 1), lat(0, kLatency), late(0, kTimerLate);
  const Nanos primary_phase = phase(rng), standby_phase = phase(rng), tick_phase = phase(rng);
  const Nanos stop_at = std::uniform_int_distribution<Nanos>(500 * kMs, 1000 * kMs)(rng);
  const Nanos handover_late = late(rng);
  MockBackend mock;
  ContractParams p;
  p.arm = true;
  p.arm_delay_ns = 0;
  p.watchdog_ns = watchdog_ns;
  ThrusterContract contract(p, mock);
  contract.start(0);
  Nanos last_primary = -1;  // arrival of the primary's last command
  bool standby_owns = false;
  Trial out;
  std::uint64_t seq = 0;
  enum Kind { kPrimary, kStandby, kTick };
  struct Ev {
    Nanos t;
    Kind kind;
  };
  for (Nanos k0 = 0; k0 < stop_at + 300 * kMs; k0 += kPeriod) {
    // This period's events in time order: each writer's command arrives after its latency.
    std::vector<Ev> ev;
    if (k0 + primary_phase < stop_at) ev.push_back({k0 + primary_phase + lat(rng), kPrimary});
    ev.push_back({k0 + standby_phase + lat(rng), kStandby});
    ev.push_back({k0 + tick_phase, kTick});
    std::sort(ev.begin(), ev.end(), [](const Ev& a, const Ev& b) { return a.t < b.t; });
    for (const Ev& e : ev) {
      if (e.kind == kPrimary) {
        last_primary = e.t;
        contract.on_command(10.0, ++seq, e.t);  // the owner: always taken
      } else if (e.kind == kStandby) {
        // The reader hands the instance over once the owner's deadline expired (the event
        // may fire late); until then the weaker standby's commands are dropped.
        if (!standby_owns && last_primary >= 0 && e.t >= stop_at &&
            e.t > last_primary + kDeadline + handover_late) {
          standby_owns = true;
        }
        if (standby_owns) {
          out.standby_took_over = true;
          contract.on_command(10.0, ++seq, e.t);
        }
      } else {
        contract.update(e.t);
      }
    }
  }
  out.neutral_events = contract.counters().neutral_events;
  return out;
}

TEST(HotStandby, HandoverWatchdogIsDeadlinePlusTwoPeriods) {
  EXPECT_EQ(handover_watchdog_ns(kDeadline, kPeriod), 45 * kMs);
  EXPECT_EQ(handover_watchdog_ns(0, kPeriod), 0);
  EXPECT_EQ(handover_watchdog_ns(kDeadline, -1), 0);
}

TEST(HotStandby, HandoverWithinOneDeadlineNeverPassesThroughNeutral) {
  std::mt19937_64 rng(20261215);
  std::uint64_t neutral = 0;
  for (int i = 0; i < 200; ++i) {
    const Trial tr = handover(rng, handover_watchdog_ns(kDeadline, kPeriod));
    ASSERT_TRUE(tr.standby_took_over) << "trial " << i;
    neutral += tr.neutral_events;
  }
  EXPECT_EQ(neutral, 0u);
}

TEST(HotStandby, WatchdogOfOneDeadlinePassesThroughNeutral) {
  // The control: the former default (watchdog = the ownership deadline) expires before the
  // standby's first command whenever a tick falls between the two (most handovers).
  std::mt19937_64 rng(20261215);
  std::uint64_t neutral = 0;
  for (int i = 0; i < 200; ++i) neutral += handover(rng, kDeadline).neutral_events;
  EXPECT_GT(neutral, 50u);
}

}  // namespace
}  // namespace uuv::vehicle

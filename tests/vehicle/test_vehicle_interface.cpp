// One vehicle interface: the simulated hardware (uuv_plant_simulator's SimVehicle) and the
// emulated hardware (the thruster driver's serial path: ThrusterInterface -> $PWM sentences
// -> the ESC bridge emulation of uuv_vehicle_emulator) are built from ONE contract
// (vehicle::contract_params) and must agree sample by sample on the same command sequence:
// lifecycle, arming, watchdog, clamp, allocation, status, and the force the thrusters give.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "uuv/config/driver_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/vehicle/esc_bridge_emulation.hpp"
#include "uuv/vehicle/sim_vehicle.hpp"
#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::vehicle {
namespace {

constexpr Nanos kMs = 1'000'000;
constexpr Nanos kPeriod = 10 * kMs;

/// The driver's serial backend without the port: every output becomes the $PWM sentence the
/// driver writes, fed at once to the ESC bridge emulation (the vehicle emulator's side).
class EmulatedEscBackend final : public ThrusterBackend {
 public:
  EmulatedEscBackend(const config::DriverConfig& cfg, double esc_timeout_s)
      : encoder_(cfg.curve, cfg.thrusters.size()), bridge_(bridge_params(cfg, esc_timeout_s)) {}
  const char* name() const override { return "emulated-serial"; }
  void write(const ThrusterOutput& out) override {
    char line[proto::kMaxSentence];
    const std::size_t n = encoder_.encode(out, line, sizeof line);
    ASSERT_GT(n, 0u) << "the driver's sentence fits";
    const double t_s = 1e-9 * static_cast<double>(out.t_ns);
    ASSERT_EQ(bridge_.feed(line, n, t_s), 1u) << "the bridge accepts the driver's sentence";
    esc_heave_n_ = bridge_.output(t_s).heave_n;
  }
  void close() override {}
  /// The heave force the emulated ESCs give after the last write.
  double esc_heave_n() const { return esc_heave_n_; }
  const EscBridgeEmulation& bridge() const { return bridge_; }

 private:
  static EscBridgeParams bridge_params(const config::DriverConfig& cfg, double timeout_s) {
    EscBridgeParams p;
    p.curve = cfg.curve;
    p.thrusters = cfg.thrusters;
    p.timeout_s = timeout_s;
    return p;
  }
  PwmSentenceEncoder encoder_;
  EscBridgeEmulation bridge_;
  double esc_heave_n_ = 0;
};

/// A command of the sequence: none (a gap), or a force the stack might send.
struct Step {
  std::optional<double> force_n;
  bool direct = false;  ///< past the trust boundary, as a contract unit test would feed it
};

/// Seeded: ordinary forces, forces beyond the limits (rejected by the guard; fed directly:
/// clamped by the contract), far beyond the envelope (rejected), NaN and infinity (rejected;
/// fed directly: made neutral by the contract), and gaps longer than the watchdog.
std::vector<Step> command_sequence(unsigned seed, double low_n, double high_n, std::size_t n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> inside(low_n, high_n);
  std::uniform_real_distribution<double> beyond(1.0, 1.5);
  std::uniform_int_distribution<int> kind(0, 99);
  std::uniform_int_distribution<int> gap_length(1, 12);
  std::vector<Step> seq;
  while (seq.size() < n) {
    const int k = kind(rng);
    Step s;
    if (k < 60) {
      s.force_n = inside(rng);
    } else if (k < 72) {
      s.force_n = (k % 2 == 0 ? high_n : low_n) * beyond(rng);
      s.direct = k % 3 == 0;  // the guard refuses forces beyond the limits: the clamp is behind it
    } else if (k < 76) {
      s.force_n = (k % 2 == 0 ? high_n : low_n) * 50.0;
    } else if (k < 80) {
      s.force_n = std::numeric_limits<double>::quiet_NaN();
      s.direct = k % 2 == 0;
    } else if (k < 82) {
      s.force_n = std::numeric_limits<double>::infinity();
      s.direct = true;
    } else if (k < 92) {
      const int gap = gap_length(rng);
      for (int i = 0; i < gap && seq.size() < n; ++i) seq.push_back(Step{});
      continue;
    }
    // the rest: a single missed period (k >= 92) leaves s.force_n empty
    seq.push_back(s);
  }
  return seq;
}

config::DriverConfig driver_file() {
  return config::load_driver_config(UUV_SOURCE_DIR "/configs/vehicle/driver.yaml");
}

core::VehicleParams seamor() {
  return config::load_vehicle_file(UUV_SOURCE_DIR "/configs/vehicles/seamor.yaml").params;
}

ContractTiming realtime_timing() {
  ContractTiming t;
  t.lockstep = false;
  t.period_ns = kPeriod;
  t.deadline_ns = 25 * kMs;
  t.clock = ContractClock::kWall;
  return t;
}

void expect_same_output(const ThrusterOutput& sim, const ThrusterOutput& emu, std::size_t k) {
  EXPECT_EQ(sim.mode, emu.mode) << "tick " << k;
  EXPECT_EQ(sim.armed, emu.armed) << "tick " << k;
  EXPECT_EQ(sim.neutral, emu.neutral) << "tick " << k;
  EXPECT_EQ(sim.saturated, emu.saturated) << "tick " << k;
  EXPECT_EQ(sim.command_seq, emu.command_seq) << "tick " << k;
  EXPECT_EQ(sim.thrusters, emu.thrusters) << "tick " << k;
  // Both are NaN after a non-finite command: compare the bits' meaning, not ==.
  const bool both_nan =
      std::isnan(sim.commanded_heave_force_n) && std::isnan(emu.commanded_heave_force_n);
  if (!both_nan) {
    EXPECT_EQ(sim.commanded_heave_force_n, emu.commanded_heave_force_n) << "tick " << k;
  }
  EXPECT_EQ(sim.applied_heave_force_n, emu.applied_heave_force_n) << "tick " << k;
  for (std::size_t i = 0; i < sim.thrusters; ++i) {
    EXPECT_EQ(sim.thrust_n[i], emu.thrust_n[i]) << "tick " << k << " thruster " << i;
  }
}

void expect_same_status(const stack::ThrusterStatusSample& a, const stack::ThrusterStatusSample& b,
                        std::size_t k) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns) << "tick " << k;
  EXPECT_EQ(a.seq, b.seq) << "tick " << k;
  EXPECT_EQ(a.armed, b.armed) << "tick " << k;
  EXPECT_EQ(a.neutral, b.neutral) << "tick " << k;
  EXPECT_EQ(a.saturated, b.saturated) << "tick " << k;
  EXPECT_EQ(a.applied_force_n, b.applied_force_n) << "tick " << k;
  EXPECT_EQ(a.command_seq, b.command_seq) << "tick " << k;
  const bool both_nan = std::isnan(a.commanded_force_n) && std::isnan(b.commanded_force_n);
  if (!both_nan) {
    EXPECT_EQ(a.commanded_force_n, b.commanded_force_n) << "tick " << k;
  }
}

struct Tally {
  std::size_t ticks = 0;
  std::size_t active = 0;
  std::size_t neutral_after_armed = 0;
  std::size_t saturated = 0;
  std::size_t rejected = 0;
  std::size_t statuses = 0;
  double max_force_gap_n = 0;  ///< |sim applied - emulated ESC heave|
};

/// Feeds `seq` through both interfaces built by vehicle::contract_params(`arming`) and
/// compares every tick.
Tally compare(const std::vector<Step>& seq, const ArmingOptions& arming) {
  const core::VehicleParams v = seamor();
  const config::DriverConfig drv = driver_file();
  const ContractParams p =
      contract_params(v.limits.low_n, v.limits.high_n, arming, realtime_timing(), drv.thrusters);

  SimVehicle sim(make_plant(v, std::nullopt, {}, PlantOptions{}, [](const std::string&) {}), p, v,
                 kPeriod, 1e-9 * static_cast<double>(kPeriod));
  // The ESC's own silence timeout is longer than the contract's watchdog: the contract is
  // the bound under test, the ESC only transports its neutral pulses.
  EmulatedEscBackend esc(drv, 1.0);
  ThrusterInterface emulated(p, esc, v);

  const Nanos t0 = 1'000'000'000;
  sim.thrust().start(t0);
  emulated.start(t0);
  Tally r;
  std::uint64_t cmd_seq = 0;
  for (std::size_t k = 0; k < seq.size(); ++k) {
    const Nanos t = t0 + static_cast<Nanos>(k) * kPeriod;
    if (seq[k].force_n) {
      stack::ThrustSample c;
      c.stamp_ns = t;
      c.seq = ++cmd_seq;
      c.heave_force_n = *seq[k].force_n;
      if (seq[k].direct) {
        sim.thrust().contract().on_command(c.heave_force_n, c.seq, t);
        emulated.contract().on_command(c.heave_force_n, c.seq, t);
      } else {
        const guard::Verdict a = sim.thrust().offer(c, {}, t, t);
        const guard::Verdict b = emulated.offer(c, {}, t, t);
        EXPECT_EQ(a.ok, b.ok) << "tick " << k;
        EXPECT_EQ(a.reason, b.reason) << "tick " << k;
        if (!a.ok) ++r.rejected;
      }
    }
    const SimVehicle::Tick& st = sim.tick(t, t);
    stack::ThrusterStatusSample emulated_status;
    const bool emulated_due = emulated.tick(t, t, emulated_status);
    const ThrusterOutput& so = sim.thrust().contract().output();
    const ThrusterOutput& eo = emulated.contract().output();
    expect_same_output(so, eo, k);
    EXPECT_EQ(st.status_due, emulated_due) << "tick " << k;
    if (st.status_due && emulated_due) {
      expect_same_status(st.status, emulated_status, k);
      ++r.statuses;
    }
    EXPECT_EQ(sim.thrust().contract().event(), emulated.contract().event()) << "tick " << k;
    // The force on the vehicle: the plant integrates the contract's applied force; the
    // emulated ESCs give the force of the sentence's pulses, i.e. the same force up to the
    // 1 us rounding of each pulse (half a microsecond of the curve's steepest slope).
    const double gap = std::fabs(st.heave_force_n - esc.esc_heave_n());
    r.max_force_gap_n = std::max(r.max_force_gap_n, gap);
    if (so.neutral) {
      EXPECT_EQ(st.heave_force_n, 0.0) << "tick " << k;
      EXPECT_EQ(esc.esc_heave_n(), 0.0) << "tick " << k << ": neutral pulses give no thrust";
    }
    sim.advance();
    ++r.ticks;
    if (so.mode == Lifecycle::kActive) ++r.active;
    if (so.armed && so.neutral) ++r.neutral_after_armed;
    if (so.saturated) ++r.saturated;
  }
  EXPECT_EQ(esc.bridge().counters().rejected, 0u);
  EXPECT_EQ(esc.bridge().counters().seq_gaps, 0u);
  return r;
}

/// Largest force change of one microsecond anywhere on the curve of the driver file.
double steepest_newton_per_us() {
  const ThrustCurve curve(driver_file().curve);
  double steepest = 0;
  for (double us = curve.min_pulse_us(); us < curve.max_pulse_us(); us += 1.0) {
    steepest = std::max(steepest, std::fabs(curve.force_n(us + 1.0) - curve.force_n(us)));
  }
  return steepest;
}

// GIVEN one contract from vehicle::contract_params (armed after 0.2 s, the realtime
// watchdog, the driver file's allocation table) WHEN 5 seeded sequences of 3000 commands with
// gaps, NaN, infinity and out-of-range forces go through the simulated hardware and the
// emulated serial hardware THEN every tick has the same lifecycle, output, event and status,
// and the emulated ESCs give the plant's force up to the rounding of the pulses.
TEST(VehicleInterface, SimulatedAndEmulatedHardwareAgreeSampleBySample) {
  const core::VehicleParams v = seamor();
  ArmingOptions arming;
  arming.arm = true;
  arming.arm_delay_s = 0.2;
  const double bound_n =
      static_cast<double>(driver_file().thrusters.size()) * steepest_newton_per_us();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Tally r = compare(command_sequence(seed, v.limits.low_n, v.limits.high_n, 3000), arming);
    EXPECT_EQ(r.ticks, 3000u);
    // The sequence reaches every part of the contract.
    EXPECT_GT(r.active, 1000u);
    EXPECT_GT(r.neutral_after_armed, 100u) << "gaps and non-finite commands went neutral";
    EXPECT_GT(r.saturated, 50u) << "out-of-range forces were clamped";
    EXPECT_GT(r.rejected, 20u) << "far out-of-range and non-finite forces were rejected";
    EXPECT_GT(r.statuses, 300u);
    EXPECT_LE(r.max_force_gap_n, bound_n);
  }
}

// GIVEN the arming options' defaults (no --arm) WHEN commands arrive THEN neither the
// simulated nor the emulated thrusters ever arm: both stay disarmed with neutral output.
TEST(VehicleInterface, WithoutArmNeitherHardwareArms) {
  const core::VehicleParams v = seamor();
  const ArmingOptions defaults;
  EXPECT_FALSE(defaults.arm);
  const Tally r = compare(command_sequence(7, v.limits.low_n, v.limits.high_n, 500), defaults);
  EXPECT_EQ(r.active, 0u);
  EXPECT_EQ(r.neutral_after_armed, 0u) << "never armed at all";
}

// GIVEN the one watchdog rule WHEN each consumer's timing asks THEN realtime gives deadline + 2
// periods on either clock, lockstep on simulated time one deadline, lockstep on the wall clock
// max(deadline, 1 s), and an explicit --command-watchdog wins everywhere.
TEST(VehicleInterface, OneWatchdogRule) {
  ArmingOptions a;
  ContractTiming t = realtime_timing();
  EXPECT_EQ(command_watchdog_ns(a, t), 45 * kMs);
  t.clock = ContractClock::kSimulated;
  EXPECT_EQ(command_watchdog_ns(a, t), 45 * kMs);
  t.lockstep = true;
  EXPECT_EQ(command_watchdog_ns(a, t), 25 * kMs);
  t.clock = ContractClock::kWall;
  EXPECT_EQ(command_watchdog_ns(a, t), kLockstepWallWatchdogNs);
  t.deadline_ns = 3'000 * kMs;
  EXPECT_EQ(command_watchdog_ns(a, t), 3'000 * kMs);
  a.command_watchdog_ms = 80;
  EXPECT_EQ(command_watchdog_ns(a, t), 80 * kMs);
  t.lockstep = false;
  EXPECT_EQ(command_watchdog_ns(a, t), 80 * kMs);
}

// GIVEN arming options with a non-finite or negative delay WHEN the contract is built THEN it
// is refused naming the field (the option parser refuses them first; the library too).
TEST(VehicleInterface, BadArmDelayIsRefused) {
  ArmingOptions a;
  a.arm = true;
  a.arm_delay_s = std::numeric_limits<double>::quiet_NaN();
  const ContractParams p = contract_params(-100, 100, a, realtime_timing(), {});
  EXPECT_NE(p.validate().find("arm_delay"), std::string::npos);
  a.arm_delay_s = -1;
  EXPECT_NE(contract_params(-100, 100, a, realtime_timing(), {}).validate().find("arm_delay"),
            std::string::npos);
}

}  // namespace
}  // namespace uuv::vehicle

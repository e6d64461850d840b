// uuv::vehicle::EscBridgeEmulation and PressureEmulation (the HIL emulator's devices):
// the $PWM sentences of the thruster driver's serial backend back to heave force, neutral
// on silence, rejection of bad lines; pressure sentences at the sampling rate with latency.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "uuv/vehicle/esc_bridge_emulation.hpp"
#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::vehicle {
namespace {

// The table of configs/vehicle/driver.yaml: two T200 heave thrusters, stbd reversed.
EscBridgeParams two_t200() {
  EscBridgeParams p;
  p.curve = ThrustCurveParams::t200_16v_approx();
  const ThrustCurve c(p.curve);
  p.thrusters = {{"heave_port", 0, 1.0, 1.0, c.max_reverse_n(), c.max_forward_n()},
                 {"heave_stbd", 1, -1.0, 1.0, c.max_reverse_n(), c.max_forward_n()}};
  p.timeout_s = 0.05;
  return p;
}

std::string pwm(std::uint32_t seq, std::vector<std::uint16_t> us) {
  proto::PwmFrame f;
  f.seq = seq;
  f.count = us.size();
  for (std::size_t i = 0; i < us.size(); ++i) f.pulse_us[i] = us[i];
  return proto::encode_pwm(f);
}

/// What the driver's serial backend writes for a heave force (allocation + curve).
std::string driver_sentence(const EscBridgeParams& p, double heave_n, std::uint32_t seq) {
  const Allocation a = allocate(p.thrusters, heave_n);
  ThrusterOutput o;
  o.neutral = false;
  o.thrusters = a.count;
  o.thrust_n = a.force_n;
  const auto us = pulse_widths_us(o, ThrustCurve(p.curve));
  return pwm(seq, std::vector<std::uint16_t>(us.begin(), us.begin() + a.count));
}

TEST(EscBridgeEmulation, NeutralBeforeTheFirstSentence) {
  EscBridgeEmulation esc(two_t200());
  const auto& o = esc.output(10.0);
  EXPECT_TRUE(o.neutral);
  EXPECT_FALSE(o.timed_out);
  EXPECT_EQ(o.heave_n, 0.0);
  EXPECT_EQ(o.pulse_us[0], 1500);
  EXPECT_EQ(o.pulse_us[1], 1500);
}

// Seeded property: for random heave forces inside the capacity, the force the bridge
// reconstructs from the driver's pulses equals the allocated force up to the 1 us rounding
// of each pulse (slope of the curve <= 0.16 N/us -> <= 0.08 N per thruster).
TEST(EscBridgeEmulation, InvertsAllocationAndCurve) {
  const EscBridgeParams p = two_t200();
  EscBridgeEmulation esc(p);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> heave(-79.0, 79.0);
  for (std::uint32_t k = 0; k < 2000; ++k) {
    const double f = heave(rng);
    const std::string s = driver_sentence(p, f, k);
    double seen = NAN;
    ASSERT_EQ(esc.feed(s.data(), s.size(), 0.001 * k,
                       [&](const proto::PwmFrame&, double h) { seen = h; }),
              1u);
    const Allocation a = allocate(p.thrusters, f);
    const double want = a.heave_n;
    // Inside the deadband edge a small force maps to a pulse near the edge: the table
    // gives 0..2.65 N there, so the tolerance is the larger one.
    const double tol = std::fabs(want) < 6.0 ? 2.7 : 0.2;
    ASSERT_NEAR(seen, want, tol) << "heave " << f;
    ASSERT_NEAR(esc.output(0.001 * k).heave_n, seen, 0.0);
  }
  EXPECT_EQ(esc.counters().frames, 2000u);
  EXPECT_EQ(esc.counters().seq_gaps, 0u);
  EXPECT_EQ(esc.counters().rejected, 0u);
}

TEST(EscBridgeEmulation, FullScaleDownAndUp) {
  const EscBridgeParams p = two_t200();
  const ThrustCurve c(p.curve);
  EscBridgeEmulation esc(p);
  // port forward (pushes down), stbd reverse (mounted reversed: pushes down too)
  const std::string down = pwm(1, {1900, 1100});
  esc.feed(down.data(), down.size(), 0.0);
  EXPECT_NEAR(esc.output(0.0).heave_n, c.max_forward_n() - c.max_reverse_n(), 1e-9);
  EXPECT_FALSE(esc.output(0.0).neutral);
  const std::string up = pwm(2, {1100, 1900});
  esc.feed(up.data(), up.size(), 0.01);
  EXPECT_NEAR(esc.output(0.01).heave_n, c.max_reverse_n() - c.max_forward_n(), 1e-9);
}

TEST(EscBridgeEmulation, NeutralOnSilenceAfterTheTimeout) {
  EscBridgeEmulation esc(two_t200());  // timeout 50 ms
  const std::string s = pwm(7, {1700, 1300});
  esc.feed(s.data(), s.size(), 1.0);
  EXPECT_FALSE(esc.output(1.049).neutral);  // within the timeout: still driving
  const auto& o = esc.output(1.0501);
  EXPECT_TRUE(o.neutral);
  EXPECT_TRUE(o.timed_out);
  EXPECT_EQ(o.heave_n, 0.0);
  EXPECT_EQ(o.pulse_us[0], 1500);
  EXPECT_EQ(esc.counters().timeouts, 1u);
  esc.output(5.0);
  EXPECT_EQ(esc.counters().timeouts, 1u);  // one transition
  // The next valid sentence drives again.
  const std::string s2 = pwm(8, {1700, 1300});
  esc.feed(s2.data(), s2.size(), 6.0);
  EXPECT_FALSE(esc.output(6.0).neutral);
  EXPECT_GT(esc.output(6.0).heave_n, 0.0);
}

TEST(EscBridgeEmulation, BadLinesAreRejectedAndDoNotRefreshTheTimeout) {
  EscBridgeEmulation esc(two_t200());
  const std::string good = pwm(1, {1700, 1300});
  esc.feed(good.data(), good.size(), 0.0);
  std::string bad_sum = pwm(2, {1700, 1300});
  bad_sum[bad_sum.size() - 2] = bad_sum[bad_sum.size() - 2] == '0' ? '1' : '0';
  const std::string three = pwm(3, {1700, 1300, 1500});                 // wrong channel count
  const std::string range = pwm(4, {2500, 1300});                       // outside the curve
  const std::string prs = proto::encode_pressure({1, 101325.0, 10.0});  // other sentence
  for (const std::string& l : {bad_sum, three, range, prs}) esc.feed(l.data(), l.size(), 0.04);
  EXPECT_EQ(esc.counters().rejected, 4u);
  EXPECT_EQ(esc.counters().frames, 1u);
  EXPECT_TRUE(esc.output(0.06).timed_out);  // 60 ms after the last VALID sentence
}

TEST(EscBridgeEmulation, SplitSentencesAndSeqGaps) {
  EscBridgeEmulation esc(two_t200());
  const std::string a = pwm(10, {1600, 1400}) + pwm(12, {1600, 1400});
  EXPECT_EQ(esc.feed(a.data(), 5, 0.0), 0u);  // partial line
  EXPECT_EQ(esc.feed(a.data() + 5, a.size() - 5, 0.001), 2u);
  EXPECT_EQ(esc.counters().seq_gaps, 1u);
}

TEST(EscBridgeParams, ValidateNamesTheField) {
  EscBridgeParams p = two_t200();
  p.timeout_s = 0;
  EXPECT_NE(p.validate().find("timeout"), std::string::npos);
  EXPECT_THROW(EscBridgeEmulation{p}, std::invalid_argument);
  p = two_t200();
  p.thrusters.clear();
  EXPECT_NE(p.validate().find("thrusters"), std::string::npos);
  p = two_t200();
  p.curve.points.clear();
  EXPECT_NE(p.validate().find("thrust_curve"), std::string::npos);
}

TEST(PressureEmulation, SamplesAtTheRateWithLatencyAndInterpolates) {
  PressureEmulationParams p;
  p.rate_hz = 50.0;  // every 20 ms
  p.latency_s = 0.03;
  PressureEmulation prs(p, {});
  // Truth: z = t (1 m/s) at 1 ms steps for 1 s.
  std::vector<proto::PressureReading> out;
  std::vector<double> released_at;
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.001 * k;
    prs.on_truth(t, t);
    prs.release(t, [&](const proto::PressureReading& r) {
      out.push_back(r);
      released_at.push_back(t);
    });
  }
  EXPECT_EQ(prs.samples(), 51u);  // tau = 0, 0.02, ..., 1.0
  ASSERT_EQ(out.size(), 49u);     // released by t = 1.0: tau <= 0.97
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double tau = 0.02 * static_cast<double>(i);
    EXPECT_EQ(out[i].t_ms, static_cast<std::uint32_t>(std::lround(tau * 1e3)));
    EXPECT_NEAR(depth_from_pressure(p.fluid, out[i].pressure_pa), tau, 1e-9);
    EXPECT_NEAR(released_at[i], tau + 0.03, 1e-9);
    EXPECT_EQ(out[i].temp_c, 12.0);
  }
}

TEST(PressureEmulation, MeasurementModelIsApplied) {
  PressureEmulationParams p;
  p.rate_hz = 10.0;
  PressureEmulation prs(p, [](double z) { return std::round(z * 100.0) / 100.0 + 0.5; });
  prs.on_truth(0.0, 1.234);
  double got = NAN;
  prs.release(0.0, [&](const proto::PressureReading& r) {
    got = depth_from_pressure(p.fluid, r.pressure_pa);
  });
  EXPECT_NEAR(got, 1.73, 1e-9);
}

TEST(PressureEmulationParams, ValidateNamesTheField) {
  PressureEmulationParams p;
  p.rate_hz = 0;
  EXPECT_NE(p.validate().find("rate"), std::string::npos);
  p = {};
  p.latency_s = -1;
  EXPECT_NE(p.validate().find("latency"), std::string::npos);
  p = {};
  p.fluid.density_kg_m3 = 0;
  EXPECT_NE(p.validate().find("density"), std::string::npos);
  EXPECT_THROW(PressureEmulation(p, {}), std::invalid_argument);
}

}  // namespace
}  // namespace uuv::vehicle

// The estimator on synthetic dives: the true plant (uuv::core::DepthPlant) seen through the
// Bar30-class sensor model and the depth-sensor service's DepthFilter.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "ident_fixtures.hpp"
#include "uuv/ident/commissioning.hpp"

namespace uuv::ident {
namespace {

using namespace uuv::ident::testing;

class IdentVehicle : public ::testing::TestWithParam<std::string> {};

TEST_P(IdentVehicle, IdentifyMissionWithSensorModelMeetsTheAcceptance) {
  const core::VehicleParams v = vehicle(GetParam());
  const Dive d = identify_dive(v, SensorModel{});
  ASSERT_TRUE(d.ok) << d.error;
  const Estimate e = estimate(to_record(d), wrong_guess(v.model));
  std::printf(
      "%s: a %.3f [%.3f, %.3f] b %.3f [%.3f, %.3f] N %.3f [%.3f, %.3f] rmse %.2f mm cond %.3g, %zu "
      "samples %zu windows %d it\n",
      GetParam().c_str(), e.model.a_kg, e.a_ci.lo, e.a_ci.hi, e.model.b_kg_per_m, e.b_ci.lo,
      e.b_ci.hi, e.model.N_n, e.N_ci.lo, e.N_ci.hi, 1e3 * e.fit_rmse_m,
      e.excitation.condition_number, e.samples, e.windows, e.iterations);
  EXPECT_TRUE(within_acceptance(e, v.model));
  EXPECT_LT(e.fit_rmse_m, 0.005);  // a few mm: the sensor noise after the filter
  EXPECT_LT(e.excitation.condition_number, 1e3);
  // The bounds for the controller and the checks of the vehicle's own thrust design.
  const core::UncertaintyBounds b = derive_bounds(e);
  EXPECT_GE(b.delta_a_kg, 0.05 * e.model.a_kg);
  EXPECT_GE(b.delta_b_kg_per_m, 0.05 * e.model.b_kg_per_m);
  EXPECT_GE(b.D_n, 0.5);
  core::VehicleParams out = v;
  out.model = e.model;
  out.uncertainty = b;
  const CheckResult c = check_vehicle(out);
  EXPECT_TRUE(c.flyable) << (c.errors.empty() ? "" : c.errors.front());
  for (const auto& w : c.warnings) std::printf("  warning: %s\n", w.c_str());
  std::printf(
      "  bounds: delta_a %.3f delta_b %.3f delta_N %.4f D %.3f (local missed force %.3f N)\n",
      b.delta_a_kg, b.delta_b_kg_per_m, b.delta_N_n, b.D_n, e.local_force_max_n);
}

TEST_P(IdentVehicle, PerfectDepthGivesTheExactModel) {
  // Without the sensor the only error is the integration: the estimator is unbiased.
  const core::VehicleParams v = vehicle(GetParam());
  const Dive d = fly_mission(v, Truth{v.model, {}, v.limits}, identify_legs());
  ASSERT_TRUE(d.ok) << d.error;
  EstimatorOptions perfect;
  perfect.path.reset();  // the record is the truth: no measurement path to correct
  const Estimate e = estimate(to_record(d), wrong_guess(v.model), perfect);
  ASSERT_TRUE(e.ok) << e.reason;
  EXPECT_NEAR(e.model.a_kg, v.model.a_kg, 1e-4 * v.model.a_kg);
  EXPECT_NEAR(e.model.b_kg_per_m, v.model.b_kg_per_m, 1e-4 * v.model.b_kg_per_m);
  EXPECT_NEAR(e.model.N_n, v.model.N_n, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(PublishedVehicles, IdentVehicle, ::testing::ValuesIn(vehicle_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// Seeded randomized property: over noise seeds, noise levels 1-3 mm and rates 50-100 Hz,
// every vehicle's estimate meets the acceptance (bounds and interval coverage).
TEST(IdentProperty, RandomNoiseSeedsRatesAndLevels) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> sigma(0.001, 0.003), rate(50.0, 100.0);
  int runs = 0;
  for (const auto& name : vehicle_names()) {
    const core::VehicleParams v = vehicle(name);
    for (int i = 0; i < 4; ++i) {
      SensorModel s;
      s.seed = rng();
      s.noise_sigma_m = sigma(rng);
      s.rate_hz = rate(rng);
      const Dive d = identify_dive(v, s);
      ASSERT_TRUE(d.ok) << name << ": " << d.error;
      const Estimate e = estimate(to_record(d), wrong_guess(v.model));
      EXPECT_TRUE(within_acceptance(e, v.model))
          << name << " seed " << s.seed << " sigma " << s.noise_sigma_m << " rate " << s.rate_hz;
      ++runs;
    }
  }
  EXPECT_EQ(runs, 12);
}

TEST(IdentRefusal, HoldOnlyRecordIsRefusedWithTheReason) {
  const core::VehicleParams v = vehicle("seamor");
  DiveOptions o;
  o.sensor = SensorModel{};
  o.start_depth_m = 5.0;
  Leg hold;
  hold.depth_m = 5.0;
  hold.hold_s = 60.0;
  hold.timeout_s = 100.0;
  const Dive d = fly_mission(v, Truth{v.model, {}, v.limits}, {hold}, o);
  ASSERT_TRUE(d.ok) << d.error;
  const Estimate e = estimate(to_record(d), v.model);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.reason.find("does not excite"), std::string::npos) << e.reason;
  EXPECT_NE(e.reason.find("b not identifiable"), std::string::npos) << e.reason;
  EXPECT_GT(e.excitation.condition_number, 1e4);
}

TEST(IdentRefusal, SlowDescentOnlyCannotSeparateTheParameters) {
  // One constant-speed descent: the force balance b v^2 + N = u has one equation for two
  // unknowns, and no acceleration after the start.
  const core::VehicleParams v = vehicle("seamor");
  const double u = v.model.N_n + v.model.b_kg_per_m * 0.3 * 0.3;
  DiveOptions o;
  o.sensor = SensorModel{};
  const Dive d = fly_profile(
      Truth{v.model, {}, v.limits}, [&](double t) { return t < 0 ? 0.0 : u; }, 60.0, o);
  const Estimate e = estimate(to_record(d), v.model);
  EXPECT_FALSE(e.ok);
  EXPECT_FALSE(e.reason.empty());
}

TEST(IdentRefusal, TooShortAndMalformedRecords) {
  DiveRecord r;
  EXPECT_FALSE(estimate(r, core::DepthModel{}).ok);
  r.t_s = {0.0, 0.01, 0.005};
  r.depth_m = {0, 0, 0};
  r.force_t_s = {0};
  r.force_n = {1};
  const Estimate e = estimate(r, core::DepthModel{});
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.reason.find("time does not increase"), std::string::npos) << e.reason;
  const core::VehicleParams v = vehicle("seamor");
  const Dive d = fly_mission(v, Truth{v.model, {}, v.limits}, {identify_legs().front()});
  DiveRecord shortr = to_record(d);
  shortr.t_s.resize(150);
  shortr.depth_m.resize(150);
  shortr.velocity_mps.resize(150);
  const Estimate es = estimate(shortr, v.model);
  EXPECT_FALSE(es.ok);
  EXPECT_NE(es.reason.find("too little data"), std::string::npos) << es.reason;
}

TEST(IdentOpenLoop, RelayForceStepsIdentifyToo) {
  // What open-loop thrust legs would give (they need mission/sequencer support): force steps
  // around the hover thrust.
  const core::VehicleParams v = vehicle("bluerov2");
  DiveOptions o;
  o.sensor = SensorModel{};
  o.start_depth_m = 5.0;
  const double N = v.model.N_n;
  auto relay = [&](double t) {
    const int k = static_cast<int>(t / 4.0);
    static const double steps[] = {N, N + 20, N - 20, N + 10, N - 10, N + 30, N - 30, N};
    return steps[k % 8];
  };
  const Dive d = fly_profile(Truth{v.model, {}, v.limits}, relay, 64.0, o);
  const Estimate e = estimate(to_record(d), wrong_guess(v.model));
  EXPECT_TRUE(within_acceptance(e, v.model));
}

TEST(IdentBounds, RuleAndChecks) {
  Estimate e;
  e.ok = true;
  e.model = core::DepthModel{89.0, 52.0, 6.0};
  e.a_ci = {88.0, 90.0};
  e.b_ci = {51.0, 53.0};
  e.N_ci = {5.9, 6.1};
  e.window_force_n = {0.5, -2.0};
  e.trace.force_n = {50.0, -40.0};
  const core::UncertaintyBounds b = derive_bounds(e);
  EXPECT_DOUBLE_EQ(b.delta_a_kg, std::max(2.0, 0.05 * 89.0));
  EXPECT_DOUBLE_EQ(b.delta_b_kg_per_m, std::max(2.0, 0.05 * 52.0));
  EXPECT_NEAR(b.delta_N_n, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(b.D_n, 3.0);  // 1.5 x max |window force|

  core::VehicleParams v = vehicle("seamor");
  v.model.N_n = -1.0;  // heavy vehicle: EST impossible
  CheckResult c = check_vehicle(v);
  EXPECT_FALSE(c.flyable);
  ASSERT_FALSE(c.errors.empty());
  EXPECT_NE(c.errors.front().find("EST needs N > 0"), std::string::npos) << c.errors.front();

  v = vehicle("seamor");
  v.model.N_n = 60.0;  // u2 = 58 < N
  c = check_vehicle(v);
  EXPECT_FALSE(c.flyable);
  bool named = false;
  for (const auto& m : c.errors) named |= m.find("thrust.time_optimal.u2") != std::string::npos;
  EXPECT_TRUE(named);

  v = vehicle("seamor");
  v.limits = {-46.0, 59.0};  // the margins of Ch. 5.2 no longer fit
  c = check_vehicle(v);
  EXPECT_TRUE(c.flyable);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("exceeds thrust.limits.high"), std::string::npos)
      << c.warnings.front();
}

}  // namespace
}  // namespace uuv::ident

namespace uuv::ident {
namespace {
using namespace uuv::ident::testing;

// The seed's disturbance d = D sin(2t + pi) (Sec. 6.5.3) with D = 2 N, and the 20 %
// parameter variation switched off: a zero-mean disturbance the model does not have, which
// the closed loop fights (so the force is correlated with it: the classic closed-loop bias
// of an output-error fit). The point estimates still meet the 5 % / 0.3 N bounds and the
// derived D covers most of the disturbance's amplitude; the 95 % intervals are NOT claimed
// to cover the truth here (measured: BlueROV2 a +1.4 % outside its interval) — a known
// limitation, see the report.
TEST(IdentDisturbance, SeedSinusoidalDisturbance) {
  for (const auto& name : vehicle_names()) {
    const core::VehicleParams v = vehicle(name);
    core::PlantVariation var;
    var.disturbance_n = 2.0;
    DiveOptions o;
    o.sensor = SensorModel{};
    const Dive d = fly_mission(v, Truth{v.model, var, v.limits}, identify_legs(), o);
    ASSERT_TRUE(d.ok) << name << ": " << d.error;
    const Estimate e = estimate(to_record(d), wrong_guess(v.model));
    std::printf(
        "%s + 2 N sin(2t): a %.3f [%.3f, %.3f] b %.3f [%.3f, %.3f] N %.3f [%.3f, %.3f] rmse %.2f "
        "mm D %.2f\n",
        name.c_str(), e.model.a_kg, e.a_ci.lo, e.a_ci.hi, e.model.b_kg_per_m, e.b_ci.lo, e.b_ci.hi,
        e.model.N_n, e.N_ci.lo, e.N_ci.hi, 1e3 * e.fit_rmse_m, derive_bounds(e).D_n);
    ASSERT_TRUE(e.ok) << name << ": " << e.reason;
    EXPECT_NEAR(e.model.a_kg, v.model.a_kg, 0.05 * v.model.a_kg) << name;
    EXPECT_NEAR(e.model.b_kg_per_m, v.model.b_kg_per_m, 0.05 * v.model.b_kg_per_m) << name;
    EXPECT_NEAR(e.model.N_n, v.model.N_n, std::max(0.3, 0.1 * v.model.N_n)) << name;
    EXPECT_GE(derive_bounds(e).D_n, 0.75 * var.disturbance_n) << name;
  }
}

}  // namespace
}  // namespace uuv::ident

namespace uuv::ident {
namespace {
using namespace uuv::ident::testing;

// The commissioning case: the controller and generator believe the Seamor file while the
// plant is another vehicle. The wrong model makes the loop ring (with the sensor and filter
// it never comes "to rest" within 5 cm), so the mission stops at a leg timeout — and the
// recording up to there still identifies the true vehicle.
TEST(IdentWrongGuess, SeamorFileFlyingOtherVehiclesStillIdentifiesThem) {
  const core::VehicleParams guess = vehicle("seamor");
  for (const char* name : {"bluerov2", "bluerov2_heavy"}) {
    const core::VehicleParams truth = vehicle(name);
    DiveOptions o;
    o.sensor = SensorModel{};
    const Dive d = fly_mission(guess, Truth{truth.model, {}, truth.limits}, identify_legs(), o);
    std::printf("%s flown with the Seamor file: %s, %.1f s recorded\n", name,
                d.ok ? "mission completed" : d.error.c_str(), d.samples.back().t_s);
    const Estimate e = estimate(to_record(d), guess.model);
    std::printf("  a %.3f [%.3f, %.3f] b %.3f [%.3f, %.3f] N %.3f [%.3f, %.3f]\n", e.model.a_kg,
                e.a_ci.lo, e.a_ci.hi, e.model.b_kg_per_m, e.b_ci.lo, e.b_ci.hi, e.model.N_n,
                e.N_ci.lo, e.N_ci.hi);
    EXPECT_TRUE(within_acceptance(e, truth.model)) << name;
  }
}

}  // namespace
}  // namespace uuv::ident

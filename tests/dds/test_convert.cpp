// GIVEN uuv::stack samples WHEN converted to the generated messages (and through CDR) and back
// THEN every field is preserved.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/topics.hpp"
#include "uuv/stack/controller_core.hpp"
#include "uuv/stack/trajectory_generator.hpp"

namespace uuv::dds {
namespace {

// Serializes with the generated PubSubType and deserializes into a fresh message.
template <class Msg>
Msg cdr_round_trip(const Msg& in) {
  typename TopicTraits<Msg>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&in), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(DdsConvert, GoalRoundTrip) {
  stack::Goal s;
  s.stamp_ns = 1'234'567'890'123;
  s.seq = 42;
  s.id = 7;
  s.depth_m = 12.5;
  s.kind = stack::GoalKind::TimedArrival;
  s.arrival_time_s = 60.0;
  const msg::DepthGoal wire = to_msg(s, "uuv-01");
  EXPECT_EQ(wire.goal_id(), 7u);
  EXPECT_EQ(wire.mode(), msg::TIMED_ARRIVAL);
  for (const auto& m : {wire, cdr_round_trip(wire)}) {
    EXPECT_EQ(vehicle_of(m), "uuv-01");
    const stack::Goal r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.id, s.id);
    EXPECT_EQ(r.depth_m, s.depth_m);
    EXPECT_EQ(r.kind, s.kind);
    EXPECT_EQ(r.arrival_time_s, s.arrival_time_s);
  }
}

TEST(DdsConvert, GoalStatusRoundTrip) {
  stack::GoalStatusUpdate s;
  s.stamp_ns = -5;  // stamps are signed: a sim clock may start anywhere
  s.seq = 3;
  s.goal_id = 7;
  s.state = stack::GoalState::Rejected;
  s.reason = std::string(256, 'r');  // the maximum length survives
  s.target_depth_m = 30.0;
  s.kind = stack::GoalKind::EnergySaving;
  s.plan_start_ns = 100'250'000'000;
  s.planned_arrival_ns = 160'500'000'001;
  const msg::GoalStatus wire = to_msg(s, "uuv-01");
  // On the wire: absolute seconds on the planner clock.
  EXPECT_DOUBLE_EQ(wire.plan_start_s(), 100.25);
  EXPECT_DOUBLE_EQ(wire.planned_arrival_s(), 160.500000001);
  for (const auto& m : {wire, cdr_round_trip(wire)}) {
    EXPECT_EQ(vehicle_of(m), "uuv-01");
    const stack::GoalStatusUpdate r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.goal_id, s.goal_id);
    EXPECT_EQ(r.state, s.state);
    EXPECT_EQ(r.reason, s.reason);
    EXPECT_EQ(r.target_depth_m, s.target_depth_m);
    EXPECT_EQ(r.kind, s.kind);
    EXPECT_EQ(r.plan_start_ns, s.plan_start_ns);  // exact to the ns at these magnitudes
    EXPECT_EQ(r.planned_arrival_ns, s.planned_arrival_ns);
  }
}

TEST(DdsConvert, GoalStatusPlanTimesAtWallClockMagnitude) {
  // GIVEN realtime-mode (Unix epoch) plan times THEN the seconds-as-double wire field keeps
  // them to well under a microsecond.
  stack::GoalStatusUpdate s;
  s.plan_start_ns = 1'700'000'000'123'456'789;
  s.planned_arrival_ns = s.plan_start_ns + 42'000'000'000;
  const stack::GoalStatusUpdate r = from_msg(cdr_round_trip(to_msg(s, "uuv-01")));
  EXPECT_NEAR(static_cast<double>(r.plan_start_ns - s.plan_start_ns), 0.0, 250.0);
  EXPECT_NEAR(static_cast<double>(r.planned_arrival_ns - s.planned_arrival_ns), 0.0, 250.0);
}

TEST(DdsConvert, NonFiniteWirePlanTimesMapToZero) {
  msg::GoalStatus m;
  m.plan_start_s(std::numeric_limits<double>::quiet_NaN());
  m.planned_arrival_s(1e300);
  const stack::GoalStatusUpdate r = from_msg(m);
  EXPECT_EQ(r.plan_start_ns, 0);
  EXPECT_EQ(r.planned_arrival_ns, 0);
}

TEST(DdsConvert, ReasonLongerThanTheLimitIsTruncated) {
  stack::GoalStatusUpdate s;
  s.reason = std::string(kMaxReasonLength, 'a') + "overflow";
  const stack::GoalStatusUpdate r = from_msg(cdr_round_trip(to_msg(s, "uuv-01")));
  EXPECT_EQ(r.reason, std::string(kMaxReasonLength, 'a'));
}

TEST(DdsConvert, SetpointRoundTrip) {
  stack::SetpointSample s;
  s.stamp_ns = 10;
  s.seq = 11;
  s.goal_id = 12;
  s.sp.segment = 2;
  s.sp.depth_m = 5.5;
  s.sp.velocity_mps = -0.25;
  s.sp.accel_mps2 = 0.01;
  s.sp.thrust_n = -17.5;
  s.valid_until_ns = 20;
  const msg::DepthSetpoint wire = to_msg(s, "a");
  EXPECT_EQ(wire.segment_index(), 2u);
  EXPECT_EQ(wire.thrust_ff_n(), -17.5);
  for (const auto& m : {wire, cdr_round_trip(wire)}) {
    EXPECT_EQ(vehicle_of(m), "a");
    const stack::SetpointSample r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.goal_id, s.goal_id);
    EXPECT_EQ(r.sp.segment, s.sp.segment);
    EXPECT_EQ(r.sp.depth_m, s.sp.depth_m);
    EXPECT_EQ(r.sp.velocity_mps, s.sp.velocity_mps);
    EXPECT_EQ(r.sp.accel_mps2, s.sp.accel_mps2);
    EXPECT_EQ(r.sp.thrust_n, s.sp.thrust_n);
    EXPECT_EQ(r.valid_until_ns, s.valid_until_ns);
  }
}

TEST(DdsConvert, SetpointSegmentOutOfRangeIsClamped) {
  stack::SetpointSample s;
  s.sp.segment = -1;
  EXPECT_EQ(to_msg(s, "a").segment_index(), 0u);
  msg::DepthSetpoint m;
  m.segment_index(std::numeric_limits<std::uint32_t>::max());
  EXPECT_EQ(from_msg(m).sp.segment, std::numeric_limits<int>::max());
}

namespace {
stack::PlanMessage random_plan(std::mt19937_64& rng, const core::VehicleParams& v) {
  std::uniform_real_distribution<double> depth(0.0, 40.0);
  std::uniform_real_distribution<double> speed(-1.5, 1.5);
  stack::PlanMessage m;
  m.stamp_ns = static_cast<stack::Nanos>(rng() % 1'000'000'000'000);
  m.seq = rng() % 1000 + 1;
  m.plan_id = static_cast<std::uint32_t>(rng() % 100 + 1);
  m.decided_at_ns = static_cast<stack::Nanos>(rng() % 1'000'000'000'000);
  m.final_through_ns = m.decided_at_ns + 100'000'000;
  m.piece_count = 1 + static_cast<int>(rng() % 2);
  for (int i = 0; i < m.piece_count; ++i) {
    stack::PlanPiece& p = m.pieces[static_cast<std::size_t>(i)];
    p.start_ns = m.decided_at_ns + i * 10'000'000;
    p.goal_id = static_cast<std::uint32_t>(rng() % 50 + 1);
    core::TrajectoryOptions o = v.trajectory;
    o.continuity = rng() % 2 == 0 ? core::Continuity::Paper : core::Continuity::Smooth;
    const core::ForcePair& f = rng() % 2 == 0 ? v.time_optimal : v.energy_saving;
    EXPECT_EQ(
        core::DepthPlan::compute(v.model, f, o, {0.0, depth(rng), speed(rng)}, depth(rng), p.plan),
        core::PlanError::Ok);
  }
  return m;
}
}  // namespace

// GIVEN seeded random plans (both continuities, both force pairs, any start velocity) WHEN
// sent as msg::DepthPlan through CDR and rebuilt THEN the controller's reference evaluates
// bit-identically to uuv::core evaluating the generator's plan, at 200 random times each.
TEST(DdsConvert, PlanRoundTripEvaluatesBitIdentically) {
  core::VehicleParams v;
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const stack::PlanMessage sent = random_plan(rng, v);
    const msg::DepthPlan wire = cdr_round_trip(to_msg(sent, "uuv-01"));
    EXPECT_EQ(vehicle_of(wire), "uuv-01");
    stack::PlanMessage got;
    ASSERT_EQ(plan_from_msg(wire, got), "") << "trial " << trial;
    EXPECT_EQ(got.stamp_ns, sent.stamp_ns);
    EXPECT_EQ(got.seq, sent.seq);
    EXPECT_EQ(got.plan_id, sent.plan_id);
    EXPECT_EQ(got.decided_at_ns, sent.decided_at_ns);
    EXPECT_EQ(got.final_through_ns, sent.final_through_ns);
    ASSERT_EQ(got.piece_count, sent.piece_count);
    for (int i = 0; i < sent.piece_count; ++i) {
      const stack::PlanPiece& a = sent.pieces[static_cast<std::size_t>(i)];
      const stack::PlanPiece& b = got.pieces[static_cast<std::size_t>(i)];
      EXPECT_EQ(b.start_ns, a.start_ns);
      EXPECT_EQ(b.goal_id, a.goal_id);
      EXPECT_EQ(b.plan.end_time(), a.plan.end_time());
      EXPECT_EQ(b.plan.target(), a.plan.target());
      std::uniform_real_distribution<double> when(-1.0, a.plan.end_time() + 5.0);
      for (int k = 0; k < 200; ++k) {
        const double t = when(rng);
        const core::Setpoint x = a.plan.evaluate(t);
        const core::Setpoint y = b.plan.evaluate(t);
        ASSERT_EQ(x.depth_m, y.depth_m) << "trial " << trial << " t " << t;
        ASSERT_EQ(x.velocity_mps, y.velocity_mps);
        ASSERT_EQ(x.accel_mps2, y.accel_mps2);
        ASSERT_EQ(x.thrust_n, y.thrust_n);
        ASSERT_EQ(x.segment, y.segment);
      }
    }
  }
}

// GIVEN a generator's decision WHEN the controller gets it over the wire THEN its command's
// reference at any state stamp is the generator's own reference there, bit for bit.
TEST(DdsConvert, TheControllerTracksTheGeneratorsReferenceExactly) {
  core::VehicleParams v;
  stack::TrajectoryGeneratorCore gen(v, stack::TrajectoryGeneratorCore::Options{});
  stack::ControllerCore ctl(v);
  std::vector<stack::GoalStatusUpdate> st;
  gen.on_goal(stack::Goal{1, 6.0, stack::GoalKind::EnergySaving, 0, 0}, nullptr);
  stack::StateSample s;
  gen.on_state(s, st);
  stack::PlanMessage got;
  ASSERT_EQ(plan_from_msg(cdr_round_trip(to_msg(gen.plan_message(), "v")), got), "");
  ctl.on_plan(got);
  for (stack::Nanos t = 0; t < 30'000'000'000; t += 10'000'000) {
    s.stamp_ns = t;
    const core::Setpoint want = gen.reference(t);
    const core::Setpoint have = ctl.on_state(s).desired;
    ASSERT_EQ(have.depth_m, want.depth_m) << t;
    ASSERT_EQ(have.velocity_mps, want.velocity_mps);
    ASSERT_EQ(have.thrust_n, want.thrust_n);
  }
}

// GIVEN malformed plans WHEN read THEN each is refused with a reason naming what is wrong.
TEST(DdsConvert, AMalformedPlanIsRefusedWithItsReason) {
  core::VehicleParams v;
  std::mt19937_64 rng(11);
  const msg::DepthPlan good = to_msg(random_plan(rng, v), "v");
  stack::PlanMessage out;
  ASSERT_EQ(plan_from_msg(good, out), "");
  auto refused = [&](msg::DepthPlan m, const std::string& what) {
    stack::PlanMessage p;
    const std::string why = plan_from_msg(m, p);
    EXPECT_NE(why.find(what), std::string::npos) << "got '" << why << "', want '" << what << "'";
  };
  msg::DepthPlan m = good;
  m.version(2);
  refused(m, "version 2");
  m = good;
  m.pieces().clear();
  refused(m, "pieces: 1 or 2");
  m = good;
  m.pieces().push_back(m.pieces()[0]);
  m.pieces().push_back(m.pieces()[0]);
  m.pieces().resize(3);
  refused(m, "pieces: 1 or 2");
  m = good;
  m.pieces()[0].arcs()[0].t_end_s(std::nan(""));
  refused(m, "pieces[0]: arcs");
  m = good;
  m.pieces()[0].arcs().back().kind(msg::ARC_CRUISE);
  refused(m, "no final hold");
  m = good;
  m.pieces()[0].arcs()[0].kind(static_cast<msg::PlanArcKind>(9));
  refused(m, "kind: unknown");
  m = good;
  m.pieces()[0].a_over_b_m(-1.0);
  refused(m, "pieces[0]: arcs");
  m = good;
  m.pieces()[0].arcs()[0].sign(0.5);
  refused(m, "pieces[0]: arcs");
}

TEST(DdsConvert, StateRoundTrip) {
  stack::StateSample s;
  const std::string id(32, 'v');  // the maximum key length survives
  s.stamp_ns = 99;
  s.seq = 100;
  s.step_k = 101;
  s.depth_m = 3.0;
  s.velocity_mps = 0.5;
  s.accel_mps2 = -0.125;
  s.has_six_dof = true;
  s.pose_m_rad = {1, 2, 3, 0.1, 0.2, 0.3};
  s.twist_mps_rps = {4, 5, 6, 0.4, 0.5, 0.6};
  for (const auto& m : {to_msg(s, id), cdr_round_trip(to_msg(s, id))}) {
    EXPECT_EQ(vehicle_of(m), id);
    const stack::StateSample r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.step_k, s.step_k);
    EXPECT_EQ(r.depth_m, s.depth_m);
    EXPECT_EQ(r.velocity_mps, s.velocity_mps);
    EXPECT_EQ(r.accel_mps2, s.accel_mps2);
    EXPECT_EQ(r.has_six_dof, s.has_six_dof);
    EXPECT_EQ(r.pose_m_rad, s.pose_m_rad);
    EXPECT_EQ(r.twist_mps_rps, s.twist_mps_rps);
  }
}

TEST(DdsConvert, VehicleIdLongerThanTheKeyIsTruncated) {
  const std::string id = std::string(kMaxVehicleIdLength, 'v') + "w";
  EXPECT_EQ(vehicle_of(cdr_round_trip(to_msg(stack::StateSample{}, id))),
            std::string(kMaxVehicleIdLength, 'v'));
}

TEST(DdsConvert, ThrustRoundTrip) {
  stack::ThrustSample s;
  s.stamp_ns = 1;
  s.seq = 2;
  s.heave_force_n = 35.75;
  s.mode = stack::ControlMode::FailsafeNoSetpoint;
  s.s_mps = -0.05;
  s.state_seq = 3;
  s.state_step_k = 4;
  s.state_stamp_ns = 5;
  s.setpoint_seq = 6;
  for (const auto& m : {to_msg(s, "uuv-02"), cdr_round_trip(to_msg(s, "uuv-02"))}) {
    EXPECT_EQ(vehicle_of(m), "uuv-02");
    const stack::ThrustSample r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.heave_force_n, s.heave_force_n);
    EXPECT_EQ(r.mode, s.mode);
    EXPECT_EQ(r.s_mps, s.s_mps);
    EXPECT_EQ(r.state_seq, s.state_seq);
    EXPECT_EQ(r.state_step_k, s.state_step_k);
    EXPECT_EQ(r.state_stamp_ns, s.state_stamp_ns);
    EXPECT_EQ(r.setpoint_seq, s.setpoint_seq);
  }
}

TEST(DdsConvert, ThrusterStatusRoundTrip) {
  stack::ThrusterStatusSample s;
  s.stamp_ns = 7;
  s.seq = 8;
  s.armed = true;
  s.neutral = false;
  s.saturated = true;
  s.commanded_force_n = 120.0;
  s.applied_force_n = 100.0;
  s.command_seq = 9;
  for (const auto& m : {to_msg(s, "uuv-02"), cdr_round_trip(to_msg(s, "uuv-02"))}) {
    EXPECT_EQ(vehicle_of(m), "uuv-02");
    const stack::ThrusterStatusSample r = from_msg(m);
    EXPECT_EQ(r.stamp_ns, s.stamp_ns);
    EXPECT_EQ(r.seq, s.seq);
    EXPECT_EQ(r.armed, s.armed);
    EXPECT_EQ(r.neutral, s.neutral);
    EXPECT_EQ(r.saturated, s.saturated);
    EXPECT_EQ(r.commanded_force_n, s.commanded_force_n);
    EXPECT_EQ(r.applied_force_n, s.applied_force_n);
    EXPECT_EQ(r.command_seq, s.command_seq);
  }
}

TEST(DdsConvert, EveryEnumValueRoundTrips) {
  using stack::ControlMode;
  using stack::GoalKind;
  using stack::GoalState;
  for (auto k : {GoalKind::TimeOptimal, GoalKind::EnergySaving, GoalKind::TimedArrival}) {
    EXPECT_EQ(from_msg(to_msg(k)), k);
  }
  for (auto s : {GoalState::Accepted, GoalState::Rejected, GoalState::Active, GoalState::Reached,
                 GoalState::Aborted}) {
    EXPECT_EQ(from_msg(to_msg(s)), s);
  }
  for (auto c : {ControlMode::Idle, ControlMode::Tracking, ControlMode::Hold,
                 ControlMode::FailsafeNoState, ControlMode::FailsafeNoSetpoint}) {
    EXPECT_EQ(from_msg(to_msg(c)), c);
  }
}

TEST(DdsConvert, OutOfRangeWireEnumsMapToSafeDefaults) {
  EXPECT_EQ(from_msg(static_cast<msg::GoalState>(99)), stack::GoalState::Aborted);
  EXPECT_EQ(from_msg(static_cast<msg::ControllerMode>(99)), stack::ControlMode::FailsafeNoState);
  EXPECT_EQ(from_msg(static_cast<msg::GoalMode>(99)), stack::GoalKind::TimeOptimal);
}

TEST(DdsConvert, VehicleIdValidation) {
  EXPECT_TRUE(is_valid_vehicle_id("uuv-01"));
  EXPECT_TRUE(is_valid_vehicle_id(std::string(32, 'x')));
  EXPECT_FALSE(is_valid_vehicle_id(""));
  EXPECT_FALSE(is_valid_vehicle_id(std::string(33, 'x')));
}

TEST(DdsConvert, KeyIsVehicleId) {
  // GIVEN two states that differ only in vehicle_id THEN their instance keys differ;
  // GIVEN two that differ in everything but vehicle_id THEN the keys are equal.
  TopicTraits<msg::VehicleState>::PubSubType type;
  stack::StateSample a;
  a.depth_m = 1.0;
  stack::StateSample a2 = a;
  a2.depth_m = 2.0;
  a2.seq = 5;
  msg::VehicleState ma = to_msg(a, "a"), mb = to_msg(a, "b"), ma2 = to_msg(a2, "a");
  eprosima::fastrtps::rtps::InstanceHandle_t ha, hb, ha2;
  ASSERT_TRUE(type.m_isGetKeyDefined);
  ASSERT_TRUE(type.getKey(&ma, &ha));
  ASSERT_TRUE(type.getKey(&mb, &hb));
  ASSERT_TRUE(type.getKey(&ma2, &ha2));
  EXPECT_NE(ha, hb);
  EXPECT_EQ(ha, ha2);
}

}  // namespace
}  // namespace uuv::dds

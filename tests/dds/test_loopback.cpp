// GIVEN a writer and a reader of VehicleState on their own domain WHEN states of two
// vehicles are published THEN they arrive intact with the vehicle_id key preserved.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <thread>
#include <vector>

#include "dds_test_util.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"

namespace uuv::dds {
namespace {

using namespace std::chrono_literals;
using test::eventually;
using test::kMatchTimeout;
using test::options_for;

stack::StateSample state(uint64_t seq) {
  stack::StateSample s;
  s.seq = seq;
  s.stamp_ns = static_cast<int64_t>(seq) * 10'000'000;
  s.step_k = seq;
  s.depth_m = 0.5 * static_cast<double>(seq);
  s.velocity_mps = 0.1;
  s.accel_mps2 = -0.01;
  s.has_six_dof = true;
  s.pose_m_rad = {1, 2, 0.5 * static_cast<double>(seq), 0, 0, 0.25};
  return s;
}

TEST(DdsLoopback, VehicleStateArrivesWithItsKey) {
  Participant pub_p(options_for(73));
  Participant sub_p(options_for(73));
  Publisher<msg::VehicleState> writer(pub_p);
  Subscriber<msg::VehicleState> reader(sub_p);
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));

  // Best effort: publish periodically until a sample of each vehicle has arrived.
  std::map<std::string, stack::StateSample> got;
  uint64_t seq = 0;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while (got.size() < 2 && std::chrono::steady_clock::now() < end) {
    ++seq;
    ASSERT_TRUE(writer.write(to_msg(state(seq), "uuv-a")));
    ASSERT_TRUE(writer.write(to_msg(state(seq + 1000), "uuv-b")));
    if (reader.wait(20ms)) {
      for (const auto& m : reader.take_all()) {
        got[vehicle_of(m)] = from_msg(m);
      }
    }
  }
  ASSERT_EQ(got.size(), 2u);
  const stack::StateSample& a = got.at("uuv-a");
  const stack::StateSample expected_a = state(a.seq);
  EXPECT_LT(a.seq, 1000u);
  EXPECT_EQ(a.depth_m, expected_a.depth_m);
  EXPECT_EQ(a.stamp_ns, expected_a.stamp_ns);
  EXPECT_EQ(a.pose_m_rad, expected_a.pose_m_rad);
  EXPECT_TRUE(a.has_six_dof);
  EXPECT_GE(got.at("uuv-b").seq, 1000u);
  EXPECT_EQ(writer.offered_incompatible_qos(), 0u);
  EXPECT_EQ(reader.requested_incompatible_qos(), 0u);
}

TEST(DdsLoopback, TakeLatestReturnsTheNewestAndWaitTimesOut) {
  Participant p(options_for(74));  // same participant: intra-process delivery
  Publisher<msg::VehicleState> writer(p);
  Subscriber<msg::VehicleState> reader(p);
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));

  EXPECT_FALSE(reader.wait(30ms));  // nothing published yet
  EXPECT_FALSE(reader.take_latest().has_value());

  for (uint64_t seq = 1; seq <= 3; ++seq) {
    ASSERT_TRUE(writer.write(to_msg(state(seq), "uuv-a")));
  }
  ASSERT_TRUE(eventually([&] { return reader.native()->get_unread_count() >= 3; }, 5s));
  ASSERT_TRUE(reader.wait(0ns));
  SampleMeta meta;
  const auto latest = reader.take_latest(&meta);
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->seq(), 3u);
  EXPECT_EQ(latest->vehicle_id().to_string(), "uuv-a");
  EXPECT_GT(meta.source_timestamp_ns, 0);
  EXPECT_FALSE(reader.take_latest().has_value());  // everything was taken
  EXPECT_FALSE(reader.wait(10ms));
}

TEST(DdsLoopback, InterruptWakesAWaiter) {
  Participant p(options_for(75));
  Subscriber<msg::VehicleState> reader(p);
  std::atomic<bool> returned{false};
  std::thread waiter([&] {
    EXPECT_FALSE(reader.wait(30s));
    returned = true;
  });
  std::this_thread::sleep_for(50ms);
  reader.interrupt();
  EXPECT_TRUE(eventually([&] { return returned.load(); }, 5s));
  waiter.join();
}

TEST(DdsLoopback, DataCallbackRunsOnArrival) {
  Participant p(options_for(76));
  std::atomic<int> calls{0};
  Subscriber<msg::ThrustCommand> reader(p, {}, [&] { calls.fetch_add(1); });
  reader.listen();
  Publisher<msg::ThrustCommand> writer(p);
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  stack::ThrustSample t;
  t.heave_force_n = 12.0;
  t.mode = stack::ControlMode::Tracking;
  t.state_seq = 77;
  ASSERT_TRUE(eventually(
      [&] {
        writer.write(to_msg(t, "uuv-a"));
        return calls.load() > 0;
      },
      5s));
  const auto got = reader.take_latest();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(from_msg(*got).state_seq, 77u);
  EXPECT_EQ(from_msg(*got).mode, stack::ControlMode::Tracking);
  EXPECT_EQ(vehicle_of(*got), "uuv-a");
}

// A sample can arrive while create_datareader runs, before the object holding the
// subscriber is complete (the generator's states_.emplace(...) crashed that way in an e2e
// run): the callback waits for listen(), which then runs it once for what came before.
TEST(DdsLoopback, DataCallbackWaitsForListenThenRunsOnceForWhatCameBefore) {
  Participant p(options_for(69));
  Publisher<msg::ThrustCommand> writer(p);
  std::atomic<int> calls{0};
  Subscriber<msg::ThrustCommand> reader(p, {}, [&] { calls.fetch_add(1); });
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  stack::ThrustSample t;
  t.heave_force_n = 3.0;
  t.state_seq = 5;
  ASSERT_TRUE(writer.write(to_msg(t, "uuv-a")));
  // The sample is in the reader, and the callback has not run.
  ASSERT_TRUE(eventually([&] { return reader.native()->get_unread_count() > 0; }, 5s));
  std::this_thread::sleep_for(
      100ms);  // a callback that would run has had time to (no timing assert)
  EXPECT_EQ(calls.load(), 0);
  reader.listen();
  EXPECT_EQ(calls.load(), 1);  // at once, in this thread, for the sample that came before
  const auto got = reader.take_latest();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(from_msg(*got).state_seq, 5u);
  // From now on every arrival runs it.
  t.state_seq = 6;
  ASSERT_TRUE(writer.write(to_msg(t, "uuv-a")));
  EXPECT_TRUE(eventually([&] { return calls.load() >= 2; }, 5s));
}

// GIVEN two writers of one topic and vehicle id (the injection case) WHEN a
// reader takes with metadata THEN every sample names its writer's GUID (16 bytes, as the
// writer's own GUID) and that writer's increasing RTPS sequence number.
TEST(DdsLoopback, TakeAllWithMetaNamesTheWriterOfEverySample) {
  Participant pa(options_for(100)), pb(options_for(100));
  Publisher<msg::VehicleState> wa(pa), wb(pb);
  Subscriber<msg::VehicleState> reader(pa);
  ASSERT_TRUE(reader.wait_for_matched(2, kMatchTimeout));
  auto guid_of = [](const Publisher<msg::VehicleState>& w) {
    const auto& g = w.native()->guid();
    WriterGuid out{};
    std::copy(std::begin(g.guidPrefix.value), std::end(g.guidPrefix.value), out.begin());
    std::copy(std::begin(g.entityId.value), std::end(g.entityId.value), out.begin() + 12);
    return out;
  };
  const WriterGuid ga = guid_of(wa), gb = guid_of(wb);
  ASSERT_NE(ga, gb);
  std::vector<msg::VehicleState> got;
  std::vector<SampleMeta> meta;
  std::uint64_t seq = 0;
  ASSERT_TRUE(eventually(
      [&] {
        ++seq;
        wa.write(to_msg(state(seq), "uuv-a"));
        wb.write(to_msg(state(1000 + seq), "uuv-a"));
        reader.take_all(got, meta);
        bool a = false, b = false;
        for (const auto& m : meta) a = a || m.writer == ga, b = b || m.writer == gb;
        return a && b;
      },
      5s));
  ASSERT_EQ(got.size(), meta.size());
  std::map<WriterGuid, std::int64_t> last;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_TRUE(meta[i].writer == ga || meta[i].writer == gb);
    EXPECT_EQ(meta[i].writer == gb, got[i].seq() >= 1000u);  // the sample came from that writer
    EXPECT_GT(meta[i].writer_seq, last[meta[i].writer]);     // per-writer order
    last[meta[i].writer] = meta[i].writer_seq;
  }
}

// GIVEN a reader with the vehicle filter of "uuv-a" and one without WHEN states of two vehicles
// are published THEN the filtered reader takes only uuv-a's (with their metadata) and counts
// uuv-b's as other vehicles, while the unfiltered reader takes both.
TEST(DdsLoopback, VehicleFilterTakesOnlyItsVehicleAndCountsTheOthers) {
  Participant pub_p(options_for(87));
  Participant sub_p(options_for(87));
  Publisher<msg::VehicleState> writer(pub_p);
  EndpointOptions mine;
  mine.vehicle_id = "uuv-a";
  Subscriber<msg::VehicleState> filtered(sub_p, mine);
  Subscriber<msg::VehicleState> everyone(sub_p);
  ASSERT_TRUE(writer.wait_for_matched(2, kMatchTimeout));
  ASSERT_TRUE(filtered.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(everyone.wait_for_matched(1, kMatchTimeout));
  EXPECT_EQ(filtered.vehicle_filter(), "uuv-a");

  std::vector<msg::VehicleState> mine_taken;
  std::vector<SampleMeta> meta;
  std::map<std::string, int> everyone_taken;
  uint64_t seq = 0;
  const auto end = std::chrono::steady_clock::now() + 10s;
  while ((mine_taken.size() < 5 || everyone_taken["uuv-b"] < 5) &&
         std::chrono::steady_clock::now() < end) {
    ++seq;
    ASSERT_TRUE(writer.write(to_msg(state(seq), "uuv-a")));
    ASSERT_TRUE(writer.write(to_msg(state(seq + 1000), "uuv-b")));
    std::this_thread::sleep_for(20ms);
    filtered.take_all(mine_taken, meta);
    for (const auto& m : everyone.take_all()) ++everyone_taken[vehicle_of(m)];
  }
  ASSERT_GE(mine_taken.size(), 5u);
  EXPECT_EQ(meta.size(), mine_taken.size()) << "meta[i] belongs to out[i]";
  for (const auto& m : mine_taken) EXPECT_EQ(vehicle_of(m), "uuv-a");
  EXPECT_GE(filtered.other_vehicles(), 5u);
  EXPECT_GE(everyone_taken["uuv-a"], 5);
  EXPECT_GE(everyone_taken["uuv-b"], 5);
  EXPECT_EQ(everyone.other_vehicles(), 0u);
}

}  // namespace
}  // namespace uuv::dds

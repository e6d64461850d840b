// Deadline and QoS-compatibility events reach the per-endpoint counters and callbacks.
// No timing assertions beyond "eventually within N s".
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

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

TEST(DdsDeadline, WriterStopsReaderCountsRequestedDeadlineMissed) {
  Participant pub_p(options_for(77));
  Participant sub_p(options_for(77));
  std::atomic<int> reader_events{0};
  EndpointOptions ro;
  ro.on_event = [&](const QosEvent& e) {
    if (e.kind == QosEventKind::kRequestedDeadlineMissed) {
      reader_events.fetch_add(1);
    }
  };
  Subscriber<msg::VehicleState> reader(sub_p, ro);
  {
    Publisher<msg::VehicleState> writer(pub_p);
    ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));

    // GIVEN a writer at the 100 Hz control rate until samples flow
    stack::StateSample s;
    int received = 0;
    for (int i = 0; i < 500 && received < 20; ++i) {
      s.seq = static_cast<uint64_t>(i + 1);
      writer.write(to_msg(s, "uuv-a"));
      std::this_thread::sleep_for(10ms);
      received += static_cast<int>(reader.take_all().size());
    }
    ASSERT_GE(received, 20);
    const uint64_t reader_before = reader.requested_deadline_missed();
    const uint64_t writer_before = writer.offered_deadline_missed();

    // WHEN the writer stops writing (but stays matched)
    // THEN both sides report a missed deadline (25 ms; allow seconds).
    EXPECT_TRUE(eventually([&] { return reader.requested_deadline_missed() > reader_before; }, 5s));
    EXPECT_TRUE(eventually([&] { return writer.offered_deadline_missed() > writer_before; }, 5s));
  }
  EXPECT_TRUE(eventually([&] { return reader_events.load() > 0; }, 5s));
  EXPECT_EQ(reader.requested_incompatible_qos(), 0u);
}

TEST(DdsDeadline, NoDeadlineReaderMatchesADeadlineWriterAndNeverMisses) {
  // GIVEN a monitoring reader with kNoDeadline (the mission planner's) and a periodic writer
  // offering the 25 ms deadline
  EXPECT_EQ(to_duration(kNoDeadline), eprosima::fastrtps::c_TimeInfinite);
  Participant pub_p(options_for(59));
  Participant sub_p(options_for(59));
  EndpointOptions ro;
  ro.deadline = kNoDeadline;
  Subscriber<msg::VehicleState> reader(sub_p, ro);
  EXPECT_EQ(reader.native()->get_qos().deadline().period, eprosima::fastrtps::c_TimeInfinite);
  Publisher<msg::VehicleState> writer(pub_p);
  // THEN they match (offered 25 ms <= requested infinite)
  ASSERT_TRUE(writer.wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(reader.wait_for_matched(1, kMatchTimeout));
  stack::StateSample s;
  int received = 0;
  for (int i = 0; i < 500 && received < 10; ++i) {
    s.seq = static_cast<uint64_t>(i + 1);
    writer.write(to_msg(s, "uuv-a"));
    std::this_thread::sleep_for(10ms);
    received += static_cast<int>(reader.take_all().size());
  }
  ASSERT_GE(received, 10);
  // WHEN the writer stops THEN the writer misses its offered deadline, the reader never does.
  const uint64_t writer_before = writer.offered_deadline_missed();
  EXPECT_TRUE(eventually([&] { return writer.offered_deadline_missed() > writer_before; }, 5s));
  std::this_thread::sleep_for(200ms);  // 8 deadline periods
  EXPECT_EQ(reader.requested_deadline_missed(), 0u);
  EXPECT_EQ(reader.requested_incompatible_qos(), 0u);
}

TEST(DdsDeadline, IncompatibleQosIsCountedAndNotMatched) {
  // GIVEN a BEST_EFFORT periodic writer and a RELIABLE (lockstep) reader THEN they never
  // match and both sides count an incompatible-QoS event naming RELIABILITY.
  Participant pub_p(options_for(78));
  Participant sub_p(options_for(78));
  std::atomic<uint32_t> policy{0};
  EndpointOptions ro;
  ro.qos = QosClass::kPeriodicLockstep;
  ro.on_event = [&](const QosEvent& e) {
    if (e.kind == QosEventKind::kRequestedIncompatibleQos) {
      policy = e.policy_id;
    }
  };
  Subscriber<msg::VehicleState> reader(sub_p, ro);
  Publisher<msg::VehicleState> writer(pub_p);
  EXPECT_TRUE(eventually([&] { return reader.requested_incompatible_qos() > 0; }, 10s));
  EXPECT_TRUE(eventually([&] { return writer.offered_incompatible_qos() > 0; }, 10s));
  // The callback runs after the counter is bumped, on the Fast DDS thread: wait for it too.
  EXPECT_TRUE(eventually([&] { return policy.load() != 0; }, 10s));
  EXPECT_EQ(qos_policy_name(policy.load()), "RELIABILITY");
  EXPECT_EQ(reader.matched(), 0);
  EXPECT_EQ(writer.matched(), 0);
}

}  // namespace
}  // namespace uuv::dds

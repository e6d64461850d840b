// bag_burst_pub — test publisher for uuv_bag: N GoalStatus samples at R Hz on the reliable
// command_state class, each with its DDS source timestamp set to its stamp_ns (so a
// recording can be checked: publish_time == stamp_ns, seq 1..N in order).
//
//   bag_burst_pub --domain N [--profiles FILE] [--count 10000] [--rate 1000]
//                 [--vehicle-id ID] [--wait-match S]
// The writer keeps its whole history (KEEP_ALL, writer side only: matching is unchanged),
// so the test is about the recorder, not about the publisher overwriting unacknowledged
// samples. Exits 0 once every sample is acknowledged, 1 otherwise.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <thread>

#include "uuv/dds/participant.hpp"
#include "uuv/dds/topics.hpp"

int main(int argc, char** argv) {
  namespace fdds = eprosima::fastdds::dds;
  std::uint32_t domain = 0;
  std::string profiles = UUV_DDS_PROFILES_FILE, vehicle = "burst-1";
  int count = 10000;
  double rate = 1000, wait_match = 20;
  CLI::App app{"bag_burst_pub"};
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--profiles", profiles)->check(CLI::ExistingFile);
  app.add_option("--count", count)->check(CLI::Range(1, 10000000));
  app.add_option("--rate", rate)->check(CLI::Range(1.0, 100000.0));
  app.add_option("--vehicle-id", vehicle);
  app.add_option("--wait-match", wait_match);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  uuv::dds::Participant part(
      uuv::dds::ParticipantOptions{domain, profiles, "uuv_participant", "bag_burst_pub"});
  auto core = part.core();
  fdds::DataWriterQos q;
  core->publisher()->get_datawriter_qos_from_profile("command_state_writer", q);
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples = count + 16;
  q.resource_limits().max_samples_per_instance = count + 16;
  q.resource_limits().allocated_samples = 256;
  fdds::DataWriter* w =
      core->publisher()->create_datawriter(core->topic<uuv::msg::GoalStatus>(), q);
  if (w == nullptr) {
    std::fprintf(stderr, "bag_burst_pub: cannot create the writer\n");
    return 1;
  }
  const auto end_match = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(static_cast<int>(wait_match * 1e3));
  for (;;) {
    fdds::PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    if (s.current_count > 0) break;
    if (std::chrono::steady_clock::now() > end_match) {
      std::fprintf(stderr, "bag_burst_pub: no reader matched within %g s\n", wait_match);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(
      std::chrono::milliseconds(300));  // let the reader side finish matching
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  auto next = std::chrono::steady_clock::now();
  uuv::msg::GoalStatus m;
  m.vehicle_id(vehicle);
  int failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 1; i <= count; ++i) {
    std::this_thread::sleep_until(next);
    next += period;
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count();
    m.stamp_ns(now);
    m.seq(static_cast<std::uint64_t>(i));
    m.goal_id(static_cast<std::uint32_t>(i));
    m.state(uuv::msg::ACTIVE);
    m.target_depth_m(0.001 * i);
    const eprosima::fastrtps::Time_t ts(static_cast<std::int32_t>(now / 1'000'000'000),
                                        static_cast<std::uint32_t>(now % 1'000'000'000));
    if (w->write_w_timestamp(&m, fdds::HANDLE_NIL, ts) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      ++failed;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool acked = w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30, 0)) ==
                     eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  std::printf("bag_burst_pub: %d samples in %.3f s (%.0f Hz), %d failed, %s\n", count, secs,
              count / secs, failed, acked ? "all acknowledged" : "NOT all acknowledged");
  core->publisher()->delete_datawriter(w);
  return (failed == 0 && acked) ? 0 : 1;
}

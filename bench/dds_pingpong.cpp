// Bare Fast DDS ping-pong with the stack's own message types, topics and QoS profiles: the
// "ping" side plays the simulator (publishes VehicleState on the nominal grid), the "echo"
// side plays a controller that does no work (answers each state with a ThrustCommand).
// The round trip state -> command is the baseline of the loop benchmark.
//
//   uuv_dds_pingpong --role echo --domain 90 &
//   uuv_dds_pingpong --role ping --domain 90 --rate 1000 --duration 10 --report ping.json
// --lockstep (both sides): the periodic_lockstep QoS class (reliable, keep all) and a closed
// loop: the ping side writes state k+1 as soon as the answer to state k is taken (WaitSet
// wake-up of the main thread, as the simulator does), --duration = simulated seconds at
// --rate. It prints the steps per wall second and the speed (simulated / wall time): the
// floor of one loopback round trip per step that bounds the lockstep stack's speed.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/realtime.hpp"

using Clock = std::chrono::steady_clock;

namespace {

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bare Fast DDS ping-pong with the stack's message types"};
  std::string role = "ping", profiles = UUV_DDS_PROFILES_FILE, report;
  unsigned domain = 90;
  double rate = 100, duration = 10, deadline_periods = 2.5;
  app.add_option("--role", role)->check(CLI::IsMember({"ping", "echo"}));
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--profiles", profiles)->check(CLI::ExistingFile);
  app.add_option("--rate", rate)->check(CLI::Range(1.0, 10000.0));
  app.add_option("--duration", duration)->check(CLI::Range(0.1, 3600.0));
  app.add_option("--deadline-periods", deadline_periods);
  app.add_option("--report", report, "JSON result (ping side)");
  bool lockstep = false;
  app.add_flag("--lockstep", lockstep, "periodic_lockstep QoS, closed loop (see the header)");
  int rt_priority = 0;
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority (0 = normal), as the services'")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);
  if (rt_priority > 0) {
    if (const std::string why = uuv::service::apply_realtime(rt_priority); !why.empty()) {
      std::fprintf(stderr, "pingpong: --rt-priority %d: %s\n", rt_priority, why.c_str());
      return 1;
    }
  }
  uuv::dds::install_shutdown_handlers();

  const auto period = std::chrono::nanoseconds(static_cast<long>(1e9 / rate));
  uuv::dds::EndpointOptions eo;
  eo.deadline = std::chrono::nanoseconds(
      static_cast<long>(deadline_periods * static_cast<double>(period.count())));
  if (lockstep) {
    eo.qos = uuv::dds::QosClass::kPeriodicLockstep;
    eo.deadline = uuv::dds::kNoDeadline;  // no timer restarts
  }
  uuv::dds::EndpointOptions echo_writer = eo;
  if (lockstep)
    echo_writer.history_depth = 4096;  // written in a listener: never blocks (as the controller)
  uuv::dds::Participant p(uuv::dds::ParticipantOptions{
      domain, profiles, std::string(uuv::dds::kParticipantProfile), "pingpong-" + role});

  if (role == "echo") {
    // Answers each state inside the reader's DDS listener, like the controller's default
    // --dispatch listener: one thread wake-up per state, no work beyond copying the stamps
    // back. Scratch messages are constructed once.
    uuv::msg::ThrustCommand cmd;
    uuv::msg::VehicleState st;
    std::optional<uuv::dds::Publisher<uuv::msg::ThrustCommand>> out;
    std::optional<uuv::dds::Subscriber<uuv::msg::VehicleState>> in;
    std::atomic<bool> ready{false};
    out.emplace(p, role == "echo" ? echo_writer : eo);
    in.emplace(p, eo, [&] {
      if (!ready.load(std::memory_order_acquire)) return;
      eprosima::fastdds::dds::SampleInfo info;
      while (in->native()->take_next_sample(&st, &info) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        cmd.vehicle_id(st.vehicle_id());
        cmd.state_seq(st.seq());
        cmd.state_step_k(st.step_k());
        cmd.state_stamp_ns(st.stamp_ns());
        cmd.seq(cmd.seq() + 1);
        out->write(cmd);
      }
    });
    ready.store(true, std::memory_order_release);
    in->listen();
    while (!uuv::dds::shutdown_requested())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ready.store(false, std::memory_order_release);
    in.reset();  // detach the listener before what it uses goes
    return 0;
  }

  uuv::dds::Publisher<uuv::msg::VehicleState> out(p, eo);
  uuv::dds::Subscriber<uuv::msg::ThrustCommand> in(p, eo);
  if (!out.wait_for_matched(1, std::chrono::seconds(20)) ||
      !in.wait_for_matched(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "pingpong: no echo matched within 20 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Every answer counts, also one that arrives after the next state was sent (the stack's
  // latency at the simulator counts those too): send times are kept per sequence number and
  // an answer is matched to its state by state_seq, whenever it arrives.
  std::vector<double> rtt_us;
  const long n = static_cast<long>(duration * rate);
  rtt_us.reserve(static_cast<std::size_t>(n));
  std::vector<Clock::time_point> sent(static_cast<std::size_t>(n) + 1);
  std::vector<char> answered(static_cast<std::size_t>(n) + 1, 0);
  uuv::msg::VehicleState s;
  s.vehicle_id("bench");
  uuv::msg::ThrustCommand c;
  eprosima::fastdds::dds::SampleInfo info;
  constexpr long kWarmup = 10;
  auto drain = [&] {
    while (in.native()->take_next_sample(&c, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      const auto now = Clock::now();
      if (!info.valid_data) continue;
      const auto q = static_cast<long>(c.state_seq());
      if (q < 1 || q > n || answered[static_cast<std::size_t>(q)]) continue;
      answered[static_cast<std::size_t>(q)] = 1;
      if (q > kWarmup)
        rtt_us.push_back(
            std::chrono::duration<double, std::micro>(now - sent[static_cast<std::size_t>(q)])
                .count());
    }
  };
  auto send = [&](long k) {  // state k (seq k + 1), its send time kept
    const auto q = static_cast<std::size_t>(k + 1);
    s.seq(static_cast<uint64_t>(k + 1));
    s.step_k(static_cast<uint64_t>(k));
    s.stamp_ns(k * period.count());
    sent[q] = Clock::now();
    out.write(s);
    return q;
  };
  if (lockstep) {  // closed loop: state k+1 right after the answer to k
    const auto t0 = Clock::now();
    long k = 0;
    for (; k < n && !uuv::dds::shutdown_requested(); ++k) {
      const auto q = send(k);
      while (!answered[q] && !uuv::dds::shutdown_requested()) {
        if (in.wait(std::chrono::milliseconds(100))) drain();
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double p50 = pct(rtt_us, 0.5), p99 = pct(rtt_us, 0.99);
    std::printf(
        "pingpong lockstep %ld steps in %.3f s: %.0f steps/s, speed %.1fx at %g Hz, rtt p50 %.1f "
        "us p99 %.1f us\n",
        k, wall, static_cast<double>(k) / wall, static_cast<double>(k) / rate / wall, rate, p50,
        p99);
    if (!report.empty()) {
      std::ofstream f(report);
      f << "{\"rate_hz\": " << rate << ", \"steps\": " << k << ", \"wall_s\": " << wall
        << ", \"speed_x\": " << static_cast<double>(k) / rate / wall
        << ", \"latency_us\": {\"p50\": " << p50 << ", \"p99\": " << p99 << "}}\n";
    }
    return 0;
  }
  auto next = Clock::now();
  for (long k = 0; k < n && !uuv::dds::shutdown_requested(); ++k) {
    next += period;
    send(k);
    while (Clock::now() < next) {
      if (in.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(next - Clock::now())))
        drain();
    }
    drain();
  }
  const auto grace = Clock::now() + std::chrono::milliseconds(200);  // stragglers
  while (Clock::now() < grace) {
    if (in.wait(std::chrono::milliseconds(20))) drain();
  }
  long lost = 0;
  for (long q = kWarmup + 1; q <= n; ++q) lost += answered[static_cast<std::size_t>(q)] ? 0 : 1;
  const double p50 = pct(rtt_us, 0.5), p99 = pct(rtt_us, 0.99), mx = pct(rtt_us, 1.0);
  std::printf(
      "pingpong %g Hz %g s: rtt p50 %.1f us  p99 %.1f us  max %.1f us  (%zu samples, %ld lost)\n",
      rate, duration, p50, p99, mx, rtt_us.size(), lost);
  if (!report.empty()) {
    std::ofstream f(report);
    f << "{\"rate_hz\": " << rate << ", \"latency_us\": {\"p50\": " << p50 << ", \"p99\": " << p99
      << ", \"max\": " << mx << ", \"count\": " << rtt_us.size() << "}, \"lost\": " << lost
      << "}\n";
  }
  return 0;
}

// uuv_rogue — a foreign writer of uuv/thrust_command for the security and ownership tests.
//
// Publishes PLAUSIBLE thrust commands with the vehicle's id (finite, within the thrust
// limits, fresh wall-clock stamps, increasing seq: the input guard would accept them), so
// that any sample that reaches a consumer is counted there (commands_by_writer) and can
// move the vehicle. Its DDS security comes from the usual participant options / environment
// ($UUV_SECURITY, $UUV_SECURITY_IDENTITY: uuv/dds/security.hpp), its ownership strength from
// --ownership-strength.
//
//   uuv_rogue --domain N --vehicle-id ID [--profiles XML] [--force N] [--rate HZ]
//             [--duration S] [--ownership-strength K] [--security DIR --identity NAME]
//             [--unicast-discovery] [--name NAME] [--report FILE]
//
// --unicast-discovery: announce to the unicast ports of 127.0.0.1 like a secured participant
// (uuv::dds::ParticipantOptions::unicast_discovery); a secured stack listens on no multicast
// port, so an open rogue without it would never even be discovered.
//
// Report (JSON): {"written": n, "matched_max": m, "refused": "why" | null}.
// Exit: 0 after --duration, 3 when the participant or the writer was refused locally (e.g.
// no publish permission: a refusal is also a result), 2 bad command line.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void write_report(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  std::ofstream(path) << j.dump(1) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  uuv::dds::ParticipantOptions po;
  po.name = "rogue";
  std::string vehicle_id = "seamor-1", report;
  double force_n = 40.0, rate_hz = 100.0, duration_s = 10.0;
  CLI::App app{"uuv_rogue: a foreign thrust command writer (tests)"};
  app.add_option("--domain", po.domain_id, "DDS domain")->required()->check(CLI::Range(0, 232));
  app.add_option("--vehicle-id", vehicle_id, "the victim's vehicle id");
  app.add_option("--profiles", po.profiles_file, "Fast DDS XML profiles");
  app.add_option("--force", force_n, "heave force of every command [N]");
  app.add_option("--rate", rate_hz, "commands per second")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--duration", duration_s, "seconds of publishing")->check(CLI::Range(0.0, 1e5));
  app.add_option("--ownership-strength", po.ownership_strength, "ownership strength")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--security", po.security_dir, "keystore (default: $UUV_SECURITY)");
  app.add_option("--identity", po.identity, "identity (default: $UUV_SECURITY_IDENTITY)");
  app.add_option("--report", report, "JSON report");
  app.add_option("--name", po.name, "participant name (default: rogue)");
  app.add_flag("--unicast-discovery", po.unicast_discovery,
               "discovery over unicast to 127.0.0.1 (as secured participants do)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  nlohmann::json out = {{"written", 0}, {"matched_max", 0}, {"refused", nullptr}};
  std::optional<uuv::dds::Participant> part;
  std::optional<uuv::dds::Publisher<uuv::msg::ThrustCommand>> pub;
  try {
    part.emplace(po);
    uuv::dds::EndpointOptions eo;
    eo.deadline = std::chrono::milliseconds(25);
    pub.emplace(*part, eo);
  } catch (const std::exception& e) {
    std::cerr << "uuv_rogue: refused: " << e.what() << "\n";
    out["refused"] = e.what();
    write_report(report, out);
    return 3;
  }
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  auto next = std::chrono::steady_clock::now();
  std::uint64_t seq = 0;
  std::int64_t written = 0;
  std::int32_t matched_max = 0;
  while (!g_stop && std::chrono::steady_clock::now() < end) {
    uuv::stack::ThrustSample c;
    c.stamp_ns = wall_ns();
    c.seq = ++seq;
    c.heave_force_n = force_n;
    c.mode = uuv::stack::ControlMode::Tracking;
    c.state_stamp_ns = c.stamp_ns;
    if (pub->write(uuv::dds::to_msg(c, vehicle_id))) ++written;
    matched_max = std::max(matched_max, pub->matched());
    next += period;
    std::this_thread::sleep_until(next);
  }
  out["written"] = written;
  out["matched_max"] = matched_max;
  write_report(report, out);
  std::cerr << "uuv_rogue: wrote " << written << " commands, at most " << matched_max
            << " matched readers\n";
  return 0;
}

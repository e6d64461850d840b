// uuv_thrust_source — a test tool: publishes ThrustCommand samples on uuv/thrust_command
// (periodic class, deadline = deadline_periods x period, the controller's writer) at the
// control rate: each force of --forces for --hold seconds, in order, then exits (the
// driver's watchdog then goes neutral). Waits (bounded by --wait-match) for a matched reader
// first, and --delay seconds after that.
//
//   uuv_thrust_source --domain 70 --vehicle-id e2e-1 --forces 10,-20,35 --hold 0.5
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/service/service.hpp"

int main(int argc, char** argv) {
  namespace dds = uuv::dds;
  namespace service = uuv::service;
  namespace stack = uuv::stack;
  namespace msg = uuv::msg;
  std::string forces_text;
  double hold_s = 0.5, delay_s = 0.0, wait_match_s = 10.0;
  return service::run(
      argc, argv, "thrust_source",
      [&](CLI::App& app) {
        app.add_option("--forces", forces_text, "comma-separated heave forces [N]")->required();
        app.add_option("--hold", hold_s, "seconds per force")->check(CLI::PositiveNumber);
        app.add_option("--delay", delay_s, "seconds to wait after matching")
            ->check(CLI::NonNegativeNumber);
        app.add_option("--wait-match", wait_match_s, "max seconds to wait for a reader")
            ->check(CLI::PositiveNumber);
      },
      [&](service::Context& ctx) -> int {
        std::vector<double> forces;
        std::stringstream ss(forces_text);
        for (std::string item; std::getline(ss, item, ',');) forces.push_back(std::stod(item));
        dds::ParticipantOptions po;
        po.domain_id = ctx.domain_id;
        po.profiles_file = ctx.profiles_file;
        po.name = "uuv_thrust_source/" + ctx.vehicle_id;
        dds::Participant participant(po);
        dds::EndpointOptions eo;
        eo.deadline = std::chrono::nanoseconds(ctx.deadline_ns());
        dds::Publisher<msg::ThrustCommand> pub(participant, eo);
        if (!pub.wait_for_matched(
                1, std::chrono::milliseconds(static_cast<long long>(wait_match_s * 1000)))) {
          ctx.log->error("no thrust command reader matched within {:.3g} s", wait_match_s);
          return 1;
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
        const auto per_force = static_cast<std::uint64_t>(std::llround(hold_s * ctx.rate_hz));
        service::Rate rate(ctx.period_ns);
        std::uint64_t seq = 0;
        for (const double f : forces) {
          ctx.log->info("publishing {:.6g} N for {:.3g} s", f, hold_s);
          for (std::uint64_t i = 0; i < per_force; ++i) {
            stack::ThrustSample s;
            s.stamp_ns = service::wall_ns();
            s.seq = ++seq;
            s.heave_force_n = f;
            s.mode = stack::ControlMode::Tracking;
            pub.write(dds::to_msg(s, ctx.vehicle_id));
            if (!rate.sleep()) return 0;
          }
        }
        ctx.log->info("done: {} commands", seq);
        return 0;
      });
}

// uuv::service — the runtime every service main is built on (one include).
//
// A main is: options -> config -> endpoints -> take -> stack -> publish.
//
//   int main(int argc, char** argv) {
//     Args a;
//     return service::run(argc, argv, "controller", add_options(a), [&](service::Context& ctx) {
//       dds::Participant part(service::participant_options(ctx));
//       service::Wakeup wake;
//       dds::Subscriber<msg::VehicleState> states(part, service::periodic_endpoint(ctx,
//       dds::Role::kReader),
//                                                 [&] { wake.notify(); });
//       states.listen();  // the callback runs from here on (Subscriber::listen)
//       service::StackClock clock(ctx.clock);
//       service::Report rep(ctx);
//       std::vector<msg::VehicleState> buf; std::vector<dds::SampleMeta> meta;
//       while (!service::stop_requested()) {
//         wake.wait(std::chrono::nanoseconds(ctx.deadline_ns()));
//         buf.clear(); meta.clear(); states.take_all(buf, meta);   // meta[i].writer: the GUID
//         for (...) { guard -> clock.on_state(s.stamp_ns) -> core -> publish }
//       }
//       rep["states"] = n; rep.write(a.report, *ctx.log);
//       return 0;
//     });
//   }
//
// Pieces (each header documents its API; the API is stable from milestone R1 on):
//   service.hpp    Context, run() (common options, vehicle file, logging, signals, exit codes),
//                  stop_requested() / request_stop() / wait_stop()
//   clock.hpp      Clock, wall_ns(), mono_ns(), StackClock (realtime wall / lockstep state time)
//   rate.hpp       Rate (the one periodic loop), StallDetector (lockstep's only wall-clock look)
//   endpoints.hpp  periodic_endpoint() / monitor_endpoint() (the deadline rule), Dispatch,
//                  dispatch() (--dispatch), on_data(), Wakeup
//   report.hpp     Report (the one JSON report: shared fields + service fields)
//   guarded.hpp    StateInput / SetpointInput (uuv::guard at an input: drop, count, log)
//   realtime.hpp   apply_realtime() (--rt-priority)
#pragma once

#include "uuv/dds/participant.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/service/endpoints.hpp"
#include "uuv/service/guarded.hpp"
#include "uuv/service/rate.hpp"
#include "uuv/service/realtime.hpp"
#include "uuv/service/report.hpp"
#include "uuv/service/service.hpp"

namespace uuv::service {

/// Participant options of a service: its domain, profiles file and name (the participant
/// profile of configs/dds/profiles.xml).
dds::ParticipantOptions participant_options(const Context& ctx);

}  // namespace uuv::service

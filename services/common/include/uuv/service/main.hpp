// The main() of a service class (the last piece of the shell every service shares).
//
//   int main(int argc, char** argv) {
//     Args a;
//     return service::run_service<Controller>(argc, argv, "controller", a, [&](CLI::App& app) { ...
//     });
//   }
// S is constructed as S(Context&, const Args&) after the common options, the vehicle file
// and logging are set up (service::run), and S::run() returns the exit code.
#pragma once

#include <string>

#include "uuv/dds/participant.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/service/endpoints.hpp"
#include "uuv/service/report.hpp"
#include "uuv/service/service.hpp"

namespace uuv::service {

dds::ParticipantOptions participant_options(const Context& ctx);  // runtime.hpp

/// The members a listener-driven service class (controller, generator) starts with: its
/// context, vehicle id (the key of its samples), stack clock, dispatch (--dispatch), DDS
/// participant (created first, destroyed last), the main loop's wake-up and its report (the
/// duration runs from the service's start; endpoints' deadline counters are counted into it).
class ServiceBase {
 protected:
  explicit ServiceBase(Context& ctx)
      : ctx_(ctx),
        me_(ctx.vehicle_id),
        clock_(ctx.clock),
        dispatch_(dispatch(ctx)),
        part_(participant_options(ctx)),
        report_(ctx) {}
  Context& ctx_;
  const std::string& me_;
  StackClock clock_;
  const Dispatch dispatch_;
  dds::Participant part_;
  Wakeup wake_;
  Report report_;
};

/// `extra`: the runtime's own options the service takes (default --report and --dispatch).
template <class S, class Args>
int run_service(int argc, char** argv, const std::string& name, const Args& a,
                const AddOptions& add, unsigned extra = kReportOption | kDispatchOption) {
  return run(
      argc, argv, name, add,
      [&a](Context& ctx) {
        S s(ctx, a);
        return s.run();
      },
      extra);
}

}  // namespace uuv::service

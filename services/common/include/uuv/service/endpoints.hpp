// The periodic-QoS/deadline rule and the listener-vs-loop dispatch, once for every service.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include "uuv/dds/endpoint.hpp"
#include "uuv/dds/service_io.hpp"
#include "uuv/service/service.hpp"

namespace uuv::service {

/// Endpoint options of a periodic stream (vehicle_state, depth_setpoint, thrust_command)
/// that drives a failsafe:
///  - realtime: the topic's periodic class, deadline = ctx.deadline_ns() on both sides;
///  - lockstep: class periodic_lockstep (reliable, keep all, bounded). A wall-clock deadline means
///    nothing in simulated time (the stall detector is service::StallDetector): readers
///    request NONE (no per-sample deadline timer on the hot path), writers offer
///    min(ctx deadline, 1 s), which matches any reader (also one requesting the profile's 1 s).
/// `writes_in_listener`: a writer called from a DDS listener (controller, generator). In
/// lockstep it must never block (the listener runs on the receive thread that would deliver
/// the acknowledgements it waits for: a deadlock until max_blocking_time), so it keeps 4096
/// samples per instance instead of the profile's 32; the back-pressure that bounds a lagging
/// monitor comes from the simulator's state writer (main thread, the profile's 32).
dds::EndpointOptions periodic_endpoint(const Context& ctx, dds::Role role,
                                       bool writes_in_listener = false);

/// Reader of a periodic stream that only MONITORS it (progress, reports, recording): no
/// deadline requested (Fast DDS 2.9 restarts a deadline timer on every sample and wakes its
/// event thread each time). Lockstep: class periodic_lockstep (KEEP_ALL: a lagging monitor
/// loses nothing, it back-pressures the writers, see profiles.xml); `samples_per_step` > 1
/// scales its per-instance limit (a topic written several times per step, e.g. setpoints).
dds::EndpointOptions monitor_endpoint(const Context& ctx, int samples_per_step = 1);

/// The reader options of a service: `o` with the vehicle filter set to the service's own
/// vehicle (dds::EndpointOptions::vehicle_id), so a sample of another vehicle never reaches
/// the service. periodic_endpoint (readers) and monitor_endpoint set it themselves.
dds::EndpointOptions vehicle_reader(const Context& ctx, dds::EndpointOptions o = {});

/// Writer of uuv/thruster_status (QoS class status). Realtime: the profile's 250 ms deadline
/// (a silent driver is noticed). Lockstep: none — wall time decides nothing there, and with
/// it Fast DDS 2.9.1 restarts the writer's deadline timer on every status write, and the
/// simulator's event thread can stop for good right after that timer's first miss: no heartbeat, no
/// announcement, every peer dropped the simulator (lease expired) and the loop stalled. Every
/// status reader requests none.
dds::EndpointOptions status_endpoint(const Context& ctx);

/// A periodic write that returned false. Lockstep (KEEP_ALL, see profiles.xml): the write
/// blocked for the profile's max_blocking_time because a reader stopped taking samples - a
/// stall, not a drop: logged and thrown (std::runtime_error -> exit 1). Realtime: logged.
inline void write_failed(const Context& ctx, const char* topic) {
  if (ctx.clock == Clock::Lockstep)
    throw std::runtime_error(
        std::string("lockstep stall: a write of ") + topic +
        " blocked past max_blocking_time (a matched reader stopped taking samples)");
  ctx.log->warn("{}: a sample was not written", topic);
}

/// Where a service handles a reader's samples.
///  - Listener: directly in the reader's DDS listener, on the Fast DDS receive thread that
///    delivered the sample (one thread hand-off less: realtime answer paths). Rules: take
///    only from THAT reader in its listener (Fast DDS 2.9 holds the reader's lock), keep it
///    short, serialise shared state with a mutex.
///  - Loop: the listener only wakes the main thread (a Wakeup), which takes and handles the
///    samples in order (lockstep, and everything that may wait).
enum class Dispatch { Listener, Loop };
/// The dispatch of the service's --dispatch option (kDispatchOption; default Listener).
inline Dispatch dispatch(const Context& ctx) {
  return ctx.listener_dispatch ? Dispatch::Listener : Dispatch::Loop;
}

/// Wakes a service's main loop when a reader got data (see dds::DataWakeup).
using Wakeup = dds::DataWakeup;

/// The data callback for a reader under `d`: Listener -> `handler` itself, Loop -> notify `w`.
template <class F>
std::function<void()> on_data(Dispatch d, Wakeup& w, F handler) {
  if (d == Dispatch::Listener) return std::function<void()>(std::move(handler));
  return [&w] { w.notify(); };
}

}  // namespace uuv::service

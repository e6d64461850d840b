// Options shared by Publisher<T> and Subscriber<T>.
#pragma once

#include <fastdds/rtps/common/Time_t.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <optional>
#include <string>

#include "uuv/dds/qos_events.hpp"
#include "uuv/dds/topics.hpp"

namespace uuv::dds {

struct EndpointOptions {
  /// QoS class override (e.g. kPeriodicLockstep for lockstep runs); default: the topic's.
  std::optional<QosClass> qos;
  /// Explicit XML profile name; wins over `qos` when not empty.
  std::string profile;
  /// Optional QoS event callback (Fast DDS thread; see qos_events.hpp for the rules).
  QosEventCallback on_event;
  /// Deadline period override: the one QoS value derived at run time (from the control
  /// rate, `deadline_periods` x period); every other value comes from the XML profile.
  /// kNoDeadline: request none (a monitoring reader that drives no failsafe: Fast DDS 2.9
  /// restarts an endpoint's deadline timer on every sample, which wakes the participant's
  /// event thread, two context switches per sample).
  std::optional<std::chrono::nanoseconds> deadline;
  /// Reader history depth override (keep last N per instance, and room for N samples): a
  /// lockstep monitor that must not lose samples while it lags behind the loop.
  std::optional<int32_t>
      history_depth;  ///< readers and writers: KEEP_LAST depth / KEEP_ALL per-instance limit
  /// Readers: take only the samples of this vehicle (the topic's key); the others are
  /// dropped inside take_all() and counted (Subscriber::other_vehicles()). Empty: every
  /// vehicle (a recorder, a tool that lists vehicles). Writers ignore it.
  std::string vehicle_id;
};

/// The data representation of every endpoint (DataRepresentationQosPolicy): XCDR1, what
/// fastddsgen 2.3 / Fast CDR 1.0 serialise and what a conformant XTypes peer (Cyclone DDS
/// 0.10) assumes for @final types. Fast DDS 2.9.1 keeps it in the endpoint's QoS but does not
/// announce it in discovery (PID_DATA_REPRESENTATION absent, i.e. XCDR1 for peers; checked by
/// tests/interop/test_wire.cpp), so the wire is unchanged; a newer Fast DDS announces XCDR1.
inline constexpr eprosima::fastdds::dds::DataRepresentationId_t kDataRepresentation =
    eprosima::fastdds::dds::XCDR_DATA_REPRESENTATION;

/// EndpointOptions::deadline value for "no deadline" (infinite; compatible with any offer).
inline constexpr std::chrono::nanoseconds kNoDeadline = std::chrono::nanoseconds::max();

/// Fast DDS duration from a std::chrono duration (kNoDeadline -> infinite).
inline eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
  if (d == kNoDeadline) return eprosima::fastrtps::c_TimeInfinite;
  const auto ns = d.count();
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                                        static_cast<uint32_t>(ns % 1'000'000'000));
}

/// XML profile an endpoint of topic T uses for the given options.
template <class T>
std::string endpoint_profile(const EndpointOptions& options, Role role) {
  if (!options.profile.empty()) {
    return options.profile;
  }
  return profile_name(options.qos.value_or(TopicTraits<T>::kQos), role);
}

}  // namespace uuv::dds

// uuv_bag internals: the subcommands and what they share (see README.md).
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uuv/dds/participant.hpp"
#include "uuv/dds/topics.hpp"

namespace uuv::bag {

/// The common service options (same spelling as every service of the stack).
struct Common {
  std::uint32_t domain_id = 0;
  std::string vehicle_id;  ///< empty: every vehicle
  std::string vehicle_file;
  std::string profiles_file;
  std::string clock = "realtime";
  double rate_hz = 100.0;
  double deadline_periods = 2.5;
  std::string log_level = "info";

  bool lockstep() const { return clock == "lockstep"; }
  std::chrono::nanoseconds deadline() const {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(deadline_periods * 1e9 / rate_hz));
  }
};

struct RecordOptions {
  std::string output;      ///< file; empty: <output_dir>/uuv_<vehicle>_<UTC time>.mcap
  std::string output_dir;  ///< empty: current directory
  std::vector<std::string> topics;
  std::string compression = "zstd";
  double chunk_duration_s = 1.0;
  double duration_s = 0;  ///< 0: until SIGINT/SIGTERM
  bool fsync = false;
  std::string report;
};

struct PlayOptions {
  std::string file;
  double rate = 1.0;
  double start_offset_s = 0;
  bool loop = false;
  std::vector<std::string> topics;
  double wait_match_s = 5.0;
  bool lockstep = false;
  double step_timeout_s = 5.0;
  std::string commands_csv;
};

struct ExportOptions {
  std::string file, topic, csv;
};

int record(const Common& c, const RecordOptions& o);
int play(const Common& c, const PlayOptions& o);
int info(const std::string& file);
int export_csv(const ExportOptions& o);
int recover(const std::string& in, const std::string& out);

// ---- shared helpers (record.cpp) -----------------------------------------------------

/// Participant for uuv_bag on the common options' domain and profiles.
std::unique_ptr<dds::Participant> make_participant(const Common& c, const std::string& name);

/// The QoS class the stack uses for a topic under the given clock (periodic topics use
/// periodic_lockstep in lockstep).
dds::QosClass effective_class(dds::QosClass topic_class, bool lockstep);

/// QoS class from its name ("periodic", ...); nullopt if unknown.
std::optional<dds::QosClass> class_from_name(const std::string& name);

/// Nanoseconds of a Fast DDS duration; 0 for infinite.
std::int64_t duration_ns(const eprosima::fastrtps::Duration_t& d);

/// Channel metadata "qos" text (YAML).
std::string qos_yaml(bool reliable, bool transient_local, bool keyed, std::int64_t deadline_ns);

/// Parses "key: value" lines of the qos YAML (flat).
std::map<std::string, std::string> parse_flat_yaml(const std::string& text);

/// "uuv::msg::VehicleState" -> "VehicleState".
std::string short_type_name(std::string_view scoped);

/// Calls f(Tag<T>{}) for the message type T of `topic`; false if the topic is unknown.
template <class T>
struct Tag {
  using type = T;
};
template <class F>
bool with_topic(std::string_view topic, F&& f) {
  using namespace uuv::msg;
  if (topic == dds::TopicTraits<DepthGoal>::kName) return f(Tag<DepthGoal>{}), true;
  if (topic == dds::TopicTraits<GoalStatus>::kName) return f(Tag<GoalStatus>{}), true;
  if (topic == dds::TopicTraits<DepthPlan>::kName) return f(Tag<DepthPlan>{}), true;
  if (topic == dds::TopicTraits<DepthSetpoint>::kName) return f(Tag<DepthSetpoint>{}), true;
  if (topic == dds::TopicTraits<VehicleState>::kName) return f(Tag<VehicleState>{}), true;
  if (topic == dds::TopicTraits<ThrustCommand>::kName) return f(Tag<ThrustCommand>{}), true;
  if (topic == dds::TopicTraits<ThrusterStatus>::kName) return f(Tag<ThrusterStatus>{}), true;
  return false;
}

std::int64_t wall_now_ns();

}  // namespace uuv::bag

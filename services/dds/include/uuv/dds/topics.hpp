// The ONE place that names every DDS topic of the stack, its message type and its QoS class.
//
// QoS values themselves live in configs/dds/profiles.xml; a QoS class "X" maps to the XML
// profiles "X_writer" and "X_reader". Change a topic's class here, its QoS values there.
//
//   topic                  type                     QoS class      deadline (writer/reader)
//   uuv/depth_goal         uuv::msg::DepthGoal      command_state  none
//   uuv/goal_status        uuv::msg::GoalStatus     command_state  none
//   uuv/depth_plan         uuv::msg::DepthPlan      plan           none (liveliness 1 s)
//   uuv/depth_setpoint     uuv::msg::DepthSetpoint  periodic       25 ms / none (observation)
//   uuv/vehicle_state      uuv::msg::VehicleState   periodic       25 ms / 25 ms
//   uuv/thrust_command     uuv::msg::ThrustCommand  periodic       25 ms / 25 ms
//   uuv/thruster_status    uuv::msg::ThrusterStatus status         250 ms / 250 ms
//
// Every type is keyed by vehicle_id: one DDS instance per vehicle, deadlines are per vehicle.
// The wire is vendor neutral (idl/Common.idl): names and keys here are what any DDS peer
// (e.g. Cyclone, tests/interop) must use; no type object is announced.
#pragma once

#include <uuv/msg/DepthGoalPubSubTypes.h>
#include <uuv/msg/DepthPlanPubSubTypes.h>
#include <uuv/msg/DepthSetpointPubSubTypes.h>
#include <uuv/msg/GoalStatusPubSubTypes.h>
#include <uuv/msg/ThrustCommandPubSubTypes.h>
#include <uuv/msg/ThrusterStatusPubSubTypes.h>
#include <uuv/msg/VehicleStatePubSubTypes.h>

#include <array>
#include <string>
#include <string_view>

namespace uuv::dds {

/// QoS classes; each one is a writer/reader profile pair in configs/dds/profiles.xml.
enum class QosClass {
  kPeriodic,          ///< state, setpoint, thrust command: BEST_EFFORT, VOLATILE, deadline 25 ms
  kPeriodicLockstep,  ///< same topics in lockstep simulation: RELIABLE, deadline 1 s (stall)
  kCommandState,      ///< goals, goal status: RELIABLE, TRANSIENT_LOCAL, no deadline
  kStatus,            ///< thruster status: RELIABLE, TRANSIENT_LOCAL, deadline 250 ms
  kPlan,              ///< depth plan: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, liveliness 1 s
};

enum class Role { kWriter, kReader };

/// Name of the participant profile in profiles.xml.
inline constexpr std::string_view kParticipantProfile = "uuv_participant";

/// Environment variable Fast DDS 2.9 reads the default profiles file from.
inline constexpr const char* kProfilesEnvVar = "FASTRTPS_DEFAULT_PROFILES_FILE";

constexpr std::string_view qos_class_name(QosClass c) {
  switch (c) {
    case QosClass::kPeriodic:
      return "periodic";
    case QosClass::kPeriodicLockstep:
      return "periodic_lockstep";
    case QosClass::kCommandState:
      return "command_state";
    case QosClass::kStatus:
      return "status";
    case QosClass::kPlan:
      return "plan";
  }
  return "periodic";
}

/// XML profile name of a QoS class for one side: "periodic_writer", "status_reader", ...
inline std::string profile_name(QosClass c, Role r) {
  std::string name(qos_class_name(c));
  name += (r == Role::kWriter) ? "_writer" : "_reader";
  return name;
}

/// Compile-time description of a topic: specialised once per message type below.
template <class T>
struct TopicTraits;  // undefined for types that are not topics

#define UUV_DDS_TOPIC(TYPE, NAME, QOS)                                \
  template <>                                                         \
  struct TopicTraits<::uuv::msg::TYPE> {                              \
    using Message = ::uuv::msg::TYPE;                                 \
    using PubSubType = ::uuv::msg::TYPE##PubSubType;                  \
    static constexpr std::string_view kName = NAME;                   \
    static constexpr std::string_view kTypeName = "uuv::msg::" #TYPE; \
    static constexpr QosClass kQos = QOS;                             \
  };

UUV_DDS_TOPIC(DepthGoal, "uuv/depth_goal", QosClass::kCommandState)
UUV_DDS_TOPIC(GoalStatus, "uuv/goal_status", QosClass::kCommandState)
UUV_DDS_TOPIC(DepthPlan, "uuv/depth_plan", QosClass::kPlan)
UUV_DDS_TOPIC(DepthSetpoint, "uuv/depth_setpoint", QosClass::kPeriodic)
UUV_DDS_TOPIC(VehicleState, "uuv/vehicle_state", QosClass::kPeriodic)
UUV_DDS_TOPIC(ThrustCommand, "uuv/thrust_command", QosClass::kPeriodic)
UUV_DDS_TOPIC(ThrusterStatus, "uuv/thruster_status", QosClass::kStatus)

#undef UUV_DDS_TOPIC

/// Run-time view of the table above (for tools, docs, tests).
struct TopicInfo {
  std::string_view name;
  std::string_view type_name;
  QosClass qos;
};

template <class T>
constexpr TopicInfo topic_info() {
  return {TopicTraits<T>::kName, TopicTraits<T>::kTypeName, TopicTraits<T>::kQos};
}

inline constexpr std::array<TopicInfo, 7> kAllTopics = {
    topic_info<msg::DepthGoal>(),      topic_info<msg::GoalStatus>(),
    topic_info<msg::DepthPlan>(),      topic_info<msg::DepthSetpoint>(),
    topic_info<msg::VehicleState>(),   topic_info<msg::ThrustCommand>(),
    topic_info<msg::ThrusterStatus>(),
};

}  // namespace uuv::dds

#include "uuv/dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fstream>
#include <utility>

namespace uuv::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string resolve_profiles_file(const std::string& explicit_path) {
  if (!explicit_path.empty()) {
    return explicit_path;
  }
  if (const char* env = std::getenv(kProfilesEnvVar); env != nullptr) {
    return env;
  }
  return {};
}

void register_all_type_objects() {
  // Fast DDS 2.9.1's TypeObjectFactory::get_instance() is not thread safe: it publishes the
  // singleton before registering the builtin annotation types. If its first call came after
  // a participant exists (e.g. from a topic's TypeObject registration), a receive thread
  // that discovers a remote endpoint could build a dynamic type from the half-initialised
  // factory and crash (SIGSEGV seen at start-up in the depth sensor and the thruster
  // driver: PDP::check_and_notify_type_discovery -> TypeObjectFactory::build_dynamic_type).
  // Called before any participant, the first call is single threaded. Registering every
  // topic type also keeps 2.9 from logging "DYN_TYPES Error applying annotation to member"
  // when it meets a peer's endpoint of a type this process never registered.
  eprosima::fastrtps::types::TypeObjectFactory::get_instance();
  TopicTraits<msg::DepthGoal>::register_type_object();
  TopicTraits<msg::GoalStatus>::register_type_object();
  TopicTraits<msg::DepthSetpoint>::register_type_object();
  TopicTraits<msg::VehicleState>::register_type_object();
  TopicTraits<msg::ThrustCommand>::register_type_object();
  TopicTraits<msg::ThrusterStatus>::register_type_object();
}

namespace detail {

ParticipantCore::ParticipantCore(const ParticipantOptions& options)
    : profiles_file_(resolve_profiles_file(options.profiles_file)) {
  register_all_type_objects();  // before the participant: see register_all_type_objects()
  const std::string where = "(profiles file '" + profiles_file_ + "', participant profile '" +
                            options.participant_profile + "', domain " +
                            std::to_string(options.domain_id) + ")";
  if (profiles_file_.empty()) {
    throw std::runtime_error(
        std::string("uuv::dds: no XML profiles file given: pass a path or set ") + kProfilesEnvVar);
  }
  if (!std::ifstream(profiles_file_).good()) {
    throw std::runtime_error("uuv::dds: cannot read XML profiles file " + where);
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Loading the same file twice (e.g. it is also in the env variable) is a no-op in 2.9.
  if (factory->load_XML_profiles_file(profiles_file_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("uuv::dds: invalid XML profiles file " + where);
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("uuv::dds: participant profile not found " + where);
  }
  if (!options.name.empty()) {
    qos.name(options.name);
  }
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("uuv::dds: cannot create DomainParticipant " + where);
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    destroy();
    throw std::runtime_error("uuv::dds: cannot create Publisher/Subscriber " + where);
  }
  spdlog::debug("uuv::dds: participant '{}' on domain {} ({})", qos.name().to_string(),
                options.domain_id, profiles_file_);
}

ParticipantCore::~ParticipantCore() { destroy(); }

void ParticipantCore::destroy() noexcept {
  if (participant_ == nullptr) {
    return;
  }
  // Contained entities first (writers, readers, publisher, subscriber, topics), then the
  // participant itself.
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    spdlog::error("uuv::dds: delete_contained_entities failed");
  }
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode_t::RETCODE_OK) {
    spdlog::error("uuv::dds: delete_participant failed");
  }
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_.clear();
}

fdds::Topic* ParticipantCore::create_topic_locked(const std::string& name,
                                                  const std::string& type_name) {
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("uuv::dds: cannot create topic '" + name + "' of type " + type_name);
  }
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace detail

Participant::Participant(const ParticipantOptions& options)
    : domain_id_(options.domain_id), core_(std::make_shared<detail::ParticipantCore>(options)) {}

}  // namespace uuv::dds

// RAII DomainParticipant configured from the stack's XML profiles.
//
// Lifetime: the Fast DDS entities (participant, its one Publisher and one Subscriber, the
// topics) live in a shared core. Participant and every uuv::dds::Publisher<T> /
// Subscriber<T> created from it hold a reference, so an endpoint can never outlive the
// participant it belongs to. When the last reference goes, the core deletes the contained
// entities and then the participant. With ordinary scoping (endpoints declared after the
// Participant) this happens in ~Participant.
#pragma once

#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "uuv/dds/topics.hpp"

namespace uuv::dds {

struct ParticipantOptions {
  ParticipantOptions() = default;
  /// The four fields callers set most (kept as a constructor so that brace-initialisation
  /// with these four does not leave the security / ownership fields "missing").
  ParticipantOptions(uint32_t domain, std::string profiles,
                     std::string profile = std::string(kParticipantProfile),
                     std::string participant_name = {})
      : domain_id(domain),
        profiles_file(std::move(profiles)),
        participant_profile(std::move(profile)),
        name(std::move(participant_name)) {}

  /// DDS domain id; different ids never see each other (tests use their own).
  uint32_t domain_id = 0;
  /// XML profiles file. Empty: the path in $FASTRTPS_DEFAULT_PROFILES_FILE. If both are
  /// empty the constructor throws: without the profiles no endpoint could be created.
  std::string profiles_file;
  /// Participant profile inside the file.
  std::string participant_profile = std::string(kParticipantProfile);
  /// Participant name shown in discovery tools; empty keeps the profile's name.
  std::string name;
  /// DDS-Security keystore made by uuv_keys (security.hpp). Empty: $UUV_SECURITY, and if that
  /// is empty too the participant is open (no security).
  std::string security_dir;
  /// Identity in the keystore (KEYSTORE/enclaves/IDENTITY). Empty: $UUV_SECURITY_IDENTITY,
  /// else `name`.
  std::string identity;
  /// Ownership strength of this participant's writers on the EXCLUSIVE topics (the periodic
  /// ones: thrust_command, vehicle_state, depth_setpoint). Negative: $UUV_OWNERSHIP_STRENGTH,
  /// else 0. The strongest alive writer owns each vehicle's instance.
  int32_t ownership_strength = -1;
  /// Discovery over unicast only (participant.cpp explains why): no multicast listening;
  /// announcements go to 127.0.0.1 and the IPv4 addresses in $UUV_DDS_PEERS
  /// (comma-separated: the other computers of a secured vehicle), to the ports of
  /// participant ids 0..kUnicastPeerIds-1 of the domain. Always on for a secured participant
  /// unless $UUV_DDS_DISCOVERY=multicast; `true` also applies it to an open one (a test's
  /// foreign participant that must reach a secured stack).
  bool unicast_discovery = false;
};

/// Environment of the secured (unicast) discovery, see ParticipantOptions::unicast_discovery.
inline constexpr const char* kPeersEnvVar = "UUV_DDS_PEERS";
inline constexpr const char* kDiscoveryEnvVar = "UUV_DDS_DISCOVERY";
/// Participant ids per peer address that unicast discovery announces to (ports 7410 + 250 *
/// domain + 2 * id): the processes of one domain on one computer, with room for tools.
inline constexpr uint32_t kUnicastPeerIds = 32;

/// Resolves the profiles file: explicit path, else $FASTRTPS_DEFAULT_PROFILES_FILE, else "".
std::string resolve_profiles_file(const std::string& explicit_path);

namespace detail {

/// Shared owner of the Fast DDS entities. Not for direct use: see Participant.
class ParticipantCore {
 public:
  explicit ParticipantCore(const ParticipantOptions& options);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const std::string& profiles_file() const { return profiles_file_; }
  /// The resolved ownership strength (ParticipantOptions::ownership_strength).
  int32_t ownership_strength() const { return ownership_strength_; }
  /// The keystore this participant authenticates with; empty when open.
  const std::string& security_dir() const { return security_dir_; }

  /// Topics whose endpoints get QoS on top of their XML profile: uuv/thrust_command is
  /// EXCLUSIVE ownership on both sides (configs/dds/profiles.xml explains why only it), and
  /// its writers carry this participant's ownership strength. Publisher / Subscriber call
  /// these after reading the profile.
  static bool adjusts_qos(std::string_view topic) { return topic == kExclusiveTopic; }
  void adjust_writer_qos(std::string_view topic, eprosima::fastdds::dds::DataWriterQos& qos) const;
  static void adjust_reader_qos(std::string_view topic, eprosima::fastdds::dds::DataReaderQos& qos);
  static constexpr std::string_view kExclusiveTopic = "uuv/thrust_command";

  /// The topic of message type T (registered and created on first use). Thread safe.
  template <class T>
  eprosima::fastdds::dds::Topic* topic() {
    using Traits = TopicTraits<T>;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string name(Traits::kName);
    if (auto it = topics_.find(name); it != topics_.end()) {
      return it->second;
    }
    const std::string type_name(Traits::kTypeName);
    if (registered_types_.count(type_name) == 0) {
      eprosima::fastdds::dds::TypeSupport type(new typename Traits::PubSubType());
      // Vendor-neutral discovery (idl/Common.idl): announce no Fast DDS TypeObject or
      // TypeInformation even if something in the process registered one; peers that check
      // XTypes 1.3 (Cyclone) reject 2.9's and never match.
      type->auto_fill_type_object(false);
      type->auto_fill_type_information(false);
      if (type.register_type(participant_) != ReturnCode::RETCODE_OK) {
        throw std::runtime_error("uuv::dds: cannot register type " + type_name);
      }
      registered_types_.insert(type_name);
    }
    return create_topic_locked(name, type_name);
  }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  eprosima::fastdds::dds::Topic* create_topic_locked(const std::string& name,
                                                     const std::string& type_name);
  void destroy() noexcept;

  std::string profiles_file_;
  std::string security_dir_;
  int32_t ownership_strength_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::set<std::string> registered_types_;
  /// Logs remote participants discovered / dropped (lease expired) / authenticated, so a
  /// pair that never matches can be told apart from a stack-level rejection (participant.cpp).
  std::unique_ptr<eprosima::fastdds::dds::DomainParticipantListener> discovery_log_;
};

}  // namespace detail

/// A DomainParticipant on one domain, configured from profiles.xml.
/// Throws std::runtime_error (with the file, profile and domain in the message) if the
/// profiles cannot be loaded or any entity cannot be created.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  // Not movable either: a moved-from Participant would have no core (use std::optional).
  Participant(Participant&&) = delete;
  Participant& operator=(Participant&&) = delete;

  uint32_t domain_id() const { return domain_id_; }
  const std::string& profiles_file() const { return core_->profiles_file(); }
  eprosima::fastdds::dds::DomainParticipant* native() const { return core_->participant(); }
  const std::shared_ptr<detail::ParticipantCore>& core() const { return core_; }

 private:
  uint32_t domain_id_;
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace uuv::dds

#include "uuv/dds/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "uuv/dds/security.hpp"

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

namespace {

std::string env_or(const std::string& value, const char* var) {
  if (!value.empty()) return value;
  const char* env = std::getenv(var);
  return env != nullptr ? std::string(env) : std::string();
}

int32_t resolve_strength(int32_t value) {
  if (value >= 0) return value;
  const std::string text = env_or("", kOwnershipStrengthEnvVar);
  if (text.empty()) return 0;
  std::size_t used = 0;
  long n = -1;
  try {
    n = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n < 0 || n > 1000000) {
    throw std::runtime_error(std::string("uuv::dds: $") + kOwnershipStrengthEnvVar + "='" + text +
                             "' is not an ownership strength 0..1000000");
  }
  return static_cast<int32_t>(n);
}

// Remote participants as this one sees them: discovered, dropped (lease expired), removed
// (orderly), authenticated or refused. One line each, with the remote's name, so a secured
// pair that never matches shows WHICH stage it stopped at (no 'authorized' line: the
// handshake; 'dropped' then 'discovered' again: a lease expiry and a new handshake).
// Secured: the last line of defence against a handshake that never completes (the cause this
// participant avoids is explained at use_unicast_discovery): a peer discovered but not
// authenticated after kStallWarnS is reported once, as a warning naming both participants.
class DiscoveryLog final : public fdds::DomainParticipantListener {
 public:
  static constexpr int kStallWarnS = 10;
  DiscoveryLog(std::string self, bool secured) : self_(std::move(self)) {
    if (secured) watcher_ = std::thread([this] { watch(); });
  }
  ~DiscoveryLog() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (watcher_.joinable()) watcher_.join();
  }
  DiscoveryLog(const DiscoveryLog&) = delete;
  DiscoveryLog& operator=(const DiscoveryLog&) = delete;

  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string name = info.info.m_participantName.to_string();
    const std::string guid = prefix(info.info.m_guid.guidPrefix);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      names_[guid] = name;
      if (info.status == S::DISCOVERED_PARTICIPANT) {
        pending_.emplace(guid, Clock::now());
      } else if (info.status != S::CHANGED_QOS_PARTICIPANT) {
        pending_.erase(guid);
      }
    }
    switch (info.status) {
      case S::DISCOVERED_PARTICIPANT:
        spdlog::info("uuv::dds: '{}' discovered participant '{}' ({})", self_, name, guid);
        break;
      case S::DROPPED_PARTICIPANT:
        spdlog::warn("uuv::dds: '{}' dropped participant '{}' ({}): its lease expired", self_, name,
                     guid);
        break;
      case S::REMOVED_PARTICIPANT:
        spdlog::info("uuv::dds: '{}' removed participant '{}' ({}): it left", self_, name, guid);
        break;
      default:
        break;
    }
  }

  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    const std::string guid = prefix(info.guid.guidPrefix);
    std::string name;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = names_.find(guid);
      if (it != names_.end()) name = it->second;
      pending_.erase(guid);
    }
    if (info.status ==
        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      spdlog::info("uuv::dds: '{}' authenticated participant '{}' ({})", self_, name, guid);
    } else {
      spdlog::warn("uuv::dds: '{}' refused participant '{}' ({}): authentication failed", self_,
                   name, guid);
    }
  }

 private:
  static std::string prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
    std::ostringstream s;
    s << p;
    return s.str();
  }
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) {
      for (auto it = pending_.begin(); it != pending_.end();) {
        if (Clock::now() - it->second < std::chrono::seconds(kStallWarnS)) {
          ++it;
          continue;
        }
        spdlog::warn(
            "uuv::dds: '{}' discovered participant '{}' ({}) {} s ago and has not authenticated "
            "it: a "
            "DDS-Security handshake that does not complete (Fast DDS 2.9.1; README: Security)",
            self_, names_[it->first], it->first, kStallWarnS);
        it = pending_.erase(it);  // once per peer
      }
    }
  }
  std::string self_;
  std::mutex mutex_;
  std::map<std::string, std::string> names_;
  std::map<std::string, Clock::time_point> pending_;  ///< discovered, not yet authenticated
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread watcher_;
};

// Unicast-only discovery of a secured participant: why.
// Fast DDS 2.9.1's SecurityManager matches its builtin handshake endpoints for each newly
// discovered participant through ONE shared temporary proxy per kind (the members
// temp_stateless_reader/writer_proxy_data_, cleared, filled and passed to matched_*_add
// without a lock: SecurityManager::match_builtin_endpoints). Discovery runs on the receive
// thread of the port a participant announcement came in on, and with multicast discovery
// every participant receives announcements on two ports (the multicast port and its own
// unicast port, where peers answer a new participant): two peers discovered at the same
// moment on the two threads can overwrite each other's proxy, so one of them never gets
// its handshake reader or writer matched. Its handshake messages then go nowhere or are
// dropped, Fast DDS resends them every second for ever, with no error and no lease expiry
// (both sides keep announcing): exactly the pairs that "discovered each other both ways
// and never authenticated" at start-up (1 launch in 13-20). Upstream replaced the shared
// proxies by pools in 2.9.2 (eProsima/Fast-DDS#3373, commit e5fa64f); Debian 12 ships
// 2.9.1. Without the multicast listener ALL of a participant's discovery and handshake
// traffic arrives on one port, one receive thread: every match_builtin_endpoints call is
// serialised, and a peer's announcement is always processed before the handshake request
// that follows it on the same socket (instead of the request being dropped while the other
// thread still validates the peer: the 1 s resend most secured launches needed).
void use_unicast_discovery(fdds::DomainParticipantQos& qos) {
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.initialPeersList.clear();
  Locator_t any;  // UDPv4, every interface, the participant id's well-known port
  IPLocator::setIPv4(any, 0, 0, 0, 0);
  any.port = 0;
  builtin.metatrafficUnicastLocatorList.push_back(any);
  std::vector<std::string> peers{"127.0.0.1"};
  const std::string extra = env_or("", kPeersEnvVar);
  std::stringstream list(extra);
  for (std::string peer; std::getline(list, peer, ',');) {
    peer.erase(0, peer.find_first_not_of(" \t"));
    peer.erase(peer.find_last_not_of(" \t") + 1);
    if (peer.empty()) continue;
    in_addr addr{};
    if (inet_pton(AF_INET, peer.c_str(), &addr) != 1) {
      throw std::runtime_error(
          std::string("uuv::dds: $") + kPeersEnvVar + "='" + extra + "': '" + peer +
          "' is not an IPv4 address (comma-separated list of the other computers)");
    }
    peers.push_back(peer);
  }
  for (const std::string& peer : peers) {
    Locator_t loc;
    IPLocator::setIPv4(loc, peer);
    loc.port = 0;  // Fast DDS expands it to the ports of participant ids 0..maxInitialPeersRange-1
    builtin.initialPeersList.push_back(loc);
  }
  namespace rtps = eprosima::fastdds::rtps;
  auto& transport = qos.transport();
  bool udp = false;
  for (auto& d : transport.user_transports) {
    if (auto u = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) {
      auto copy = std::make_shared<rtps::UDPv4TransportDescriptor>(*u);
      copy->maxInitialPeersRange = kUnicastPeerIds;
      d = copy;
      udp = true;
    }
  }
  if (!udp) {  // builtin transports only: UDPv4 of our own (DDS-Security uses no SHM data path)
    auto u = std::make_shared<rtps::UDPv4TransportDescriptor>();
    u->maxInitialPeersRange = kUnicastPeerIds;
    transport.user_transports.push_back(u);
    transport.use_builtin_transports = false;
  }
  spdlog::info("uuv::dds: unicast discovery: peers {} (participant ids 0..{}), no multicast",
               extra.empty() ? std::string("127.0.0.1") : "127.0.0.1," + extra,
               kUnicastPeerIds - 1);
}

}  // namespace

namespace detail {

ParticipantCore::ParticipantCore(const ParticipantOptions& options)
    : profiles_file_(resolve_profiles_file(options.profiles_file)),
      security_dir_(env_or(options.security_dir, kSecurityEnvVar)),
      ownership_strength_(resolve_strength(options.ownership_strength)) {
  // Fast DDS 2.9.1's TypeObjectFactory::get_instance() is not thread safe (the singleton is
  // published before its builtin types are registered). The stack registers no TypeObject,
  // but a peer that still announces one makes a receive thread use the factory: create it
  // here, single threaded, before any participant exists.
  eprosima::fastrtps::types::TypeObjectFactory::get_instance();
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
  // Diagnostics: $UUV_FASTDDS_LOG=warning|info shows Fast DDS' own log (e.g. why a secured
  // pair never matched); default: errors only (Fast DDS' default).
  if (const char* lvl = std::getenv("UUV_FASTDDS_LOG"); lvl != nullptr) {
    const std::string l(lvl);
    fdds::Log::SetVerbosity(l == "info"      ? fdds::Log::Info
                            : l == "warning" ? fdds::Log::Warning
                                             : fdds::Log::Error);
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
  if (!security_dir_.empty()) {
    // DDS-Security: this participant's identity from the keystore, checked here so that a
    // missing / expired / foreign file is named instead of Fast DDS' generic failure.
    std::string identity = env_or(options.identity, kSecurityIdentityEnvVar);
    if (identity.empty()) identity = options.name;
    if (identity.empty()) {
      throw SecurityError("uuv::dds: security keystore " + security_dir_ +
                          " given but no identity: set ParticipantOptions::identity or $" +
                          kSecurityIdentityEnvVar);
    }
    const SecurityFiles files = security_files(security_dir_, identity);
    check_identity(files);
    for (auto& [key, value] : security_properties(files)) {
      qos.properties().properties().emplace_back(key, value);
    }
    spdlog::info("uuv::dds: DDS-Security on: identity '{}' from {}", identity, security_dir_);
  } else if (const char* chosen = std::getenv(kSecurityEnvVar);
             chosen != nullptr && options.security_dir.empty()) {
    // $UUV_SECURITY set but empty is the deployments' explicit opt-out (docker/compose*.yaml:
    // UUV_SECURITY=), said at every start like uuv_launch --insecure-open-domain.
    spdlog::warn(
        "uuv::dds: OPEN DDS DOMAIN {} (${} is empty): no authentication, no access control, no "
        "encryption; any participant on the domain can command the thrusters (docs/security.md)",
        options.domain_id, kSecurityEnvVar);
  }
  const std::string discovery = env_or("", kDiscoveryEnvVar);
  if (!discovery.empty() && discovery != "multicast" && discovery != "unicast") {
    throw std::runtime_error(std::string("uuv::dds: $") + kDiscoveryEnvVar + "='" + discovery +
                             "' is not 'unicast' or 'multicast'");
  }
  if (discovery == "unicast" || options.unicast_discovery ||
      (!security_dir_.empty() && discovery != "multicast")) {
    use_unicast_discovery(qos);
  }
  discovery_log_ = std::make_unique<DiscoveryLog>(qos.name().to_string(), !security_dir_.empty());
  // StatusMask::none(): only the participant discovery / authentication callbacks (they
  // ignore the mask); data and QoS events stay with the entities' own listeners.
  participant_ = factory->create_participant(options.domain_id, qos, discovery_log_.get(),
                                             fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw std::runtime_error("uuv::dds: cannot create DomainParticipant " + where +
                             (security_dir_.empty()
                                  ? std::string()
                                  : " with DDS-Security from " + security_dir_ +
                                        " (signatures / permissions rejected: run "
                                        "uuv_keys check " +
                                        security_dir_ + ")"));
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

void ParticipantCore::adjust_writer_qos(std::string_view topic, fdds::DataWriterQos& qos) const {
  if (!adjusts_qos(topic)) return;
  qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  qos.ownership_strength().value = static_cast<uint32_t>(ownership_strength_);
}

void ParticipantCore::adjust_reader_qos(std::string_view topic, fdds::DataReaderQos& qos) {
  if (!adjusts_qos(topic)) return;
  qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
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

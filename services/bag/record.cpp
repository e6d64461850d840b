// uuv_bag record — every topic of topics.hpp (or --topics) to an indexed, chunked MCAP file.
//
// Readers: the QoS class of the topic (periodic -> periodic_lockstep with --clock lockstep),
// from its XML *reader* profile, with two changes that never affect matching:
//   * history KEEP_ALL with large resource limits: a reliable topic loses nothing in the
//     recorder (the writer's own history still bounds what it can repair);
//   * deadline infinite: a reader requesting no deadline matches any writer's offer.
// The participant is the stack's with deeper receive queues (make_participant). Every 10 ms
// (at most a quarter of --chunk-duration) the recording thread takes every sample
// (SampleInfo: source + reception timestamps), serializes it back to CDR with its
// PubSubType (encapsulation header included: byte-identical to what was sent), merges the
// topics by reception time, writes what is older than the hold-back (50 ms, at most half
// the chunk duration; see the recording thread) and closes the open chunk once it is
// --chunk-duration old (also when idle), so a kill -9 loses at most that chunk and the
// hold-back.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "bag.hpp"
#include "uuv/config/default_files.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/mcap/idl.hpp"
#include "uuv/mcap/writer.hpp"
#include "uuv/service/service.hpp"

namespace uuv::bag {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

/// Participant profile of uuv_bag when the stack's profile uses Fast DDS' built-in
/// transports (registered from a string, see bag_participant_profile).
constexpr const char* kBagParticipantProfile = "uuv_bag_participant";

// Receive queues of uuv_bag's transports. uuv_bag is a third party on the lockstep loop,
// which steps as fast as its two ends answer (~1 kHz, ~5 RTPS messages per step) and never
// waits for it: when the scheduler leaves uuv_bag aside for ~0.1 s, Fast DDS' default
// queues (UDP: the OS default socket buffer, ~200 datagrams; SHM: 512 messages) overflow,
// the dropped samples have to be repaired, and by the time uuv_bag's ACKNACK (built from
// heartbeats that waited in the same queue) reaches the writer, the writer's KEEP_LAST
// history may have moved on: samples lost for good. These queues hold seconds of it.
constexpr std::uint32_t kUdpReceiveBuffer = 4 * 1024 * 1024;  // capped by net.core.rmem_max
constexpr std::uint32_t kShmPortQueue = 16384;

/// The participant profile uuv_bag uses: the stack's (kParticipantProfile) with deeper
/// receive queues. The stack's own transport descriptors (profiles.xml: one UDPv4
/// transport) are the XML parser's shared objects, so they are deepened in place and
/// everything else of the profile stays as it is; built-in transports (UDPv4 + SHM) have no
/// descriptor, so they are replaced by the same two, deeper, in a profile of its own that
/// copies the participant's lease.
std::string bag_participant_profile(const std::string& profiles_file) {
  namespace fdds = eprosima::fastdds::dds;
  namespace rtps = eprosima::fastdds::rtps;
  const std::string stack_profile(dds::kParticipantProfile);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const std::string file = dds::resolve_profiles_file(profiles_file);
  fdds::DomainParticipantQos q;
  if (file.empty() || factory->load_XML_profiles_file(file) != ReturnCode::RETCODE_OK ||
      factory->get_participant_qos_from_profile(stack_profile, q) != ReturnCode::RETCODE_OK)
    return stack_profile;  // the Participant reports the problem
  if (!q.transport().user_transports.empty()) {
    for (const auto& t : q.transport().user_transports) {
      if (auto* sock = dynamic_cast<rtps::SocketTransportDescriptor*>(t.get()))
        sock->receiveBufferSize = std::max(sock->receiveBufferSize, kUdpReceiveBuffer);
      if (auto* shm = dynamic_cast<rtps::SharedMemTransportDescriptor*>(t.get()))
        shm->port_queue_capacity(std::max(shm->port_queue_capacity(), kShmPortQueue));
    }
    return stack_profile;
  }
  if (!q.transport().use_builtin_transports) return stack_profile;
  const auto& d = q.wire_protocol().builtin.discovery_config;
  auto dur = [](const eprosima::fastrtps::Duration_t& t) {
    if (t == eprosima::fastrtps::c_TimeInfinite) return std::string("<sec>DURATION_INFINITY</sec>");
    return "<sec>" + std::to_string(t.seconds) + "</sec><nanosec>" + std::to_string(t.nanosec) +
           "</nanosec>";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>"
    << "<dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\"><profiles>"
    << "<transport_descriptors>"
    << "<transport_descriptor><transport_id>uuv_bag_shm</transport_id><type>SHM</type>"
    << "<port_queue_capacity>" << kShmPortQueue << "</port_queue_capacity></transport_descriptor>"
    << "<transport_descriptor><transport_id>uuv_bag_udp</transport_id><type>UDPv4</type>"
    << "<receiveBufferSize>" << kUdpReceiveBuffer << "</receiveBufferSize></transport_descriptor>"
    << "</transport_descriptors>"
    << "<participant profile_name=\"" << kBagParticipantProfile << "\"><rtps>"
    << "<builtin><discovery_config><leaseDuration>" << dur(d.leaseDuration) << "</leaseDuration>"
    << "<leaseAnnouncement>" << dur(d.leaseDuration_announcementperiod) << "</leaseAnnouncement>"
    << "</discovery_config></builtin>"
    << "<userTransports><transport_id>uuv_bag_udp</transport_id><transport_id>uuv_bag_shm</"
       "transport_id>"
    << "</userTransports><useBuiltinTransports>false</useBuiltinTransports>"
    << "</rtps></participant></profiles></dds>";
  const std::string xml = x.str();
  if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode::RETCODE_OK) {
    spdlog::warn("uuv_bag: cannot register the participant profile {}: using {}",
                 kBagParticipantProfile, stack_profile);
    return stack_profile;
  }
  return kBagParticipantProfile;
}

}  // namespace

std::unique_ptr<dds::Participant> make_participant(const Common& c, const std::string& name) {
  dds::ParticipantOptions po;
  po.domain_id = c.domain_id;
  po.profiles_file = c.profiles_file;
  po.name = name;
  po.participant_profile = bag_participant_profile(c.profiles_file);
  return std::make_unique<dds::Participant>(po);
}

dds::QosClass effective_class(dds::QosClass topic_class, bool lockstep) {
  if (lockstep && topic_class == dds::QosClass::kPeriodic) return dds::QosClass::kPeriodicLockstep;
  return topic_class;
}

std::optional<dds::QosClass> class_from_name(const std::string& name) {
  for (auto c : {dds::QosClass::kPeriodic, dds::QosClass::kPeriodicLockstep,
                 dds::QosClass::kCommandState, dds::QosClass::kStatus, dds::QosClass::kPlan}) {
    if (dds::qos_class_name(c) == name) return c;
  }
  return std::nullopt;
}

std::int64_t duration_ns(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return 0;
  return static_cast<std::int64_t>(d.seconds) * 1'000'000'000 +
         static_cast<std::int64_t>(d.nanosec);
}

std::string qos_yaml(bool reliable, bool transient_local, bool exclusive, bool keyed,
                     std::int64_t deadline_ns) {
  std::ostringstream s;
  s << "reliability: " << (reliable ? "true" : "false") << "\n"
    << "durability: " << (transient_local ? "true" : "false") << "\n"
    << "ownership: " << (exclusive ? "true" : "false") << "\n"
    << "keyed: " << (keyed ? "true" : "false") << "\n"
    << "deadline_ns: " << deadline_ns << "\n";
  return s.str();
}

std::map<std::string, std::string> parse_flat_yaml(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  auto trim = [](std::string x) {
    const auto b = x.find_first_not_of(" \t\r");
    const auto e = x.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : x.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    out[trim(line.substr(0, colon))] = trim(line.substr(colon + 1));
  }
  return out;
}

std::string short_type_name(std::string_view scoped) {
  const auto p = scoped.rfind("::");
  return std::string(p == std::string_view::npos ? scoped : scoped.substr(p + 2));
}

namespace {

struct Rec {
  std::uint16_t channel = 0;
  std::int64_t recv_ns = 0;
  std::int64_t src_ns = 0;
  bool durable = false;  ///< transient-local: a late joiner gets it long after it was sent
  std::vector<std::uint8_t> data;
};

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 +
         static_cast<std::int64_t>(t.nanosec());
}

/// Stops the recording thread's wait early (shutdown).
struct Wakeup {
  std::mutex mu;
  std::condition_variable cv;
  bool pending = false;
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mu);
      pending = true;
    }
    cv.notify_one();
  }
};

class TopicReaderBase : public fdds::DataReaderListener {
 public:
  ~TopicReaderBase() override = default;
  virtual std::size_t take(std::vector<Rec>& out) = 0;
  /// Logged, so that a test can wait until every writer it needs recorded is matched.
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (s.current_count_change != 0)
      spdlog::info("{}: {} writer(s) matched", topic, s.current_count);
  }
  std::string topic;
  std::string type_name;
  dds::QosClass qos_class = dds::QosClass::kPeriodic;
  std::uint16_t channel = 0;
  std::uint64_t count = 0;
  std::uint64_t serialize_failures = 0;
  bool durable = false;
  std::atomic<int> matched_{0};
  fdds::DataReader* reader = nullptr;
};

template <class T>
class TopicReader final : public TopicReaderBase {
 public:
  using Traits = dds::TopicTraits<T>;
  TopicReader(dds::Participant& p, const fdds::DataReaderQos& qos, const std::string& vehicle)
      : core_(p.core()), vehicle_(vehicle), payload_(type_.m_typeSize) {
    topic = std::string(Traits::kName);
    type_name = std::string(Traits::kTypeName);
    // No data_available callback: the recording thread polls (see record()).
    reader = core_->subscriber()->create_datareader(core_->topic<T>(), qos, this,
                                                    fdds::StatusMask::subscription_matched());
    if (reader == nullptr)
      throw std::runtime_error("uuv_bag: cannot create the DataReader of " + topic);
  }
  ~TopicReader() override {
    reader->set_listener(nullptr);
    core_->subscriber()->delete_datareader(reader);
  }
  std::size_t take(std::vector<Rec>& out) override {
    std::size_t n = 0;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!vehicle_.empty() && sample_.vehicle_id() != vehicle_) continue;
      payload_.length = 0;
      payload_.pos = 0;
      if (!type_.serialize(&sample_, &payload_)) {
        if (serialize_failures++ < 5) spdlog::warn("{}: cannot serialize a sample, skipped", topic);
        continue;
      }
      Rec r;
      r.channel = channel;
      r.durable = durable;
      r.src_ns = to_ns(info.source_timestamp);
      r.recv_ns = to_ns(info.reception_timestamp);
      if (r.recv_ns <= 0) r.recv_ns = wall_now_ns();
      r.data.assign(payload_.data, payload_.data + payload_.length);
      out.push_back(std::move(r));
      ++n;
    }
    count += n;
    return n;
  }

 private:
  std::shared_ptr<dds::detail::ParticipantCore> core_;
  std::string vehicle_;
  typename Traits::PubSubType type_;
  T sample_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
};

std::string utc_stamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

struct Stats {
  std::uint64_t messages = 0, bytes = 0, payload_bytes = 0;
  double seconds = 0;
  std::uint64_t clamped = 0, lost = 0, serialize_failures = 0;
  std::string error;  ///< why recording stopped early ("" = it did not)
  std::int64_t first_log = 0, last_log = 0;
  std::uint64_t lag_count = 0;  ///< volatile samples (reception - source time)
  double lag_sum_ms = 0, lag_max_ms = 0;
  std::vector<std::pair<std::string, std::uint64_t>> counts, lost_per_topic;
};

void write_report(const std::string& path, const RecordOptions& o, const std::string& file,
                  const Stats& st) {
  if (path.empty()) return;
  const double secs = std::max(st.seconds, 1e-9);
  nlohmann::ordered_json topics = nlohmann::ordered_json::object();
  for (const auto& [topic, n] : st.counts) topics[topic] = n;
  nlohmann::ordered_json lost = nlohmann::ordered_json::object();
  for (const auto& [topic, n] : st.lost_per_topic) lost[topic] = n;
  const nlohmann::ordered_json r = {
      {"service", "bag_record"},
      {"file", file},  // escaped by the library (a file name may hold quotes or backslashes)
      {"compression", o.compression},
      {"messages", st.messages},
      {"bytes_written", st.bytes},
      {"payload_bytes", st.payload_bytes},
      {"duration_s", st.seconds},
      {"log_span_s", st.messages ? 1e-9 * static_cast<double>(st.last_log - st.first_log) : 0.0},
      {"messages_per_s", static_cast<double>(st.messages) / secs},
      {"mb_per_s", static_cast<double>(st.bytes) / 1e6 / secs},
      {"messages_dropped", st.lost + st.serialize_failures},
      {"samples_lost", st.lost},
      {"serialize_failures", st.serialize_failures},
      {"log_time_clamped", st.clamped},
      {"reception_lag_ms",
       {{"mean", st.lag_count ? st.lag_sum_ms / static_cast<double>(st.lag_count) : 0.0},
        {"max", st.lag_max_ms}}},
      {"topics", topics},
      {"samples_lost_per_topic", lost},
      {"cpu_s", service::cpu_seconds()},
      {"rss_bytes", service::resident_bytes()},
      {"error", st.error},
  };
  std::ofstream f(path);
  f << r.dump(2) << '\n';
  if (!f) spdlog::error("cannot write the report {}", path);
}

}  // namespace

int record(const Common& c, const RecordOptions& o) {
  namespace fs = std::filesystem;
  // ---- output file ----
  std::string file = o.output;
  if (file.empty()) {
    const std::string dir = o.output_dir.empty() ? "." : o.output_dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    file = (fs::path(dir) / ("uuv_" + (c.vehicle_id.empty() ? std::string("all") : c.vehicle_id) +
                             "_" + utc_stamp() + ".mcap"))
               .string();
    if (!o.output_dir.empty()) {  // latest.mcap -> the newest recording (best effort)
      const fs::path link = fs::path(dir) / "latest.mcap";
      fs::remove(link, ec);
      fs::create_symlink(fs::path(file).filename(), link, ec);
    }
  }

  // ---- topics ----
  std::vector<std::string> topics = o.topics;
  if (topics.empty())
    for (const auto& t : dds::kAllTopics) topics.emplace_back(t.name);

  mcap::WriterOptions wo;
  wo.compression = o.compression == "none" ? mcap::Compression::None : mcap::Compression::Zstd;
  wo.chunk_duration_ns = static_cast<std::uint64_t>(o.chunk_duration_s * 1e9);
  wo.fsync = o.fsync;
  // A unique_ptr: after a write error (disk full) the writer is destroyed first, then the
  // file is cut back to the end of its last chunk that reached the disk (see below).
  auto writer = std::make_unique<mcap::Writer>(wo);
  writer->open(file, "ros2", "uuv_bag");

  auto part = make_participant(c, "uuv_bag_record");
  Wakeup wake;
  std::vector<std::unique_ptr<TopicReaderBase>> readers;
  std::map<std::string, std::uint16_t> schema_ids;
  for (const auto& topic : topics) {
    with_topic(topic, [&](auto tag) {
      using T = typename decltype(tag)::type;
      using Traits = dds::TopicTraits<T>;
      const dds::QosClass cls = effective_class(Traits::kQos, c.lockstep());
      const std::string reader_profile = dds::profile_name(cls, dds::Role::kReader);
      fdds::DataReaderQos rq;
      if (part->core()->subscriber()->get_datareader_qos_from_profile(reader_profile, rq) !=
          ReturnCode::RETCODE_OK)
        throw std::runtime_error("uuv_bag: no reader profile '" + reader_profile + "' in " +
                                 part->profiles_file());
      dds::detail::ParticipantCore::adjust_reader_qos(Traits::kName, rq);  // EXCLUSIVE ownership
      // The consumers' deadline (what a gap is measured against): realtime periodic =
      // deadline_periods x period; lockstep periodic = max(that, the profile's stall
      // detector); other classes: the profile's.
      std::int64_t deadline = duration_ns(rq.deadline().period);
      if (Traits::kQos == dds::QosClass::kPeriodic) {
        const std::int64_t d = c.deadline().count();
        deadline = c.lockstep() ? std::max(d, deadline) : d;
      }
      const bool reliable = rq.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
      const bool transient = rq.durability().kind != fdds::VOLATILE_DURABILITY_QOS;
      const bool exclusive = rq.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
      rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      rq.resource_limits().max_instances = 32;
      rq.resource_limits().max_samples_per_instance = 20000;  // allocated as needed
      rq.resource_limits().max_samples = 32 * 20000;
      rq.resource_limits().allocated_samples = 256;
      rq.deadline().period = eprosima::fastrtps::c_TimeInfinite;

      const std::string type_name(Traits::kTypeName);
      if (schema_ids.count(type_name) == 0) {
        const std::string idl = mcap::idl::self_contained_idl(config::data_dir() + "/idl",
                                                              short_type_name(type_name) + ".idl");
        schema_ids[type_name] = writer->add_schema(type_name, "omgidl", idl);
      }
      std::map<std::string, std::string> meta;
      meta["qos"] = qos_yaml(reliable, transient, exclusive, true, deadline);
      meta["qos_class"] = std::string(dds::qos_class_name(cls));
      meta["reader_profile"] = reader_profile;
      meta["writer_profile"] = dds::profile_name(cls, dds::Role::kWriter);
      if (!c.vehicle_id.empty()) meta["vehicle_id"] = c.vehicle_id;
      auto r = std::make_unique<TopicReader<T>>(*part, rq, c.vehicle_id);
      r->qos_class = cls;
      r->durable = transient;
      r->channel = writer->add_channel(topic, schema_ids[type_name], "cdr", meta);
      readers.push_back(std::move(r));
    });
  }
  spdlog::info("recording {} topic(s) on domain {} ({} clock, {} vehicle(s)) to {}", readers.size(),
               c.domain_id, c.clock, c.vehicle_id.empty() ? std::string("all") : c.vehicle_id,
               file);

  // ---- recording thread ----
  // Every `tick` it takes what every reader has and merges it by reception time. A sample
  // is written once it is `holdback` old: a sample of another topic that was received
  // before it but was not takeable yet at the previous tick (still in that reader's queue,
  // or held back by reliability until an earlier one was repaired) then still goes first.
  // Only a sample that becomes takeable later than that is out of order; it is written at
  // the last written log_time (counted as clamped). So the file's order is the order of
  // reception, across topics too (a ThrustCommand comes after the state it answers).
  std::atomic<bool> stop{false};
  Stats st;
  std::string failure;
  // The end of the last chunk (and its message indexes) known to be on disk: every chunk the
  // writer closed without an error was flushed (Writer::sync). Updated by the recording thread
  // only; read after it joined.
  std::uint64_t synced_bytes = 0, synced_messages = 0;
  std::uint32_t synced_chunks = 0;
  const auto note_synced = [&] {
    if (writer->chunk_count() == synced_chunks) return;
    synced_chunks = writer->chunk_count();
    synced_bytes = writer->bytes_written();
    synced_messages = writer->messages_in_closed_chunks();  // not st.messages: see there
  };
  const auto chunk_age =
      std::chrono::nanoseconds(static_cast<std::int64_t>(o.chunk_duration_s * 1e9));
  const auto tick =
      std::min<std::chrono::nanoseconds>(chunk_age / 4, std::chrono::milliseconds(10));
  const std::int64_t holdback_ns = std::min<std::int64_t>(chunk_age.count() / 2, 50'000'000);
  const auto t_start = std::chrono::steady_clock::now();
  std::thread worker([&] {
    std::vector<Rec> pending;
    std::map<std::uint16_t, std::uint32_t> seqs;
    std::int64_t last_log = 0;
    bool chunk_open = false;
    auto open_since = std::chrono::steady_clock::now();
    try {
      for (;;) {
        const bool stopping = stop.load();
        {
          std::unique_lock<std::mutex> lock(wake.mu);
          if (!stopping) wake.cv.wait_for(lock, tick, [&] { return wake.pending || stop.load(); });
          wake.pending = false;
        }
        const std::int64_t taken_at = wall_now_ns();
        const std::size_t before = pending.size();
        for (auto& r : readers) r->take(pending);
        if (pending.size() != before)
          std::stable_sort(pending.begin(), pending.end(),
                           [](const Rec& a, const Rec& b) { return a.recv_ns < b.recv_ns; });
        const auto now = std::chrono::steady_clock::now();
        std::size_t n = 0;
        for (; n < pending.size(); ++n) {
          const Rec& r = pending[n];
          if (!stopping && r.recv_ns > taken_at - holdback_ns) break;
          std::int64_t log = r.recv_ns;
          if (log < last_log) {  // became takeable more than `holdback` after its reception
            log = last_log;
            ++st.clamped;
          }
          last_log = log;
          if (st.messages == 0) st.first_log = log;
          st.last_log = log;
          ++st.messages;
          st.payload_bytes += r.data.size();
          if (!r.durable) {
            const double lag_ms = 1e-6 * static_cast<double>(r.recv_ns - r.src_ns);
            ++st.lag_count;
            st.lag_sum_ms += lag_ms;
            st.lag_max_ms = std::max(st.lag_max_ms, lag_ms);
          }
          writer->write(r.channel, ++seqs[r.channel], static_cast<std::uint64_t>(log),
                        static_cast<std::uint64_t>(std::max<std::int64_t>(r.src_ns, 0)), r.data);
          note_synced();  // write() closes a full chunk itself
          if (!chunk_open) {
            chunk_open = true;
            open_since = now;
          }
        }
        pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(n));
        if (chunk_open && now - open_since >= chunk_age) {
          writer->flush_chunk();
          note_synced();
          chunk_open = false;
        }
        if (stopping) break;
      }
    } catch (const std::exception& e) {
      failure = e.what();
      dds::request_shutdown();
    }
  });

  if (o.duration_s > 0) {
    dds::wait_for_shutdown(
        std::chrono::milliseconds(static_cast<std::int64_t>(o.duration_s * 1e3)));
  } else {
    dds::wait_for_shutdown();
  }
  stop.store(true);
  wake.notify();
  worker.join();
  for (auto& r : readers) {
    st.counts.emplace_back(r->topic, r->count);
    st.serialize_failures += r->serialize_failures;
    fdds::SampleLostStatus s;
    const std::uint64_t lost = r->reader->get_sample_lost_status(s) == ReturnCode::RETCODE_OK
                                   ? static_cast<std::uint64_t>(s.total_count)
                                   : 0;
    st.lost += lost;
    st.lost_per_topic.emplace_back(r->topic, lost);
  }
  readers.clear();
  part.reset();
  if (!failure.empty()) {
    // A write error (e.g. the disk is full): stop writing. Whatever the writer still has
    // half-written (a chunk cut by ENOSPC, a summary) is cut off, so that the file ends with
    // its last complete chunk: every reader scans it to there, `uuv_bag recover` indexes it.
    // The dive does not depend on the recorder: it leaves the DDS domain and exits 1.
    try {
      writer.reset();  // its close() may fail again or write a partial tail: cut below
    } catch (const std::exception&) {
    }
    const bool cut = ::truncate(file.c_str(), static_cast<off_t>(synced_bytes)) == 0;
    const bool enospc = failure.find(std::strerror(ENOSPC)) != std::string::npos;
    spdlog::error("recording STOPPED{}: {}", enospc ? " (disk full)" : "", failure);
    spdlog::error(
        "{}: {} messages in {} complete chunks ({} bytes) kept{}; it reads to its last complete "
        "chunk, "
        "`uuv_bag recover {} OUT.mcap` writes an indexed copy",
        file, synced_messages, synced_chunks, synced_bytes,
        cut ? "" : fmt::format(" (could not cut the partial tail: {})", std::strerror(errno)),
        file);
    st.bytes = synced_bytes;
    st.messages = synced_messages;
    st.error = failure;
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    write_report(o.report, o, file, st);
    return 1;
  }
  writer->close();
  st.bytes = writer->bytes_written();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  spdlog::info(
      "recorded {} messages in {} chunks, {} bytes, {:.1f} s to {}{}", st.messages,
      writer->chunk_count(), st.bytes, st.seconds, file,
      st.lost ? fmt::format(" ({} samples reported lost by DDS)", st.lost) : std::string());
  write_report(o.report, o, file, st);
  return 0;
}

}  // namespace uuv::bag

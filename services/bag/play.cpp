// uuv_bag play — republish a recording.
//
// Realtime (default): every recorded message of the selected topics is written on its topic
// with the recorded QoS class (channel metadata qos_class; periodic topics recorded in
// lockstep keep periodic_lockstep), at the recorded log_time spacing divided by --rate.
//
// --lockstep: deterministic replay of a lockstep recording into a controller started alone
// (--clock lockstep), so that it recomputes the recorded commands exactly. The lockstep
// controller answers a state once the generator's watermark (DepthPlan.final_through_ns) has
// reached the state's stamp, with the plan decision that is the reference at that stamp; its
// law has no other state. Every recorded ThrustCommand names the state it answers
// (state_seq), so the replay is driven by the recorded commands in the order the controller
// published them (source time stamp, then seq) — never by the order in which the recorder
// happened to receive the topics:
//   for each recorded command answering state s (stamp t):
//     1. write, in seq order, every recorded plan sample not written yet up to the first one
//        whose watermark reaches t: the decisions that can apply to t (a later sample's new
//        plan starts after that watermark, so it cannot);
//     2. wait until the controller has acknowledged them (reliable);
//     3. write state s (once per recorded answer: the simulator republishes state 0 until
//        its first answer, and every copy the controller answered was answered again);
//     4. wait for the controller's command answering s, bounded by --step-timeout.
// Commands answering no state (state_seq 0: FAILSAFE_NO_STATE) are not replayed. A realtime
// recording carries no watermark (0): it cannot be replayed in lockstep (an error).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cinttypes>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <mutex>
#include <set>
#include <thread>

#include "bag.hpp"
#include "uuv/dds/endpoint.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/mcap/reader.hpp"

namespace uuv::bag {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

/// Decodes a recorded CDR payload into T with the generated PubSubType.
template <class T>
class Decoder {
 public:
  bool decode(const std::uint8_t* data, std::size_t size, T& out) {
    if (payload_.max_size < size) payload_.reserve(static_cast<std::uint32_t>(size));
    std::memcpy(payload_.data, data, size);
    payload_.length = static_cast<std::uint32_t>(size);
    payload_.pos = 0;
    return type_.deserialize(&payload_, &out);
  }

 private:
  typename dds::TopicTraits<T>::PubSubType type_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_{type_.m_typeSize};
};

class WriterBase {
 public:
  virtual ~WriterBase() = default;
  virtual bool write(const std::uint8_t* data, std::size_t size) = 0;
  /// Waits until every matched reader acknowledged everything written (reliable).
  bool wait_acked(double timeout_s) {
    const auto ns = static_cast<std::int64_t>(timeout_s * 1e9);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ns / 1'000'000'000),
               static_cast<std::uint32_t>(ns % 1'000'000'000))) == ReturnCode::RETCODE_OK;
  }
  int matched() const {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  std::string topic;
  std::uint64_t written = 0, failed = 0;

 protected:
  fdds::DataWriter* writer_ = nullptr;
};

template <class T>
class Writer final : public WriterBase {
 public:
  using Traits = dds::TopicTraits<T>;
  Writer(dds::Participant& p, dds::QosClass cls, const Common& c) : core_(p.core()) {
    topic = std::string(Traits::kName);
    const std::string profile = dds::profile_name(cls, dds::Role::kWriter);
    fdds::DataWriterQos q;
    if (core_->publisher()->get_datawriter_qos_from_profile(profile, q) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("uuv_bag: no writer profile '" + profile + "' in " +
                               p.profiles_file());
    core_->adjust_writer_qos(Traits::kName, q);  // EXCLUSIVE ownership (participant.hpp)
    // Deadline offered like the stack's own writers (offered <= requested of every reader).
    if (cls == dds::QosClass::kPeriodic) q.deadline().period = dds::to_duration(c.deadline());
    if (cls == dds::QosClass::kPeriodicLockstep)
      q.deadline().period = dds::to_duration(std::min<std::chrono::nanoseconds>(
          c.deadline(), std::chrono::nanoseconds(duration_ns(q.deadline().period))));
    // Writer-side only (no effect on matching): a deeper history, so a reliable reader can
    // still get a sample repaired after the player wrote the next ones.
    if (q.durability().kind == fdds::VOLATILE_DURABILITY_QOS) {
      q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 64;
      q.resource_limits().max_samples_per_instance = 64;
      q.resource_limits().max_samples = 64 * 32;
    }
    // Fast repair of a sample a reliable reader missed (--lockstep waits for every answer).
    q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 5'000'000);
    writer_ = core_->publisher()->create_datawriter(core_->topic<T>(), q, nullptr,
                                                    fdds::StatusMask::none());
    if (writer_ == nullptr)
      throw std::runtime_error("uuv_bag: cannot create the DataWriter of " + topic);
  }
  ~Writer() override { core_->publisher()->delete_datawriter(writer_); }
  bool write(const std::uint8_t* data, std::size_t size) override {
    if (!dec_.decode(data, size, sample_)) {
      ++failed;
      return false;
    }
    const bool ok = writer_->write(&sample_);
    ok ? ++written : ++failed;
    return ok;
  }

 private:
  std::shared_ptr<dds::detail::ParticipantCore> core_;
  Decoder<T> dec_;
  T sample_;
};

std::unique_ptr<WriterBase> make_writer(dds::Participant& p, const std::string& topic,
                                        dds::QosClass cls, const Common& c) {
  std::unique_ptr<WriterBase> w;
  with_topic(topic, [&](auto tag) {
    w = std::make_unique<Writer<typename decltype(tag)::type>>(p, cls, c);
  });
  return w;
}

dds::QosClass recorded_class(const mcap::Channel& ch) {
  if (auto it = ch.metadata.find("qos_class"); it != ch.metadata.end())
    if (auto cls = class_from_name(it->second)) return *cls;
  for (const auto& t : dds::kAllTopics)
    if (t.name == ch.topic) return t.qos;
  return dds::QosClass::kPeriodic;
}

/// Sleeps until `t`, waking early (false) on shutdown.
bool sleep_until(Clock::time_point t) {
  for (;;) {
    if (dds::shutdown_requested()) return false;
    const auto left = t - Clock::now();
    if (left <= Clock::duration::zero()) return true;
    if (left > std::chrono::milliseconds(3)) {
      dds::wait_for_shutdown(std::chrono::duration_cast<std::chrono::milliseconds>(left) -
                             std::chrono::milliseconds(2));
    } else {
      std::this_thread::sleep_until(t);
    }
  }
}

bool wait_matched(const std::vector<WriterBase*>& ws, double timeout_s,
                  const std::function<bool()>& extra = {}) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(timeout_s));
  for (;;) {
    bool all = !extra || extra();
    for (auto* w : ws) all = all && w->matched() > 0;
    if (all) return true;
    if (Clock::now() >= end || dds::shutdown_requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// ---- realtime -------------------------------------------------------------------------

int play_realtime(const Common& c, const PlayOptions& o, mcap::Reader& r) {
  std::set<std::string> wanted(o.topics.begin(), o.topics.end());
  auto part = make_participant(c, "uuv_bag_play");
  std::map<std::string, std::unique_ptr<WriterBase>> by_topic;
  std::map<std::uint16_t, WriterBase*> by_channel;
  for (const auto& [id, ch] : r.channels()) {
    if (!wanted.empty() && wanted.count(ch.topic) == 0) continue;
    auto& w = by_topic[ch.topic];
    if (!w) {
      w = make_writer(*part, ch.topic, recorded_class(ch), c);
      if (!w) {
        spdlog::warn("topic {} is not a topic of this stack: not played", ch.topic);
        by_topic.erase(ch.topic);
        continue;
      }
      spdlog::info("playing {} as QoS class {}", ch.topic, dds::qos_class_name(recorded_class(ch)));
    }
    by_channel[id] = w.get();
  }
  if (by_channel.empty()) {
    spdlog::error("nothing to play in {}", o.file);
    return 1;
  }
  std::vector<WriterBase*> ws;
  for (auto& [t, w] : by_topic) ws.push_back(w.get());
  if (!wait_matched(ws, o.wait_match_s))
    for (auto* w : ws)
      if (w->matched() == 0)
        spdlog::warn("{}: no subscriber after {:g} s, playing anyway", w->topic, o.wait_match_s);

  std::vector<mcap::Message> msgs = r.read_all(mcap::ReadOrder::LogTime);
  if (msgs.empty() && !r.error().empty()) {
    spdlog::error("{}: {}", o.file, r.error());
    return 1;
  }
  msgs.erase(
      std::remove_if(msgs.begin(), msgs.end(),
                     [&](const mcap::Message& m) { return by_channel.count(m.channel_id) == 0; }),
      msgs.end());
  if (msgs.empty()) {
    spdlog::error("no messages of the selected topics in {}", o.file);
    return 1;
  }
  const std::uint64_t start =
      msgs.front().log_time + static_cast<std::uint64_t>(o.start_offset_s * 1e9);
  std::uint64_t loops = 0;
  do {
    const auto wall0 = Clock::now();
    for (const auto& m : msgs) {
      if (m.log_time < start) continue;
      const auto due = wall0 + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                   static_cast<double>(m.log_time - start) / o.rate));
      if (!sleep_until(due)) break;
      by_channel[m.channel_id]->write(m.data.data(), m.data.size());
    }
    ++loops;
  } while (o.loop && !dds::shutdown_requested());
  for (auto* w : ws) spdlog::info("{}: {} written, {} failed", w->topic, w->written, w->failed);
  spdlog::info("played {} ({} pass(es))", o.file, loops);
  return 0;
}

// ---- lockstep -------------------------------------------------------------------------

struct Wakeup {
  std::mutex mu;
  std::condition_variable cv;
  bool pending = false;
};

class CommandReader final : public fdds::DataReaderListener {
 public:
  CommandReader(dds::Participant& p, Wakeup& w) : core_(p.core()), wake_(w) {
    fdds::DataReaderQos q;
    const std::string profile =
        dds::profile_name(dds::QosClass::kPeriodicLockstep, dds::Role::kReader);
    if (core_->subscriber()->get_datareader_qos_from_profile(profile, q) != ReturnCode::RETCODE_OK)
      throw std::runtime_error("uuv_bag: no reader profile " + profile);
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.resource_limits().max_instances = 32;
    q.resource_limits().max_samples_per_instance = 20000;  // allocated as needed
    q.resource_limits().max_samples = 32 * 20000;
    q.resource_limits().allocated_samples = 256;
    q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
    dds::detail::ParticipantCore::adjust_reader_qos(dds::TopicTraits<msg::ThrustCommand>::kName,
                                                    q);  // EXCLUSIVE, as the controller's writer
    reader_ = core_->subscriber()->create_datareader(core_->topic<msg::ThrustCommand>(), q, this,
                                                     fdds::StatusMask::data_available());
    if (reader_ == nullptr)
      throw std::runtime_error("uuv_bag: cannot create the ThrustCommand reader");
  }
  ~CommandReader() override {
    reader_->set_listener(nullptr);
    core_->subscriber()->delete_datareader(reader_);
  }
  void on_data_available(fdds::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(wake_.mu);
      wake_.pending = true;
    }
    wake_.cv.notify_one();
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  /// Takes everything available into `out`.
  void take(std::vector<msg::ThrustCommand>& out) {
    msg::ThrustCommand m;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&m, &info) == ReturnCode::RETCODE_OK)
      if (info.valid_data) out.push_back(m);
  }

 private:
  std::shared_ptr<dds::detail::ParticipantCore> core_;
  Wakeup& wake_;
  fdds::DataReader* reader_ = nullptr;
};

const char* mode_name(msg::ControllerMode m) {
  static const char* names[] = {"IDLE", "TRACKING", "HOLD", "FAILSAFE_NO_STATE",
                                "FAILSAFE_NO_SETPOINT"};
  const auto i = static_cast<std::size_t>(m);
  return i < 5 ? names[i] : "?";
}

/// A recorded ThrustCommand that answered a state: what the replay reproduces.
struct Answer {
  std::uint64_t publish_time = 0;
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::int64_t state_stamp_ns = 0;
};

/// A recorded plan sample: its watermark decides when it must be in the controller.
struct RecordedPlan {
  const mcap::Message* message = nullptr;
  std::int64_t final_through_ns = 0;
};

int play_lockstep(const Common& c, const PlayOptions& o, mcap::Reader& r) {
  const std::string st_topic(dds::TopicTraits<msg::VehicleState>::kName);
  const std::string plan_topic(dds::TopicTraits<msg::DepthPlan>::kName);
  const std::string cmd_topic(dds::TopicTraits<msg::ThrustCommand>::kName);
  std::set<std::uint16_t> st_ch;
  std::set<std::uint16_t> plan_ch;
  std::set<std::uint16_t> cmd_ch;
  for (const auto& [id, ch] : r.channels()) {
    if (ch.topic == st_topic) st_ch.insert(id);
    if (ch.topic == plan_topic) plan_ch.insert(id);
    if (ch.topic == cmd_topic) cmd_ch.insert(id);
  }
  if (st_ch.empty()) {
    spdlog::error("{} has no {} channel: nothing to replay", o.file, st_topic);
    return 1;
  }
  std::vector<mcap::Message> msgs = r.read_all(mcap::ReadOrder::LogTime);
  if (msgs.empty() && !r.error().empty()) {
    spdlog::error("{}: {}", o.file, r.error());
    return 1;
  }
  const std::uint64_t start = (msgs.empty() ? 0 : msgs.front().log_time) +
                              static_cast<std::uint64_t>(o.start_offset_s * 1e9);

  // The vehicle: --vehicle-id, else the only one whose states were recorded.
  Decoder<msg::VehicleState> st_dec;
  Decoder<msg::DepthPlan> plan_dec;
  Decoder<msg::ThrustCommand> cmd_dec;
  msg::VehicleState st;
  msg::DepthPlan plan;
  msg::ThrustCommand cmd;
  std::string vehicle = c.vehicle_id;
  if (vehicle.empty()) {
    std::set<std::string> ids;
    for (const auto& m : msgs)
      if (st_ch.count(m.channel_id) && st_dec.decode(m.data.data(), m.data.size(), st))
        ids.insert(st.vehicle_id().to_string());
    if (ids.size() > 1) {
      spdlog::error("{} holds states of {} vehicles: choose one with --vehicle-id", o.file,
                    ids.size());
      return 1;
    }
    if (!ids.empty()) vehicle = *ids.begin();
  }

  // States by seq (one copy: the simulator's copies of a state are identical), plans by seq
  // (transient local: the recorder may hold a sample twice), the recorded answers in the
  // order the controller published them.
  std::map<std::uint64_t, const mcap::Message*> states_by_seq;
  std::map<std::uint64_t, RecordedPlan> plans_by_seq;
  std::vector<Answer> answers;
  std::uint64_t undecodable = 0;
  for (const auto& m : msgs) {
    if (st_ch.count(m.channel_id)) {
      if (m.log_time < start) continue;
      if (!st_dec.decode(m.data.data(), m.data.size(), st)) {
        ++undecodable;
      } else if (st.vehicle_id() == vehicle) {
        states_by_seq.emplace(st.seq(), &m);
      }
    } else if (plan_ch.count(m.channel_id)) {  // every plan: the one active at --start is older
      if (!plan_dec.decode(m.data.data(), m.data.size(), plan)) {
        ++undecodable;
      } else if (plan.vehicle_id() == vehicle) {
        plans_by_seq.emplace(plan.seq(), RecordedPlan{&m, plan.final_through_ns()});
      }
    } else if (cmd_ch.count(m.channel_id)) {
      if (m.log_time < start) continue;
      if (!cmd_dec.decode(m.data.data(), m.data.size(), cmd)) {
        ++undecodable;
      } else if (cmd.vehicle_id() == vehicle && cmd.state_seq() != 0) {
        answers.push_back({m.publish_time, cmd.seq(), cmd.state_seq(), cmd.state_stamp_ns()});
      }
    }
  }
  if (undecodable)
    spdlog::warn("{}: {} recorded samples could not be decoded (skipped)", o.file, undecodable);
  std::stable_sort(answers.begin(), answers.end(), [](const Answer& a, const Answer& b) {
    return a.publish_time != b.publish_time ? a.publish_time < b.publish_time : a.seq < b.seq;
  });
  if (answers.empty()) {
    spdlog::error(
        "{} has no recorded ThrustCommands answering states of '{}': nothing to reproduce", o.file,
        vehicle);
    return 1;
  }
  const bool has_watermark =
      std::any_of(plans_by_seq.begin(), plans_by_seq.end(),
                  [](const auto& p) { return p.second.final_through_ns > 0; });
  if (!has_watermark) {
    spdlog::error(
        "{}: its plans carry no lockstep watermark (a realtime recording, or no uuv/depth_plan "
        "recorded): play --lockstep replays lockstep recordings only",
        o.file);
    return 1;
  }
  spdlog::info("replaying vehicle '{}': {} states, {} plan samples, {} recorded answers", vehicle,
               states_by_seq.size(), plans_by_seq.size(), answers.size());

  auto part = make_participant(c, "uuv_bag_play");
  Writer<msg::VehicleState> states(*part, dds::QosClass::kPeriodicLockstep, c);
  Writer<msg::DepthPlan> plans(*part, dds::QosClass::kPlan, c);
  Wakeup wake;
  CommandReader commands(*part, wake);
  if (!wait_matched({&states, &plans}, o.wait_match_s, [&] { return commands.matched() > 0; })) {
    spdlog::error(
        "no controller matched within {:g} s (states {}, plans {}, commands {} matched) on domain "
        "{}",
        o.wait_match_s, states.matched(), plans.matched(), commands.matched(), c.domain_id);
    return 1;
  }

  std::vector<msg::ThrustCommand> got;
  std::map<std::uint64_t, std::uint64_t> got_per_seq;
  std::map<std::uint64_t, std::uint64_t> expected_per_seq;
  std::uint64_t timeouts = 0;
  std::uint64_t ack_timeouts = 0;
  std::uint64_t missing_states = 0;
  std::uint64_t expected_total = 0;
  std::uint64_t after_end = 0;
  std::uint64_t states_written = 0;
  auto absorb = [&] {
    const std::size_t before = got.size();
    commands.take(got);
    for (std::size_t i = before; i < got.size(); ++i) ++got_per_seq[got[i].state_seq()];
  };
  auto wait_for = [&](std::uint64_t seq) {
    const std::uint64_t need = ++expected_per_seq[seq];
    ++expected_total;
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(o.step_timeout_s));
    for (;;) {
      absorb();
      if (got_per_seq[seq] >= need) return true;
      if (dds::shutdown_requested()) return false;
      if (Clock::now() >= end) {
        if (timeouts++ < 5)
          spdlog::warn("no ThrustCommand for state seq {} within {:g} s", seq, o.step_timeout_s);
        return false;
      }
      std::unique_lock<std::mutex> lock(wake.mu);
      wake.cv.wait_until(lock, end, [&] { return wake.pending; });
      wake.pending = false;
    }
  };
  // A plan sample is acknowledged before the next is written: the writer keeps the last one
  // per vehicle (plan class), and the controller must take every decision in order.
  auto write_plan = [&](const mcap::Message& m) {
    plans.write(m.data.data(), m.data.size());
    if (!plans.wait_acked(o.step_timeout_s) && ack_timeouts++ < 5)
      spdlog::warn("a plan sample was not acknowledged by the controller within {:g} s",
                   o.step_timeout_s);
  };

  const auto t0 = Clock::now();
  auto next_plan = plans_by_seq.begin();
  std::int64_t written_through_ns = -1;
  const std::uint64_t last_state = states_by_seq.empty() ? 0 : states_by_seq.rbegin()->first;
  for (const Answer& a : answers) {
    if (dds::shutdown_requested()) break;
    if (a.state_seq > last_state) {  // the recording ends before that state (see README)
      ++after_end;
      continue;
    }
    const auto st_it = states_by_seq.find(a.state_seq);
    if (st_it == states_by_seq.end()) {  // the recorder missed it: this answer cannot be replayed
      if (missing_states++ < 5)
        spdlog::warn("state seq {} is answered in the recording but not recorded", a.state_seq);
      continue;
    }
    while (written_through_ns < a.state_stamp_ns && next_plan != plans_by_seq.end()) {
      write_plan(*next_plan->second.message);
      written_through_ns = next_plan->second.final_through_ns;
      ++next_plan;
    }
    states.write(st_it->second->data.data(), st_it->second->data.size());
    ++states_written;
    wait_for(a.state_seq);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // stragglers (e.g. duplicates)
  absorb();
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();

  if (!o.commands_csv.empty()) {
    std::FILE* f = std::fopen(o.commands_csv.c_str(), "w");
    if (f == nullptr) {
      spdlog::error("cannot write {}", o.commands_csv);
      return 1;
    }
    std::fprintf(f,
                 "vehicle_id,stamp_ns,seq,heave_force_n,mode,s_mps,state_seq,state_step_k,state_"
                 "stamp_ns,setpoint_seq\n");
    for (const auto& k : got)
      std::fprintf(f,
                   "%s,%" PRId64 ",%" PRIu64 ",%.17g,%s,%.17g,%" PRIu64 ",%" PRIu64 ",%" PRId64
                   ",%" PRIu64 "\n",
                   k.vehicle_id().c_str(), k.stamp_ns(), k.seq(), k.heave_force_n(),
                   mode_name(k.mode()), k.s_mps(), k.state_seq(), k.state_step_k(),
                   k.state_stamp_ns(), k.setpoint_seq());
    std::fclose(f);
  }
  std::uint64_t answered = 0;
  for (const auto& k : got) answered += k.state_seq() != 0;
  std::printf("play --lockstep: %" PRIu64 " states written, %" PRIu64 " plan samples, %" PRIu64
              " answers received for %" PRIu64 " expected (%zu commands in all), %" PRIu64
              " timeouts, %" PRIu64 " unacknowledged plan samples, %" PRIu64
              " recorded answers without their state, %" PRIu64
              " answering states after the last recorded one, %.2f s\n",
              states_written, plans.written, answered, expected_total, got.size(), timeouts,
              ack_timeouts, missing_states, after_end, secs);
  return timeouts == 0 && missing_states == 0 ? 0 : 3;
}

}  // namespace

int play(const Common& c, const PlayOptions& o) {
  mcap::Reader r;
  if (!r.open(o.file)) {
    spdlog::error("{}: {}", o.file, r.error());
    return 1;
  }
  if (!r.used_summary()) spdlog::warn("{}: no valid summary, read by a linear scan", o.file);
  return o.lockstep ? play_lockstep(c, o, r) : play_realtime(c, o, r);
}

}  // namespace uuv::bag

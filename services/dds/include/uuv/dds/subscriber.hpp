// Typed DataReader for one topic of topics.hpp, with its own listener (see qos_events.hpp),
// non-blocking take operations and a WaitSet-based wait with timeout.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "uuv/dds/endpoint.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/qos_events.hpp"
#include "uuv/dds/topics.hpp"

namespace uuv::dds {

/// DDS GUID of a writer (12-byte participant prefix + 4-byte entity id): who wrote a sample.
using WriterGuid = std::array<std::uint8_t, 16>;

/// DDS metadata of a received sample (wall-clock DDS timestamps; control uses stamp_ns).
/// `writer` identifies the DataWriter (SampleInfo::sample_identity.writer_guid()), so an
/// input guard can keep per-writer sequence/stamp state; `writer_seq` is that writer's RTPS
/// sequence number of the sample (1, 2, ...; gaps = samples this reader never got).
struct SampleMeta {
  int64_t source_timestamp_ns = 0;     ///< writer's DDS source timestamp
  int64_t reception_timestamp_ns = 0;  ///< local reception timestamp
  WriterGuid writer{};                 ///< GUID of the writer
  int64_t writer_seq = 0;              ///< the writer's RTPS sequence number of the sample
};

/// Receives uuv::msg types from their topic with the XML profile of their QoS class.
/// take_*() and wait() are meant for ONE consumer thread; interrupt() and counters() may be
/// called from any thread. The optional data callback runs on a Fast DDS thread (same rules
/// as the QoS event callback: short, non-blocking; typically it just wakes the consumer),
/// and only after listen(): a sample can arrive while create_datareader is still running, and
/// a callback that reached the subscriber through its holder (an std::optional being
/// emplaced) would use an object not yet built (reader_ still null).
template <class T>
class Subscriber {
 public:
  using Traits = TopicTraits<T>;
  using DataCallback = std::function<void()>;

  explicit Subscriber(Participant& participant, EndpointOptions options = {},
                      DataCallback on_data = {})
      : core_(participant.core()),
        profile_(endpoint_profile<T>(options, Role::kReader)),
        vehicle_id_(options.vehicle_id),
        sink_(std::make_unique<detail::EventSink>(std::string(Traits::kName), "reader",
                                                  std::move(options.on_event))),
        listener_(std::make_unique<detail::ReaderListener>(*sink_, std::move(on_data))) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic* topic = core_->topic<T>();
    fdds::StatusMask mask = fdds::StatusMask::subscription_matched()
                            << fdds::StatusMask::requested_deadline_missed()
                            << fdds::StatusMask::requested_incompatible_qos()
                            << fdds::StatusMask::liveliness_changed()
                            << fdds::StatusMask::sample_lost();
    if (listener_->has_data_callback()) {
      mask << fdds::StatusMask::data_available();
    }
    {
      fdds::DataReaderQos qos;
      if (core_->subscriber()->get_datareader_qos_from_profile(profile_, qos) ==
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        qos.type_consistency().representation.m_value = {
            kDataRepresentation};                      // explicit XCDR1 (endpoint.hpp)
        core_->adjust_reader_qos(Traits::kName, qos);  // ownership (participant.hpp)
        if (options.deadline) qos.deadline().period = to_duration(*options.deadline);
        if (options.history_depth) {
          const int32_t n = *options.history_depth;
          qos.history().depth = n;
          qos.resource_limits().max_samples_per_instance = n;
          // Fast DDS requires max_samples >= max_instances * max_samples_per_instance.
          qos.resource_limits().max_samples =
              std::max(qos.resource_limits().max_samples, qos.resource_limits().max_instances * n);
        }
        reader_ = core_->subscriber()->create_datareader(topic, qos, listener_.get(), mask);
      }
    }
    if (reader_ == nullptr) {
      throw std::runtime_error("uuv::dds: cannot create DataReader for '" +
                               std::string(Traits::kName) + "' with profile '" + profile_ +
                               "' from " + core_->profiles_file());
    }
    fdds::StatusCondition& cond = reader_->get_statuscondition();
    cond.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(cond);
    waitset_.attach_condition(guard_);
  }

  ~Subscriber() {
    if (reader_ != nullptr) {
      waitset_.detach_condition(guard_);
      waitset_.detach_condition(reader_->get_statuscondition());
      reader_->set_listener(nullptr);
      core_->subscriber()->delete_datareader(reader_);
    }
  }

  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Starts the data callback given to the constructor (before, it does not run; the samples
  /// wait in the reader) and runs it once now, in the calling thread, for the samples that
  /// came before. Call it when the object the callback uses is complete. Idempotent; without
  /// a callback it does nothing.
  void listen() {
    if (!listener_->has_data_callback()) return;
    listener_->start();
    listener_->on_data_available(reader_);
  }

  /// Takes every available sample and returns the most recently received valid one
  /// (across all instances/vehicles), or nullopt if there was none.
  std::optional<T> take_latest(SampleMeta* meta = nullptr) {
    std::optional<T> latest;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) {
        latest = sample;
        fill(info, meta);
      }
    }
    return latest;
  }

  /// Takes every available valid sample, appends them to `out` in reception order and
  /// returns how many were appended.
  std::size_t take_all(std::vector<T>& out) { return take_into(out, nullptr); }

  /// As take_all(out), and appends each sample's metadata (writer GUID, sequence number,
  /// DDS timestamps) to `meta`: meta[i] belongs to out[i] for the appended range.
  std::size_t take_all(std::vector<T>& out, std::vector<SampleMeta>& meta) {
    return take_into(out, &meta);
  }

  std::vector<T> take_all() {
    std::vector<T> out;
    take_all(out);
    return out;
  }

  /// Blocks until new data is available (true), or the timeout expires / interrupt() is
  /// called (false). Does not take anything; consumers take everything after a wake-up.
  /// Driven by the DATA_AVAILABLE status only: in Fast DDS 2.9.1 get_unread_count() can stay
  /// above zero after a KEEP_LAST reader dropped unread samples, which made a wait on it spin.
  bool wait(std::chrono::nanoseconds timeout) {
    namespace fdds = eprosima::fastdds::dds;
    if (guard_.get_trigger_value()) {
      guard_.set_trigger_value(false);
      return false;
    }
    const auto ns = std::max<std::int64_t>(0, timeout.count());
    fdds::ConditionSeq active;
    waitset_.wait(active,
                  eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                                                 static_cast<uint32_t>(ns % 1'000'000'000)));
    if (guard_.get_trigger_value()) {
      guard_.set_trigger_value(false);
      return false;
    }
    return reader_->get_status_changes().is_active(fdds::StatusMask::data_available());
  }

  /// Wakes a thread blocked in wait() (e.g. on shutdown). Thread safe. If nobody is waiting,
  /// the next wait() returns false at once (the wake-up is latched, then consumed).
  void interrupt() { guard_.set_trigger_value(true); }

  /// Polls until at least `count` writers are matched or the timeout expires.
  bool wait_for_matched(int32_t count, std::chrono::milliseconds timeout) const {
    return sink_->wait_for_matched(count, timeout);
  }

  QosCounters counters() const { return sink_->counters(); }
  uint64_t requested_deadline_missed() const { return counters().deadline_missed; }
  uint64_t requested_incompatible_qos() const { return counters().incompatible_qos; }
  int32_t matched() const { return counters().matched; }
  /// Samples of other vehicles dropped by the vehicle filter (EndpointOptions::vehicle_id).
  uint64_t other_vehicles() const { return other_vehicles_.load(std::memory_order_relaxed); }
  const std::string& vehicle_filter() const { return vehicle_id_; }
  const std::string& profile() const { return profile_; }
  eprosima::fastdds::dds::DataReader* native() const { return reader_; }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

  std::size_t take_into(std::vector<T>& out, std::vector<SampleMeta>* meta) {
    std::size_t n = 0;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) {
        if (!vehicle_id_.empty() && sample.vehicle_id() != vehicle_id_) {
          other_vehicles_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        out.push_back(sample);
        if (meta != nullptr) fill(info, &meta->emplace_back());
        ++n;
      }
    }
    return n;
  }

  static int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
    return static_cast<int64_t>(t.seconds()) * 1'000'000'000 + static_cast<int64_t>(t.nanosec());
  }
  static void fill(const eprosima::fastdds::dds::SampleInfo& info, SampleMeta* meta) {
    if (meta != nullptr) {
      meta->source_timestamp_ns = to_ns(info.source_timestamp);
      meta->reception_timestamp_ns = to_ns(info.reception_timestamp);
      const auto& g = info.sample_identity.writer_guid();
      std::copy(std::begin(g.guidPrefix.value), std::end(g.guidPrefix.value), meta->writer.begin());
      std::copy(std::begin(g.entityId.value), std::end(g.entityId.value),
                meta->writer.begin() + 12);
      meta->writer_seq = info.sample_identity.sequence_number().to64long();
    }
  }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::string profile_;
  std::string vehicle_id_;
  std::atomic<uint64_t> other_vehicles_{0};
  std::unique_ptr<detail::EventSink> sink_;
  std::unique_ptr<detail::ReaderListener> listener_;
  eprosima::fastdds::dds::GuardCondition guard_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace uuv::dds

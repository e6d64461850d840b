// QoS event counting and logging shared by Publisher<T> and Subscriber<T>.
//
// Every DataWriter/DataReader gets its OWN listener instance (Fast DDS 2.9.1 can segfault in
// on_offered_deadline_missed when deadline writers share a listener; fixed only in 2.9.2).
// Listeners count events in atomics (read them from any thread), log them by topic name with
// spdlog (rate limited to one line per second per event kind and endpoint), and forward them
// to an optional user callback.
//
// The user callback runs on a Fast DDS internal thread (event or receive thread) - never in a
// signal handler. It must be short and non-blocking (set a flag, push to a lock-free queue);
// it must not create or delete DDS entities. Exceptions it throws are caught and logged.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <functional>
#include <string>
#include <string_view>

namespace uuv::dds {

enum class QosEventKind {
  kOfferedDeadlineMissed,     ///< writer: did not write an instance within its deadline
  kRequestedDeadlineMissed,   ///< reader: no sample of an instance within its deadline
  kOfferedIncompatibleQos,    ///< writer: a reader was found but its QoS is incompatible
  kRequestedIncompatibleQos,  ///< reader: a writer was found but its QoS is incompatible
  kLivelinessLost,            ///< writer: failed to assert its liveliness
  kLivelinessChanged,         ///< reader: a matched writer became alive / not alive
  kSampleLost,                ///< reader: a sample never arrived (gap)
  kMatched,                   ///< writer/reader: number of matched peers changed
};

std::string_view to_string(QosEventKind kind);

struct QosEvent {
  QosEventKind kind;
  std::string_view topic;
  int64_t total_count = 0;  ///< cumulative count of this kind on this endpoint
  int32_t current = 0;      ///< kMatched: peers matched now; kLivelinessChanged: alive writers
  uint32_t policy_id = 0;   ///< k*IncompatibleQos: Fast DDS QosPolicyId_t of the last policy
};

using QosEventCallback = std::function<void(const QosEvent&)>;

/// Snapshot of an endpoint's counters.
struct QosCounters {
  uint64_t deadline_missed = 0;    ///< offered (writer) or requested (reader)
  uint64_t incompatible_qos = 0;   ///< offered (writer) or requested (reader)
  uint64_t liveliness_events = 0;  ///< liveliness lost (writer) / changed (reader)
  uint64_t samples_lost = 0;       ///< reader only
  int32_t matched = 0;             ///< peers matched right now
};

/// Name of a Fast DDS QoS policy id ("DEADLINE", "RELIABILITY", ...).
std::string_view qos_policy_name(uint32_t policy_id);

namespace detail {

/// Counters + rate-limited logging + user callback; one instance per endpoint.
class EventSink {
 public:
  EventSink(std::string topic, std::string role, QosEventCallback callback);
  void report(QosEventKind kind, int64_t total_count, int64_t total_change, int32_t current,
              uint32_t policy_id) noexcept;
  QosCounters counters() const noexcept;
  const std::string& topic() const { return topic_; }
  /// Polls until at least `count` peers are matched or the timeout expires (start-up and
  /// tests, not the control loop). Publisher and Subscriber both forward to it.
  bool wait_for_matched(int32_t count, std::chrono::milliseconds timeout) const;

 private:
  static constexpr int kKinds = 8;
  std::string topic_;
  std::string role_;
  QosEventCallback callback_;  // immutable after construction: no locking needed
  std::atomic<uint64_t> deadline_missed_{0};
  std::atomic<uint64_t> incompatible_{0};
  std::atomic<uint64_t> liveliness_{0};
  std::atomic<uint64_t> lost_{0};
  std::atomic<int32_t> matched_{0};
  std::atomic<int64_t> last_log_ns_[kKinds] = {};
  std::atomic<uint64_t> suppressed_[kKinds] = {};
};

class WriterListener final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterListener(EventSink& sink) : sink_(sink) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& s) override;

 private:
  EventSink& sink_;
};

class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderListener(EventSink& sink, std::function<void()> on_data)
      : sink_(sink), on_data_(std::move(on_data)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override;

  bool has_data_callback() const { return static_cast<bool>(on_data_); }
  /// From now on on_data_available runs the data callback (before: it does nothing; the
  /// samples stay in the reader). Any thread.
  void start() { started_.store(true, std::memory_order_release); }

 private:
  EventSink& sink_;
  std::function<void()> on_data_;
  std::atomic<bool> started_{false};
};

}  // namespace detail
}  // namespace uuv::dds

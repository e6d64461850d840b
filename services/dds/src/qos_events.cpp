#include "uuv/dds/qos_events.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <thread>
#include <utility>

#include "uuv/dds/signals.hpp"

namespace uuv::dds {

namespace fdds = eprosima::fastdds::dds;

std::string_view to_string(QosEventKind kind) {
  switch (kind) {
    case QosEventKind::kOfferedDeadlineMissed:
      return "offered deadline missed";
    case QosEventKind::kRequestedDeadlineMissed:
      return "requested deadline missed";
    case QosEventKind::kOfferedIncompatibleQos:
      return "offered incompatible QoS";
    case QosEventKind::kRequestedIncompatibleQos:
      return "requested incompatible QoS";
    case QosEventKind::kLivelinessLost:
      return "liveliness lost";
    case QosEventKind::kLivelinessChanged:
      return "liveliness changed";
    case QosEventKind::kSampleLost:
      return "sample lost";
    case QosEventKind::kMatched:
      return "matched";
  }
  return "unknown";
}

std::string_view qos_policy_name(uint32_t policy_id) {
  switch (static_cast<fdds::QosPolicyId_t>(policy_id)) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case fdds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY_ENFORCEMENT";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID:
      return "DISABLE_POSITIVE_ACKS";
    default:
      return "OTHER";
  }
}

namespace detail {

namespace {
int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
constexpr int64_t kLogIntervalNs = 1'000'000'000;
}  // namespace

EventSink::EventSink(std::string topic, std::string role, QosEventCallback callback)
    : topic_(std::move(topic)), role_(std::move(role)), callback_(std::move(callback)) {}

void EventSink::report(QosEventKind kind, int64_t total_count, int64_t total_change,
                       int32_t current, uint32_t policy_id) noexcept {
  const auto change = static_cast<uint64_t>(total_change > 0 ? total_change : 0);
  switch (kind) {
    case QosEventKind::kOfferedDeadlineMissed:
    case QosEventKind::kRequestedDeadlineMissed:
      deadline_missed_.fetch_add(change, std::memory_order_relaxed);
      break;
    case QosEventKind::kOfferedIncompatibleQos:
    case QosEventKind::kRequestedIncompatibleQos:
      incompatible_.fetch_add(change, std::memory_order_relaxed);
      break;
    case QosEventKind::kLivelinessLost:
    case QosEventKind::kLivelinessChanged:
      liveliness_.fetch_add(1, std::memory_order_relaxed);
      break;
    case QosEventKind::kSampleLost:
      lost_.fetch_add(change, std::memory_order_relaxed);
      break;
    case QosEventKind::kMatched:
      matched_.store(current, std::memory_order_relaxed);
      break;
  }

  try {
    // Rate-limited log: at most one line per second per kind, with the suppressed count.
    const int k = static_cast<int>(kind);
    const int64_t now = steady_now_ns();
    int64_t last = last_log_ns_[k].load(std::memory_order_relaxed);
    if ((last == 0 || now - last >= kLogIntervalNs) &&
        last_log_ns_[k].compare_exchange_strong(last, now, std::memory_order_relaxed)) {
      const uint64_t suppressed = suppressed_[k].exchange(0, std::memory_order_relaxed);
      switch (kind) {
        case QosEventKind::kMatched:
          spdlog::info("uuv::dds {} '{}': {} peer(s) matched", role_, topic_, current);
          break;
        case QosEventKind::kOfferedIncompatibleQos:
        case QosEventKind::kRequestedIncompatibleQos:
          spdlog::error("uuv::dds {} '{}': {} (policy {}, total {}) - peer not matched", role_,
                        topic_, to_string(kind), qos_policy_name(policy_id), total_count);
          break;
        case QosEventKind::kLivelinessChanged:
          spdlog::warn("uuv::dds {} '{}': liveliness changed, {} writer(s) alive", role_, topic_,
                       current);
          break;
        default:
          // While this process shuts down its peers usually do too (a launcher stops them
          // all at once): their missed deadlines are expected, so only at debug level.
          spdlog::log(shutdown_requested() ? spdlog::level::debug : spdlog::level::warn,
                      "uuv::dds {} '{}': {} (total {}, {} more not logged)", role_, topic_,
                      to_string(kind), total_count, suppressed);
          break;
      }
    } else {
      suppressed_[k].fetch_add(1, std::memory_order_relaxed);
    }
  } catch (...) {
    // Logging must never throw into Fast DDS threads.
  }

  if (callback_) {
    try {
      callback_(QosEvent{kind, topic_, total_count, current, policy_id});
    } catch (const std::exception& e) {
      spdlog::error("uuv::dds {} '{}': QoS event callback threw: {}", role_, topic_, e.what());
    } catch (...) {
      spdlog::error("uuv::dds {} '{}': QoS event callback threw", role_, topic_);
    }
  }
}

bool EventSink::wait_for_matched(int32_t count, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (counters().matched < count) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

QosCounters EventSink::counters() const noexcept {
  QosCounters c;
  c.deadline_missed = deadline_missed_.load(std::memory_order_relaxed);
  c.incompatible_qos = incompatible_.load(std::memory_order_relaxed);
  c.liveliness_events = liveliness_.load(std::memory_order_relaxed);
  c.samples_lost = lost_.load(std::memory_order_relaxed);
  c.matched = matched_.load(std::memory_order_relaxed);
  return c;
}

void WriterListener::on_publication_matched(fdds::DataWriter*,
                                            const fdds::PublicationMatchedStatus& s) {
  sink_.report(QosEventKind::kMatched, s.total_count, s.total_count_change, s.current_count, 0);
}

void WriterListener::on_offered_deadline_missed(fdds::DataWriter*,
                                                const fdds::OfferedDeadlineMissedStatus& s) {
  sink_.report(QosEventKind::kOfferedDeadlineMissed, s.total_count, s.total_count_change, 0, 0);
}

void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*,
                                                 const fdds::OfferedIncompatibleQosStatus& s) {
  sink_.report(QosEventKind::kOfferedIncompatibleQos, s.total_count, s.total_count_change, 0,
               static_cast<uint32_t>(s.last_policy_id));
}

void WriterListener::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) {
  sink_.report(QosEventKind::kLivelinessLost, s.total_count, s.total_count_change, 0, 0);
}

void ReaderListener::on_data_available(fdds::DataReader*) {
  if (!on_data_ || !started_.load(std::memory_order_acquire)) {
    return;  // not started (Subscriber::listen): the samples wait in the reader
  }
  try {
    on_data_();
  } catch (const std::exception& e) {
    spdlog::error("uuv::dds reader '{}': data callback threw: {}", sink_.topic(), e.what());
  } catch (...) {
    spdlog::error("uuv::dds reader '{}': data callback threw", sink_.topic());
  }
}

void ReaderListener::on_subscription_matched(fdds::DataReader*,
                                             const fdds::SubscriptionMatchedStatus& s) {
  sink_.report(QosEventKind::kMatched, s.total_count, s.total_count_change, s.current_count, 0);
}

void ReaderListener::on_requested_deadline_missed(fdds::DataReader*,
                                                  const fdds::RequestedDeadlineMissedStatus& s) {
  sink_.report(QosEventKind::kRequestedDeadlineMissed, s.total_count, s.total_count_change, 0, 0);
}

void ReaderListener::on_requested_incompatible_qos(fdds::DataReader*,
                                                   const fdds::RequestedIncompatibleQosStatus& s) {
  sink_.report(QosEventKind::kRequestedIncompatibleQos, s.total_count, s.total_count_change, 0,
               static_cast<uint32_t>(s.last_policy_id));
}

void ReaderListener::on_liveliness_changed(fdds::DataReader*,
                                           const fdds::LivelinessChangedStatus& s) {
  sink_.report(QosEventKind::kLivelinessChanged, s.alive_count + s.not_alive_count,
               s.alive_count_change + s.not_alive_count_change, s.alive_count, 0);
}

void ReaderListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  sink_.report(QosEventKind::kSampleLost, s.total_count, s.total_count_change, 0, 0);
}

}  // namespace detail
}  // namespace uuv::dds

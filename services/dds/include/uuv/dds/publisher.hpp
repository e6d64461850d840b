// Typed DataWriter for one topic of topics.hpp, with its own listener (see qos_events.hpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "uuv/dds/endpoint.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/qos_events.hpp"
#include "uuv/dds/topics.hpp"

namespace uuv::dds {

/// Publishes uuv::msg types on their topic with the XML profile of their QoS class.
/// Thread safety: write() may be called from one thread while counters() is read from others.
/// Throws std::runtime_error from the constructor if the writer cannot be created (unknown
/// profile, inconsistent QoS).
template <class T>
class Publisher {
 public:
  using Traits = TopicTraits<T>;

  explicit Publisher(Participant& participant, EndpointOptions options = {})
      : core_(participant.core()),
        profile_(endpoint_profile<T>(options, Role::kWriter)),
        sink_(std::make_unique<detail::EventSink>(std::string(Traits::kName), "writer",
                                                  std::move(options.on_event))),
        listener_(std::make_unique<detail::WriterListener>(*sink_)) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic* topic = core_->topic<T>();
    const fdds::StatusMask mask = fdds::StatusMask::publication_matched()
                                  << fdds::StatusMask::offered_deadline_missed()
                                  << fdds::StatusMask::offered_incompatible_qos()
                                  << fdds::StatusMask::liveliness_lost();
    // The listener is this writer's own instance (Fast DDS 2.9.1 deadline bug).
    {
      fdds::DataWriterQos qos;
      if (core_->publisher()->get_datawriter_qos_from_profile(profile_, qos) ==
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        qos.representation().m_value = {kDataRepresentation};  // explicit XCDR1 (endpoint.hpp)
        core_->adjust_writer_qos(Traits::kName, qos);          // ownership (participant.hpp)
        if (options.deadline) qos.deadline().period = to_duration(*options.deadline);
        if (options.history_depth) {  // KEEP_LAST: the depth; KEEP_ALL: the per-instance limit
          const int32_t n = *options.history_depth;
          if (qos.history().kind == fdds::KEEP_LAST_HISTORY_QOS) qos.history().depth = n;
          qos.resource_limits().max_samples_per_instance = n;
          qos.resource_limits().max_samples =
              std::max(qos.resource_limits().max_samples, qos.resource_limits().max_instances * n);
        }
        writer_ = core_->publisher()->create_datawriter(topic, qos, listener_.get(), mask);
      }
    }
    if (writer_ == nullptr) {
      throw std::runtime_error("uuv::dds: cannot create DataWriter for '" +
                               std::string(Traits::kName) + "' with profile '" + profile_ +
                               "' from " + core_->profiles_file());
    }
  }

  ~Publisher() {
    if (writer_ != nullptr) {
      writer_->set_listener(nullptr);
      core_->publisher()->delete_datawriter(writer_);
    }
  }

  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes one sample. Returns false if Fast DDS refused it (logged by Fast DDS).
  bool write(const T& sample) {
    // DataWriter::write takes void*; it does not modify the sample.
    return writer_->write(const_cast<T*>(&sample));
  }

  /// Polls until at least `count` readers are matched or the timeout expires.
  /// For start-up and tests, not for the control loop.
  bool wait_for_matched(int32_t count, std::chrono::milliseconds timeout) const {
    return sink_->wait_for_matched(count, timeout);
  }

  QosCounters counters() const { return sink_->counters(); }
  uint64_t offered_deadline_missed() const { return counters().deadline_missed; }
  uint64_t offered_incompatible_qos() const { return counters().incompatible_qos; }
  int32_t matched() const { return counters().matched; }
  const std::string& profile() const { return profile_; }
  eprosima::fastdds::dds::DataWriter* native() const { return writer_; }

 private:
  // Destruction order (reverse of declaration): ~Publisher deletes the writer, then the
  // listener and the sink go, then the reference to the participant core.
  std::shared_ptr<detail::ParticipantCore> core_;
  std::string profile_;
  std::unique_ptr<detail::EventSink> sink_;
  std::unique_ptr<detail::WriterListener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace uuv::dds

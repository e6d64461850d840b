// Helpers the services share for their DDS input loops (see services/README.md).
#pragma once

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "uuv/dds/subscriber.hpp"
#include "uuv/dds/topics.hpp"

namespace uuv::dds {

/// Registers the XTypes TypeObjects of every topic type before discovery starts: a
/// participant that meets remote endpoints of types it never registered can make Fast DDS
/// 2.9 log spurious "DYN_TYPES Error applying annotation to member" lines.
inline void register_all_type_objects() {
  TopicTraits<msg::DepthGoal>::register_type_object();
  TopicTraits<msg::GoalStatus>::register_type_object();
  TopicTraits<msg::DepthSetpoint>::register_type_object();
  TopicTraits<msg::VehicleState>::register_type_object();
  TopicTraits<msg::ThrustCommand>::register_type_object();
  TopicTraits<msg::ThrusterStatus>::register_type_object();
}

/// Wakes a service's main loop when a reader gets data (set as the reader's data callback;
/// runs on the Fast DDS thread, only flags and notifies). Used instead of
/// Subscriber::wait(), which returns at once while DataReader::get_unread_count() > 0:
/// Fast DDS 2.9.1 can leave that count above 0 with nothing left to take once a KEEP_LAST
/// reader has dropped unread samples (a reader that fell behind at 1 kHz), and the loop then
/// spins at 100 % CPU (cf. eProsima/Fast-DDS#3203, "take_next_sample() returns NO_DATA
/// despite get_unread_count() != 0").
class DataWakeup {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready_ = true;
    }
    cv_.notify_one();
  }
  /// Blocks until data arrived since the last call (true) or the timeout expired (false).
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [this] { return ready_; });
    ready_ = false;
    return got;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool ready_ = false;
};

/// Takes every available valid sample of `sub` and appends copies to `out`, without
/// default-constructing a message: the generated (fastddsgen -typeobject) default
/// constructor of every uuv::msg type re-registers its XTypes TypeObjects, which costs
/// ~12 us and heap allocations per call (Subscriber::take_all and dds::to_msg each
/// construct one). `scratch` is the reused receive buffer; copies do not re-register.
template <class T>
std::size_t take_into(Subscriber<T>& sub, T& scratch, std::vector<T>& out) {
  eprosima::fastdds::dds::SampleInfo info;
  std::size_t n = 0;
  while (sub.native()->take_next_sample(&scratch, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    out.push_back(scratch);
    ++n;
  }
  return n;
}

}  // namespace uuv::dds

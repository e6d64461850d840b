// Helpers the services share for their DDS input loops (see docs/services.md).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace uuv::dds {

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

}  // namespace uuv::dds

// The hand-off between the two threads of a lockstep run of uuv_plant_simulator: the command
// reader's DDS listener steps the plant (answer k -> step -> write state k + 1), the main
// thread only starts the run and watches it (state 0's republish and start-up bound, the
// stall detector, a stop request).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>

#include "uuv/service/endpoints.hpp"
#include "uuv/stack/types.hpp"

namespace uuv::sim {

class LockstepRun {
 public:
  std::mutex mu;  ///< the vehicle, the wait and the outputs (listener vs main thread)
  bool stepping =
      false;  ///< under mu: the listener may step (false before the start / after the end)

  /// Under mu: the run ended with exit code rc; wakes the main thread.
  void stop(int rc) {
    stepping = false;
    result_.store(rc);
    done_.notify();
  }
  /// Listener, under mu: the run waits for the answer to step k since now_ns (monotonic).
  void reached(std::uint64_t k, stack::Nanos now_ns) {
    progress_ns_.store(now_ns);
    step_.store(k);
  }
  std::uint64_t step() const { return step_.load(); }
  stack::Nanos progress_ns() const { return progress_ns_.load(); }
  /// The exit code once stopped, else -1.
  int result() const { return result_.load(); }
  /// Main thread: sleeps until stop() or the timeout.
  void wait(std::chrono::nanoseconds timeout) { done_.wait(timeout); }

 private:
  std::atomic<int> result_{-1};
  std::atomic<stack::Nanos> progress_ns_{0};
  std::atomic<std::uint64_t> step_{0};
  service::Wakeup done_;
};

}  // namespace uuv::sim

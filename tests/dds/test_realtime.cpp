// --rt-priority: uuv::service::apply_realtime puts the calling thread under SCHED_FIFO and
// threads started afterwards (Fast DDS' receive/event threads) inherit it.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <string>
#include <thread>

#include "uuv/service/realtime.hpp"

namespace uuv::service {
namespace {

TEST(Realtime, RejectsPrioritiesOutsideTheSchedFifoRange) {
  EXPECT_NE(apply_realtime(0).find("outside"), std::string::npos);
  EXPECT_NE(apply_realtime(100).find("outside"), std::string::npos);
  EXPECT_NE(apply_realtime(-3).find("outside"), std::string::npos);
}

TEST(Realtime, ThreadsStartedAfterwardsInheritTheFifoPriority) {
  // In a thread of its own, so the test runner keeps its normal scheduling.
  std::string why;
  int self_policy = -1, child_policy = -1, child_priority = -1;
  std::thread t([&] {
    why = apply_realtime(11);
    self_policy = sched_getscheduler(0);
    std::thread child([&] {  // like a Fast DDS thread created by the participant later
      sched_param sp{};
      pthread_getschedparam(pthread_self(), &child_policy, &sp);
      child_priority = sp.sched_priority;
    });
    child.join();
  });
  t.join();
  if (!why.empty()) {
    // Without CAP_SYS_NICE the reason is explained and scheduling stays normal.
    EXPECT_NE(why.find("cannot use SCHED_FIFO priority 11"), std::string::npos) << why;
    EXPECT_EQ(self_policy, SCHED_OTHER);
    GTEST_SKIP() << "no permission for SCHED_FIFO here: " << why;
  }
  EXPECT_EQ(self_policy, SCHED_FIFO);
  EXPECT_EQ(child_policy, SCHED_FIFO);
  EXPECT_EQ(child_priority, 11);
}

}  // namespace
}  // namespace uuv::service

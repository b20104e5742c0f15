// The admission gate on its own, without HTTP, so that the order of events is under control.
#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "server/admission.hpp"

namespace cbt::server {
namespace {

void wait_until_waiting(Admission& a, std::size_t n) {
  while (a.waiting() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(Admission, RefusesWhenSlotsAndQueueAreFull) {
  Admission a(1, 1);
  ASSERT_TRUE(a.enter());
  auto waiter = std::async(std::launch::async, [&] { return a.enter(); });
  wait_until_waiting(a, 1);
  EXPECT_FALSE(a.enter());  // one running, one waiting: full
  a.leave();
  EXPECT_TRUE(waiter.get());
  a.leave();
  EXPECT_TRUE(a.enter());  // free again
  a.leave();
}

// A freed slot goes to the request that waited, not to one that arrives just then.
TEST(Admission, AFreedSlotGoesToTheOldestWaiterNotToANewcomer) {
  Admission a(1, 4);
  ASSERT_TRUE(a.enter());
  std::promise<void> release;
  auto waiter = std::async(std::launch::async, [&] {
    bool ok = a.enter();
    release.get_future().wait();  // holds the slot until told
    a.leave();
    return ok;
  });
  wait_until_waiting(a, 1);
  a.leave();  // the waiter's turn
  auto newcomer = std::async(std::launch::async, [&] {
    bool ok = a.enter();
    a.leave();
    return ok;
  });
  EXPECT_EQ(newcomer.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout)
      << "the newcomer overtook the waiter";
  release.set_value();
  EXPECT_TRUE(waiter.get());
  EXPECT_TRUE(newcomer.get());
}

TEST(Admission, WaitersAreAdmittedInArrivalOrder) {
  Admission a(1, 8);
  ASSERT_TRUE(a.enter());
  std::mutex mu;
  std::vector<int> order;
  std::vector<std::thread> waiters;
  for (int i = 0; i < 5; ++i) {
    waiters.emplace_back([&, i] {
      a.enter();
      {
        std::lock_guard lock(mu);
        order.push_back(i);
      }
      a.leave();
    });
    wait_until_waiting(a, static_cast<std::size_t>(i) + 1);
  }
  a.leave();
  for (auto& t : waiters) t.join();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace cbt::server

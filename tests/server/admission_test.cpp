// The admission gate on its own, without HTTP, so that the order of events is under control.
#include <chrono>
#include <future>
#include <set>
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
  auto first = a.enter();
  ASSERT_TRUE(first);
  auto waiter = std::async(std::launch::async, [&] { return a.enter(); });
  wait_until_waiting(a, 1);
  EXPECT_FALSE(a.enter());  // one running, one waiting: full
  a.leave(*first);
  auto second = waiter.get();
  ASSERT_TRUE(second);
  EXPECT_EQ(*second, *first);  // the slot passed on
  a.leave(*second);
  auto again = a.enter();
  EXPECT_TRUE(again);  // free again
  a.leave(*again);
}

// Each holder has a slot of its own, so each solver workspace has one user at a time.
TEST(Admission, HoldersGetDistinctSlots) {
  Admission a(3, 0);
  std::set<unsigned> held;
  for (int i = 0; i < 3; ++i) {
    auto s = a.enter();
    ASSERT_TRUE(s);
    EXPECT_LT(*s, 3u);
    held.insert(*s);
  }
  EXPECT_EQ(held.size(), 3u);
  EXPECT_FALSE(a.enter());
  a.leave(1);
  EXPECT_EQ(a.enter(), std::optional<unsigned>(1));
}

// A freed slot goes to the request that waited, not to one that arrives just then.
TEST(Admission, AFreedSlotGoesToTheOldestWaiterNotToANewcomer) {
  Admission a(1, 4);
  auto first = a.enter();
  ASSERT_TRUE(first);
  std::promise<void> release;
  auto waiter = std::async(std::launch::async, [&] {
    auto slot = a.enter();
    release.get_future().wait();  // holds the slot until told
    a.leave(*slot);
    return slot.has_value();
  });
  wait_until_waiting(a, 1);
  a.leave(*first);  // the waiter's turn
  auto newcomer = std::async(std::launch::async, [&] {
    auto slot = a.enter();
    a.leave(*slot);
    return slot.has_value();
  });
  EXPECT_EQ(newcomer.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout)
      << "the newcomer overtook the waiter";
  release.set_value();
  EXPECT_TRUE(waiter.get());
  EXPECT_TRUE(newcomer.get());
}

TEST(Admission, WaitersAreAdmittedInArrivalOrder) {
  Admission a(1, 8);
  auto first = a.enter();
  ASSERT_TRUE(first);
  std::mutex mu;
  std::vector<int> order;
  std::vector<std::thread> waiters;
  for (int i = 0; i < 5; ++i) {
    waiters.emplace_back([&, i] {
      auto slot = a.enter();
      {
        std::lock_guard lock(mu);
        order.push_back(i);
      }
      a.leave(*slot);
    });
    wait_until_waiting(a, static_cast<std::size_t>(i) + 1);
  }
  a.leave(*first);
  for (auto& t : waiters) t.join();
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace cbt::server

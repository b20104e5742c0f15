// Admission of solves: at most `slots` run at once and at most `queue` wait; the rest are
// refused at once (503) instead of joining httplib's unbounded queue.
//
// Waiters are served first come, first served: a freed slot is handed to the oldest waiter,
// so a request arriving later cannot take it first. With a plain condition variable it could,
// again and again under load, and that made the latency tail (docs/design.md, "Measured choices").
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

namespace cbt::server {

class Admission {
 public:
  Admission(unsigned slots, unsigned queue);
  // Waits for a slot and returns its number (0..slots-1: the solver workspace that goes with
  // it); nothing at once when all slots are busy and the queue is full.
  std::optional<unsigned> enter();
  void leave(unsigned slot);  // frees the slot, or hands it to the oldest waiter
  std::size_t waiting();      // how many wait now
  std::size_t running();      // how many slots are held now

 private:
  struct Waiter {
    std::condition_variable cv;
    std::optional<unsigned> slot;
  };
  std::mutex mu_;
  std::deque<Waiter*> waiters_;
  unsigned slots_, queue_;
  std::vector<unsigned> free_;  // slots nobody holds
};

}  // namespace cbt::server

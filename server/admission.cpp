#include "server/admission.hpp"

namespace cbt::server {

Admission::Admission(unsigned slots, unsigned queue) : slots_(slots), queue_(queue) {
  for (unsigned s = slots; s-- > 0;) free_.push_back(s);
}

std::optional<unsigned> Admission::enter() {
  std::unique_lock lock(mu_);
  if (!free_.empty() && waiters_.empty()) {
    unsigned slot = free_.back();
    free_.pop_back();
    return slot;
  }
  if (waiters_.size() >= queue_) return std::nullopt;
  Waiter me;
  waiters_.push_back(&me);
  me.cv.wait(lock, [&] { return me.slot.has_value(); });
  return me.slot;
}

void Admission::leave(unsigned slot) {
  std::lock_guard lock(mu_);
  if (waiters_.empty()) {
    free_.push_back(slot);
    return;
  }
  Waiter* next = waiters_.front();  // the slot passes on
  waiters_.pop_front();
  next->slot = slot;
  next->cv.notify_one();
}

std::size_t Admission::waiting() {
  std::lock_guard lock(mu_);
  return waiters_.size();
}

std::size_t Admission::running() {
  std::lock_guard lock(mu_);
  return slots_ - free_.size();
}

}  // namespace cbt::server

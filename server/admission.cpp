#include "server/admission.hpp"

namespace cbt::server {

bool Admission::enter() {
  std::unique_lock lock(mu_);
  if (busy_ < slots_ && waiters_.empty()) {
    ++busy_;
    return true;
  }
  if (waiters_.size() >= queue_) return false;
  Waiter me;
  waiters_.push_back(&me);
  me.cv.wait(lock, [&] { return me.admitted; });
  return true;
}

void Admission::leave() {
  std::lock_guard lock(mu_);
  if (waiters_.empty()) {
    --busy_;
    return;
  }
  Waiter* next = waiters_.front();  // the slot passes on, busy_ stays
  waiters_.pop_front();
  next->admitted = true;
  next->cv.notify_one();
}

std::size_t Admission::waiting() {
  std::lock_guard lock(mu_);
  return waiters_.size();
}

}  // namespace cbt::server

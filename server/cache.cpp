#include "server/cache.hpp"

namespace cbt::server {

std::optional<ResultCache::Entry> ResultCache::find(const std::string& key) {
  std::lock_guard lock(mu_);
  auto it = index_.find(key);
  if (it == index_.end()) {
    ++counts_.misses;
    return std::nullopt;
  }
  ++counts_.hits;
  items_.splice(items_.begin(), items_, it->second);
  return it->second->second;
}

void ResultCache::insert(const std::string& key, Entry entry) {
  std::lock_guard lock(mu_);
  if (index_.count(key)) return;  // a concurrent solve of the same request got here first
  Item item{key, std::move(entry)};
  const std::size_t c = cost(item);
  if (c > max_bytes_) return;
  while (counts_.bytes + c > max_bytes_) {
    const Item& last = items_.back();
    counts_.bytes -= cost(last);
    index_.erase(last.first);
    items_.pop_back();
    ++counts_.evictions;
  }
  items_.push_front(std::move(item));
  index_.emplace(items_.front().first, items_.begin());
  counts_.bytes += c;
}

ResultCache::Counts ResultCache::counts() const {
  std::lock_guard lock(mu_);
  Counts c = counts_;
  c.entries = items_.size();
  return c;
}

}  // namespace cbt::server

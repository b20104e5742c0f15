// The result cache: solved /requirements bodies kept by the canonical form of their request
// (api::canonical_form), least recently used first out, bounded by the bytes of keys and
// bodies together. Only 200 answers are kept: a time-out or a size error may not repeat with
// another budget. A hit returns the body of the first solve, its stats included. Thread-safe.
#pragma once

#include <cstdint>
#include <list>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

namespace cbt::server {

class ResultCache {
 public:
  struct Entry {
    std::string body;
    std::int64_t cubes = -1;  // for the access log
  };
  struct Counts {
    std::uint64_t hits = 0, misses = 0, evictions = 0, entries = 0, bytes = 0;
  };

  explicit ResultCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  std::optional<Entry> find(const std::string& key);  // counts a hit or a miss
  void insert(const std::string& key, Entry entry);   // evicts down to max_bytes; bigger ones are not kept
  Counts counts() const;

 private:
  using Item = std::pair<std::string, Entry>;
  static std::size_t cost(const Item& item) { return item.first.size() + item.second.body.size(); }

  const std::size_t max_bytes_;
  mutable std::mutex mu_;
  std::list<Item> items_;                                                  // most recently used first
  std::unordered_map<std::string_view, std::list<Item>::iterator> index_;  // views into items_' keys
  Counts counts_;
};

}  // namespace cbt::server

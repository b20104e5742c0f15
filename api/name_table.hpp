// Names -> dense ids by open addressing: the document reader's hottest lookups (every literal
// and every action node), where std::unordered_map's node chasing cost a tenth of the read.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace cbt::api {

class NameTable {
 public:
  static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

  // The id of `name`, or npos.
  std::uint32_t find(std::string_view name) const {
    if (slots_.empty()) return npos;
    const std::uint64_t h = hash(name);
    for (std::size_t i = h & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      const std::uint32_t id = slots_[i];
      if (id == npos) return npos;
      if (hashes_[id] == h && names_[id] == name) return id;
    }
  }

  // Adds `name`, which must not be in the table; its id is the number of names before it.
  std::uint32_t add(std::string_view name) {
    if (2 * (names_.size() + 1) > slots_.size()) grow();
    const auto id = static_cast<std::uint32_t>(names_.size());
    names_.emplace_back(name);
    hashes_.push_back(hash(name));
    place(id);
    return id;
  }

  std::size_t size() const { return names_.size(); }
  const std::string& name(std::uint32_t id) const { return names_[id]; }

 private:
  // FNV-1a: the names are short.
  static std::uint64_t hash(std::string_view s) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h ^ (h >> 29);
  }
  void place(std::uint32_t id) {
    std::size_t i = hashes_[id] & (slots_.size() - 1);
    while (slots_[i] != npos) i = (i + 1) & (slots_.size() - 1);
    slots_[i] = id;
  }
  void grow() {
    slots_.assign(slots_.empty() ? 16 : 2 * slots_.size(), npos);
    for (std::uint32_t id = 0; id < names_.size(); ++id) place(id);
  }

  std::vector<std::uint32_t> slots_;  // ids; a power of two long, at most half full
  std::vector<std::string> names_;
  std::vector<std::uint64_t> hashes_;
};

}  // namespace cbt::api

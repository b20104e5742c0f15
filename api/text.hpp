// Small text helpers shared by the readers of flags and attributes.
#pragma once

#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace cbt::api {

// The pieces of `text` between any of `separators`, trimmed of spaces, empty ones dropped:
// pieces("a | b|", "|") is {"a", "b"}.
inline std::vector<std::string> pieces(std::string_view text, std::string_view separators) {
  std::vector<std::string> out;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find_first_of(separators, start), text.size());
    std::string_view p = text.substr(start, end - start);
    while (!p.empty() && std::isspace(static_cast<unsigned char>(p.front()))) p.remove_prefix(1);
    while (!p.empty() && std::isspace(static_cast<unsigned char>(p.back()))) p.remove_suffix(1);
    if (!p.empty()) out.emplace_back(p);
    start = end + 1;
  }
  return out;
}

}  // namespace cbt::api

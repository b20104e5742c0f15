#include "api/suggest.hpp"

#include <algorithm>
#include <cstddef>

namespace cbt::api {
namespace {

// The optimal string alignment distance of a and b, or most + 1 once it must exceed `most`.
std::size_t distance(std::string_view a, std::string_view b, std::size_t most) {
  if (a.size() > b.size() + most || b.size() > a.size() + most) return most + 1;
  std::vector<std::size_t> before(b.size() + 1), last(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) last[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    std::size_t best = row[0];
    for (std::size_t j = 1; j <= b.size(); ++j) {
      row[j] = std::min({last[j] + 1, row[j - 1] + 1, last[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], before[j - 2] + 1);
      best = std::min(best, row[j]);
    }
    if (best > most) return most + 1;
    before.swap(last);
    last.swap(row);
  }
  return last[b.size()];
}

}  // namespace

std::string folded(std::string_view name) {
  std::string out;
  for (char c : name)
    if (c != '_') out += c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;  // names are ASCII
  return out;
}

std::string nearest_name(std::string_view name, const std::vector<std::string_view>& known) {
  const std::string key = folded(name);
  for (std::string_view k : known)
    if (k != name && folded(k) == key) return std::string(k);
  const std::size_t most = name.size() <= 3 ? 0 : name.size() <= 5 ? 1 : 2;
  if (most == 0) return "";
  std::string_view best;
  std::size_t best_distance = most + 1;
  for (std::string_view k : known) {
    if (k == name) continue;
    const std::size_t d = distance(name, k, std::min(most, best_distance - 1));
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return std::string(best);
}

}  // namespace cbt::api

// "Did you mean": the names a typo most likely meant (docs/input-format.md, "Warnings").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cbt::api {

// `name` in lower case without '_': two names with the same key differ only in case or '_'.
std::string folded(std::string_view name);

// The name of `known` nearest to `name`: one with the same folded() key, else the first at the
// least edit distance (insertions, deletions, substitutions, swaps of neighbours) within 1 for
// names of 4 or 5 characters and 2 for longer ones (none for shorter: every one-letter name is
// one edit from every other); "" when none is that near.
std::string nearest_name(std::string_view name, const std::vector<std::string_view>& known);

}  // namespace cbt::api

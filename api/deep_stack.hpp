// Runs a function on a thread of its own with a stack of `bytes`, and waits for it: for work
// whose recursion goes as deep as the input nests (the XML reader expands subtrees recursively,
// up to --max-depth levels, which a worker's 8 MB stack does not hold). Only the pages the
// recursion touches are committed. An exception thrown by `work` is thrown again here.
#pragma once

#include <cstddef>
#include <functional>

namespace cbt::api {

inline constexpr std::size_t kDeepStackBytes = std::size_t{512} << 20;

void on_deep_stack(const std::function<void()>& work, std::size_t bytes = kDeepStackBytes);

}  // namespace cbt::api

// The version of cbtreq, written once (project() in CMakeLists.txt, CHANGELOG.md's first
// entry), and the commit it was built from, read at build time (cmake/version.cmake).
#pragma once

#include <string_view>

namespace cbt::api {

std::string_view version();     // "0.4.0"
std::string_view git_commit();  // 12 hex digits, "-dirty" when the tree had changes, or "unknown"

}  // namespace cbt::api

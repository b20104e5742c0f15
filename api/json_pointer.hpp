// JSON Pointers (RFC 6901) for error locations.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cbt::api {

std::string escape_token(std::string_view token);                           // '~' -> "~0", '/' -> "~1"
std::string pointer_join(const std::string& base, std::string_view token);  // base + "/" + escaped
std::string pointer_join(const std::string& base, std::size_t index);

}  // namespace cbt::api

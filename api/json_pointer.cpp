#include "api/json_pointer.hpp"

namespace cbt::api {

std::string escape_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char ch : token) {
    if (ch == '~')
      out += "~0";
    else if (ch == '/')
      out += "~1";
    else
      out += ch;
  }
  return out;
}

std::string pointer_join(const std::string& base, std::string_view token) { return base + "/" + escape_token(token); }

std::string pointer_join(const std::string& base, std::size_t index) { return base + "/" + std::to_string(index); }

}  // namespace cbt::api

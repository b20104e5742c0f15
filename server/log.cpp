#include "server/log.hpp"

#include <atomic>

namespace cbt::server {
namespace {

std::atomic<bool> json_format{false};

using Json = nlohmann::ordered_json;

std::string dump_safe(const Json& j, bool ascii) { return j.dump(-1, ' ', ascii, Json::error_handler_t::replace); }

bool plain(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (c <= ' ' || c >= 127 || c == '"' || c == '=' || c == '\\') return false;
  return true;
}

}  // namespace

void set_json_logs(bool on) { json_format = on; }
bool json_logs() { return json_format; }

std::string text_log_value(const Json& v) {
  if (v.is_string() && plain(v.get_ref<const std::string&>())) return v.get<std::string>();
  return dump_safe(v, true);
}

void log_event(spdlog::level::level_enum level, const std::string& msg, const Json& fields) noexcept try {
  if (json_format) {
    Json line = {{"msg", msg}};
    for (const auto& [k, v] : fields.items()) line[k] = v;
    spdlog::log(level, "{}", dump_safe(line, false).substr(1));  // the pattern opened the object
    return;
  }
  std::string text = msg;
  for (const auto& [k, v] : fields.items()) text += " " + k + "=" + text_log_value(v);
  spdlog::log(level, "{}", text);
} catch (...) {
  // Out of memory or a closed log sink: losing one line is better than ending the process.
}

}  // namespace cbt::server

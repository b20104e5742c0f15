// Log events of the service: one line each, `msg key=value ...` in text, one JSON object per
// line in json. Field values may come from a client (a path, a header), so they are escaped:
// nothing a client sends can end the process, forge a second line or break the JSON.
#pragma once

#include <string>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

namespace cbt::server {

// Chooses the line format; spdlog's pattern is set by configure_logging (http_server.hpp).
void set_json_logs(bool on);
bool json_logs();

// Writes one event. Never throws: invalid UTF-8 is replaced (json) or escaped (text).
void log_event(spdlog::level::level_enum level, const std::string& msg, const nlohmann::ordered_json& fields) noexcept;

// A text-log value: as it is when it is printable ASCII without spaces, quotes or '=',
// otherwise a JSON string literal (ASCII only, control bytes escaped, invalid UTF-8 replaced).
std::string text_log_value(const nlohmann::ordered_json& v);

}  // namespace cbt::server

// The port file (--port-file, CBTREQ_PORT_FILE): the port `cbtreq serve` listens on, written
// once it is bound, for whoever cannot know it beforehand (--port 0, --port-tries): `cbtreq
// probe` in the service's container, a supervisor, a test. The file holds the port in decimal
// and a newline; it is written whole (a temporary file renamed over it) and removed at a clean
// stop.
#pragma once

#include <optional>
#include <string>

namespace cbt::server {

// false with errno set when the file cannot be written.
bool write_port_file(const std::string& path, int port);

// The port the file holds, or nullopt with `error` saying why.
std::optional<int> read_port_file(const std::string& path, std::string& error);

}  // namespace cbt::server

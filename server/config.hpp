// The configuration of `cbtreq serve`: one table of settings, each with its flag, environment
// variable, default and help line. Flags override the environment, which overrides defaults.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "api/request.hpp"

namespace CLI {
class App;
}

namespace cbt::server {

struct ServeConfig {
  std::string host = "127.0.0.1";
  int port = 8080;
  unsigned port_tries = 1;      // ports port .. port + port_tries - 1, the first free one bound
  std::string port_file;        // where the bound port is written ("": nowhere)
  unsigned solver_threads = 0;  // 0: one per core
  unsigned queue = 16;          // solves that may wait for a solver thread
  unsigned http_threads = 128;  // connection workers (idle keep-alive ones hold one each)
  unsigned keep_alive_timeout_s = 5;
  unsigned keep_alive_max = 100;
  unsigned header_timeout_s = 5;  // request line and headers, from the first byte
  std::size_t max_header_bytes = 65536;
  unsigned read_timeout_s = 10;                       // the body, after the headers; also each write
  unsigned reply_timeout_s = 30;                      // the whole reply, from its first byte written
  std::uint64_t max_reply_memory_bytes = 256u << 20;  // reply bodies held for clients at once
  unsigned shutdown_grace_ms = 30'000;
  std::uint64_t cache_bytes = 0;    // result cache bound; 0: no cache, every answer computed
  std::string log_format = "text";  // text | json
  std::string log_level = "info";   // trace | debug | info | warn | error | off
  api::Limits limits;
};

// Adds the settings as flags of `serve` (a CLI11 subcommand): before its flags are read, the
// CBTREQ_* environment variables set `config`; each flag then overrides its variable. Invalid
// values are parse errors naming the flag or the variable.
void add_serve_flags(CLI::App& serve, ServeConfig& config);

// What the flags leave to be worked out: 0 solver threads is one per core.
void finish_serve_config(ServeConfig& config);

// add_serve_flags() on `args` alone (as after `cbtreq serve`), then finish_serve_config(). On
// error or --help, returns false with the message (or help text) in `out`; `help` tells which.
bool parse_serve_config(const std::vector<std::string>& args, ServeConfig& config, std::string& out, bool& help);

// One row of the settings table, as --help and the README show it.
struct FlagInfo {
  std::string flag, env, value, help, default_text;
};
std::vector<FlagInfo> serve_flags();

}  // namespace cbt::server

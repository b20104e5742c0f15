#include "server/config.hpp"

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <thread>

#include <CLI/CLI.hpp>

namespace cbt::server {
namespace {

struct Setting {
  const char* flag;
  const char* env;
  const char* value;  // what the flag takes, for --help
  const char* help;
  std::function<std::string(const ServeConfig&)> show;
  std::function<bool(ServeConfig&, const std::string&)> set;  // false: invalid value
};

bool to_uint(const std::string& s, std::uint64_t lo, std::uint64_t hi, std::uint64_t& out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18) return false;
  out = std::stoull(s);
  return out >= lo && out <= hi;
}

template <class T>
Setting number(const char* flag, const char* env, const char* help, T ServeConfig::*field, std::uint64_t lo,
               std::uint64_t hi) {
  return {flag,
          env,
          "N",
          help,
          [field](const ServeConfig& c) { return std::to_string(c.*field); },
          [field, lo, hi](ServeConfig& c, const std::string& v) {
            std::uint64_t n;
            if (!to_uint(v, lo, hi, n)) return false;
            c.*field = static_cast<T>(n);
            return true;
          }};
}

template <class T>
Setting limit(const char* flag, const char* env, const char* help, T api::Limits::*field, std::uint64_t lo,
              std::uint64_t hi) {
  return {flag,
          env,
          "N",
          help,
          [field](const ServeConfig& c) { return std::to_string(c.limits.*field); },
          [field, lo, hi](ServeConfig& c, const std::string& v) {
            std::uint64_t n;
            if (!to_uint(v, lo, hi, n)) return false;
            c.limits.*field = static_cast<T>(n);
            return true;
          }};
}

Setting choice(const char* flag, const char* env, const char* value, const char* help, std::string ServeConfig::*field,
               std::vector<std::string> allowed) {
  return {flag,
          env,
          value,
          help,
          [field](const ServeConfig& c) { return c.*field; },
          [field, allowed](ServeConfig& c, const std::string& v) {
            for (const auto& a : allowed)
              if (a == v) {
                c.*field = v;
                return true;
              }
            return false;
          }};
}

// A table of rows, one per option: exempt from the function size limit (tools/complexity).
// NOLINTNEXTLINE(readability-function-size)
const std::vector<Setting>& settings() {
  static const std::vector<Setting> table = {
      {"--host", "CBTREQ_HOST", "ADDR", "address to bind (the container uses 0.0.0.0)",
       [](const ServeConfig& c) { return c.host; },
       [](ServeConfig& c, const std::string& v) {
         c.host = v;
         return !v.empty();
       }},
      number("--port", "CBTREQ_PORT", "TCP port (0: any free port)", &ServeConfig::port, 0, 65535),
      number("--port-tries", "CBTREQ_PORT_TRIES",
             "ports to try from --port on, the first free one bound (replicas sharing a host's network)",
             &ServeConfig::port_tries, 1, 1024),
      {"--port-file", "CBTREQ_PORT_FILE", "PATH", "write the port listened on to PATH (cbtreq probe reads it)",
       [](const ServeConfig& c) { return c.port_file.empty() ? std::string("none") : c.port_file; },
       [](ServeConfig& c, const std::string& v) {
         c.port_file = v;
         return true;
       }},
      number("--threads", "CBTREQ_THREADS", "solver threads (0: one per core)", &ServeConfig::solver_threads, 0, 1024),
      number("--queue", "CBTREQ_QUEUE", "solves that may wait for a solver thread; more get 503", &ServeConfig::queue,
             0, 100000),
      number("--http-threads", "CBTREQ_HTTP_THREADS",
             "connection workers = most open connections; beyond, idle ones close or 503", &ServeConfig::http_threads,
             4, 4096),
      number("--keep-alive-timeout-s", "CBTREQ_KEEP_ALIVE_TIMEOUT_S",
             "idle keep-alive connections are closed after this", &ServeConfig::keep_alive_timeout_s, 1, 3600),
      number("--keep-alive-max", "CBTREQ_KEEP_ALIVE_MAX", "requests per keep-alive connection",
             &ServeConfig::keep_alive_max, 1, 1000000),
      number("--header-timeout-s", "CBTREQ_HEADER_TIMEOUT_S",
             "a request's line and headers must arrive within this (408)", &ServeConfig::header_timeout_s, 1, 3600),
      number("--max-header-bytes", "CBTREQ_MAX_HEADER_BYTES", "request line plus headers limit (431 above)",
             &ServeConfig::max_header_bytes, 1024, 1u << 24),
      number("--read-timeout-s", "CBTREQ_READ_TIMEOUT_S", "a request's body must arrive within this (408)",
             &ServeConfig::read_timeout_s, 1, 3600),
      number("--reply-timeout-s", "CBTREQ_REPLY_TIMEOUT_S",
             "a client must take the whole reply within this, or the connection closes", &ServeConfig::reply_timeout_s,
             1, 3600),
      number("--max-reply-memory-bytes", "CBTREQ_MAX_REPLY_MEMORY_BYTES",
             "reply bodies held for clients at once; a reply past it is a 503", &ServeConfig::max_reply_memory_bytes,
             1u << 20, 1ull << 40),
      number("--shutdown-grace-ms", "CBTREQ_SHUTDOWN_GRACE_MS",
             "on SIGTERM/SIGINT, how long in-flight requests may finish", &ServeConfig::shutdown_grace_ms, 0, 3600000),
      number("--cache-bytes", "CBTREQ_CACHE_BYTES", "result cache size in bytes (0: off, every answer computed)",
             &ServeConfig::cache_bytes, 0, 1ull << 40),
      limit("--max-body-bytes", "CBTREQ_MAX_BODY_BYTES", "request body limit (413 above)", &api::Limits::max_body_bytes,
            1, 1ull << 32),
      limit("--max-nodes", "CBTREQ_MAX_NODES", "nodes in a tree", &api::Limits::max_nodes, 1, 10'000'000),
      limit("--max-depth", "CBTREQ_MAX_DEPTH", "levels of a tree", &api::Limits::max_depth, 1, 10'000),
      limit("--max-reply-bytes", "CBTREQ_MAX_REPLY_BYTES",
            "bytes of a reply, and of a tree's node pointers (422 above)", &api::Limits::max_reply_bytes, 1024,
            1ull << 32),
      limit("--max-conditions", "CBTREQ_MAX_CONDITIONS", "distinct conditions", &api::Limits::max_conditions, 1,
            1'000'000),
      limit("--max-horizon", "CBTREQ_MAX_HORIZON", "length N of the root", &api::Limits::max_horizon, 1, 1'000'000),
      limit("--max-cubes", "CBTREQ_MAX_CUBES", "ceiling for options.max_cubes", &api::Limits::max_cubes, 1,
            kMaxCubesCeiling),
      limit("--max-timeout-ms", "CBTREQ_MAX_TIMEOUT_MS", "ceiling for options.timeout_ms", &api::Limits::max_timeout_ms,
            1, kMaxTimeoutMs),
      choice("--log-format", "CBTREQ_LOG_FORMAT", "text|json", "one line of text or one JSON object per event",
             &ServeConfig::log_format, {"text", "json"}),
      choice("--log-level", "CBTREQ_LOG_LEVEL", "LEVEL", "trace, debug, info, warn, error or off",
             &ServeConfig::log_level, {"trace", "debug", "info", "warn", "error", "off"}),
  };
  return table;
}

}  // namespace

std::vector<FlagInfo> serve_flags() {
  std::vector<FlagInfo> out;
  const ServeConfig defaults;
  for (const Setting& s : settings()) out.push_back({s.flag, s.env, s.value, s.help, s.show(defaults)});
  return out;
}

void add_serve_flags(CLI::App& serve, ServeConfig& config) {
  serve.footer(
      "Serves POST /requirements, /check, /validate, /encode and GET /livez, /readyz,\n"
      "/healthz, /version, /metrics, /openapi.json. Every flag can also be set by its environment\n"
      "variable; a flag wins over the environment (and is checked the same way). SIGTERM, SIGINT and\n"
      "SIGHUP drain the service and stop it (docs/deploy.md).\n\n"
      "exit codes: 0 stopped by a signal, 1 cannot bind or write the port file, 2 invalid flag or\n"
      "variable");
  serve.preparse_callback([&config](std::size_t) {
    for (const Setting& s : settings())
      if (const char* v = std::getenv(s.env); v && !s.set(config, v))
        throw CLI::ValidationError(s.env, std::string("invalid value '") + v + "' (" + s.help + ")");
  });
  const ServeConfig defaults;
  for (const Setting& s : settings()) {
    const std::string help = std::string(s.help) + " (default " + s.show(defaults) + "; " + s.env + ")";
    serve
        .add_option_function<std::string>(
            s.flag, [&config, &s](const std::string& v) { s.set(config, v); }, help)
        ->type_name(s.value)
        ->check(CLI::Validator(
            [&s](std::string& v) {
              ServeConfig scratch;
              return s.set(scratch, v) ? std::string() : "invalid value '" + v + "' (" + s.help + ")";
            },
            ""));
  }
}

void finish_serve_config(ServeConfig& config) {
  if (config.solver_threads == 0) config.solver_threads = std::max(1u, std::thread::hardware_concurrency());
}

bool parse_serve_config(const std::vector<std::string>& args, ServeConfig& config, std::string& out, bool& help) {
  CLI::App app("", "cbtreq serve");
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_serve_flags(app, config);
  help = false;
  try {
    app.parse(std::vector<std::string>(args.rbegin(), args.rend()));
  } catch (const CLI::CallForHelp&) {
    help = true;
    out = app.help();
    return false;
  } catch (const CLI::ParseError& e) {
    out = e.what();
    return false;
  }
  finish_serve_config(config);
  return true;
}

}  // namespace cbt::server

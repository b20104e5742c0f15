// Subcommands: solve and encode print exactly the body the server returns for the same input.
// Exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran out.
#include "server/cli.hpp"

#include <z3.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <httplib.h>

#include "server/config.hpp"
#include "server/handlers.hpp"
#include "server/http_server.hpp"

namespace cbt::server {
namespace {

constexpr const char* kUsage =
    "usage: cbtreq <command> [options]\n"
    "\n"
    "Computes the initial requirements of a conditioned behavior tree: the exact condition on\n"
    "the initial state under which some plan of the tree can be carried out.\n"
    "\n"
    "commands:\n"
    "  solve FILE|-     print the requirements document (JSON) of a CBT document\n"
    "  validate FILE|-  parse and model-check only; print what POST /validate returns\n"
    "  encode FILE|-    print the paper's encoding of a CBT as SMT-LIB2\n"
    "  serve [flags]    run the HTTP service (cbtreq serve --help lists the flags)\n"
    "  probe URL        exit 0 when URL/readyz answers 200 (container health checks)\n"
    "\n"
    "options:\n"
    "  --help           this text (also after a command)\n"
    "  --version        version, git commit and Z3 version\n"
    "\n"
    "exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran out\n";

constexpr const char* kSolveUsage =
    "usage: cbtreq solve [--engine allsat|qe] [--timeout-ms N] FILE|-\n"
    "\n"
    "Reads a CBT document (README.md, \"Input format\") from FILE or standard input and prints\n"
    "the requirements document on standard output, or a problem document (RFC 9457) with one\n"
    "readable line on standard error.\n"
    "\n"
    "  --engine allsat|qe   override options.engine (default allsat)\n"
    "  --timeout-ms N       override options.timeout_ms (default 10000, at most 60000)\n"
    "\n"
    "exit codes: 0 solved, 1 internal error, 2 invalid input, 3 time budget ran out\n";

constexpr const char* kValidateUsage =
    "usage: cbtreq validate FILE|-\n"
    "\n"
    "Parses and model-checks a CBT document and prints {\"valid\": true, \"conditions\", \"actions\",\n"
    "\"horizon\", \"nodes\"}, or the problem document POST /requirements would give.\n"
    "\n"
    "exit codes: 0 valid, 1 internal error, 2 invalid input\n";

constexpr const char* kProbeUsage =
    "usage: cbtreq probe URL\n"
    "\n"
    "GETs URL/readyz (URL like http://127.0.0.1:8080) and exits 0 when it answers 200, 1 otherwise.\n";

constexpr const char* kEncodeUsage =
    "usage: cbtreq encode FILE|-\n"
    "\n"
    "Prints the paper's encoding of the tree (formulas (1)-(4) and the plans of Algorithm 1)\n"
    "as an SMT-LIB2 script with named assertions, for re-checking with any solver.\n"
    "\n"
    "exit codes: 0 encoded, 1 internal error, 2 invalid input or too large to encode\n";

int usage_error(const std::string& message, const char* usage) {
  std::cerr << "cbtreq: " << message << "\n\n" << usage;
  return 2;
}

bool read_input(const std::string& path, std::string& out, std::string& error) {
  if (path == "-") {
    out.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    return true;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read " + path;
    return false;
  }
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

int emit(const Reply& r) {
  std::cout << r.body << std::flush;
  if (!r.summary.empty()) std::cerr << "cbtreq: " << r.summary << "\n";
  return exit_code(r);
}

std::string version_text() {
  return std::string("cbtreq ") + CBTREQ_VERSION + " (commit " + CBTREQ_GIT_COMMIT + ", Z3 " +
         Z3_get_full_version() + ")\n";
}

// Parses `[flags] FILE` for solve/validate/encode; flags it does not know are usage errors.
int run_document_command(const std::string& command, std::vector<std::string> args) {
  const bool solve = command == "solve";
  const char* usage = solve ? kSolveUsage : command == "validate" ? kValidateUsage : kEncodeUsage;
  Overrides o;
  std::string file;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string* { return i + 1 < args.size() ? &args[++i] : nullptr; };
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    } else if (solve && a == "--engine") {
      const std::string* v = value();
      auto e = v ? engine_from_string(*v) : std::nullopt;
      if (!e) return usage_error("--engine takes allsat or qe", usage);
      o.engine = e;
    } else if (solve && a == "--timeout-ms") {
      const std::string* v = value();
      std::uint64_t n = 0;
      std::size_t used = 0;
      try {
        if (v) n = std::stoull(*v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (!v || used != v->size() || n == 0 || (*v)[0] == '-')
        return usage_error("--timeout-ms takes a positive whole number of milliseconds", usage);
      o.timeout_ms = n;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage_error("unknown option " + a, usage);
    } else if (file.empty()) {
      file = a;
    } else {
      return usage_error("only one FILE, please", usage);
    }
  }
  if (file.empty()) return usage_error("missing FILE (or - for standard input)", usage);
  std::string body, error;
  if (!read_input(file, body, error)) {
    std::cerr << "cbtreq: " << error << "\n";
    return 2;
  }
  api::Limits limits;
  if (solve) return emit(handle_requirements(body, limits, o));
  return emit(command == "validate" ? handle_validate(body, limits) : handle_encode(body, limits));
}

int run_probe(const std::vector<std::string>& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << kProbeUsage;
    return 0;
  }
  if (args.size() != 1) return usage_error("probe takes one URL", kProbeUsage);
  httplib::Client client(args[0]);
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(5, 0);
  auto res = client.Get("/readyz");
  if (res && res->status == 200) return 0;
  std::cerr << "cbtreq: probe " << args[0] << "/readyz: "
            << (res ? "status " + std::to_string(res->status) : httplib::to_string(res.error())) << "\n";
  return 1;
}

int run_serve(const std::vector<std::string>& args) {
  ServeConfig config;
  std::string message;
  bool help = false;
  if (!parse_serve_config(args, config, message, help)) {
    if (help) {
      std::cout << message;
      return 0;
    }
    return usage_error(message, serve_help().c_str());
  }
  return serve(config);
}

}  // namespace

int run_cli(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("missing command", kUsage);
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "--help" || command == "-h" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (command == "--version" || command == "version") {
      std::cout << version_text();
      return 0;
    }
    if (command == "solve" || command == "validate" || command == "encode")
      return run_document_command(command, std::move(args));
    if (command == "serve") return run_serve(args);
    if (command == "probe") return run_probe(args);
    return usage_error("unknown command " + command, kUsage);
  } catch (const std::exception& e) {
    std::cerr << "cbtreq: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cbt::server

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

#include "server/handlers.hpp"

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
    "  encode FILE|-    print the paper's encoding of a CBT as SMT-LIB2\n"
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

// Parses `[flags] FILE` for solve/encode; flags it does not know are usage errors.
int run_document_command(const std::string& command, std::vector<std::string> args) {
  const bool solve = command == "solve";
  const char* usage = solve ? kSolveUsage : kEncodeUsage;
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
  return emit(solve ? handle_requirements(body, limits, o) : handle_encode(body, limits));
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
    if (command == "solve" || command == "encode") return run_document_command(command, std::move(args));
    return usage_error("unknown command " + command, kUsage);
  } catch (const std::exception& e) {
    std::cerr << "cbtreq: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cbt::server

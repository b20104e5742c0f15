// Subcommands: solve and encode print exactly the body the server returns for the same input.
// Exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran out.
#include "server/cli.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <z3.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <optional>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/btcpp_xml.hpp"
#include "api/json_pointer.hpp"
#include "api/text.hpp"
#include "api/version.hpp"
#include "server/config.hpp"
#include "server/handlers.hpp"
#include "server/http_server.hpp"
#include "server/port_file.hpp"
#include "server/qe_child.hpp"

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
    "  check FILE|-     check the document's initial_state alone: what POST /check returns\n"
    "  validate FILE|-  parse and model-check only; print what POST /validate returns\n"
    "  encode FILE|-    print the paper's encoding of a CBT as SMT-LIB2\n"
    "  export FILE|-    print a CBT as BehaviorTree.CPP v4 XML (for Groot2 and BT.CPP)\n"
    "  lint FILE|-      findings about the tree: dead and unreachable nodes, tests that test nothing\n"
    "  render FILE|-    the tree as SVG or Graphviz DOT, with R, a cube's witness or a state's check\n"
    "  serve [flags]    run the HTTP service (cbtreq serve --help lists the flags)\n"
    "  probe [URL]      exit 0 when URL/readyz answers 200 (container health checks)\n"
    "\n"
    "options:\n"
    "  --help           this text (also after a command)\n"
    "  --version        version, git commit and Z3 version\n"
    "\n"
    "exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran out\n";

// The flags of solve and check: one per option of the table (api/option_table.hpp), and the
// fields --state and --assume.
std::string solve_usage(const std::string& command) {
  std::string flags, synopsis;
  const Options defaults;
  const api::Limits limits;
  for (const api::OptionSpec& o : api::option_specs()) {
    const std::string value = o.kind == api::OptionSpec::Kind::positive ? "N" : [&] {
      std::string v;
      for (std::string_view c : o.choices) v += (v.empty() ? "" : "|") + std::string(c);
      return v;
    }();
    const std::string left = "  " + o.flag() + " " + value;
    synopsis += "[" + o.flag() + " " + value + "] ";
    flags += left + std::string(left.size() < 24 ? 24 - left.size() : 1, ' ') + "options." + std::string(o.name) +
             ": " + std::string(o.help) + " (default " + o.show(defaults) +
             (o.ceiling ? ", at most " + std::to_string(limits.*o.ceiling) : "") + ")\n";
  }
  const std::string what = command == "solve"
                               ? "the requirements document"
                               : "the check of its initial_state (README.md, \"POST /check\"), decided from\n"
                                 "the runs of the tick from that state where they are few, without R,";
  return "usage: cbtreq " + command + " " + synopsis +
         "[--state LITERALS] [--assume FILE|CLAUSES] [--format json|btcpp] FILE|-\n"
         "\n"
         "Reads a CBT document (README.md, \"Input format\") from FILE or standard input and prints\n" +
         what +
         " on standard output, or a problem document (RFC 9457) with one\n"
         "readable line on standard error. A flag overrides the document's option of that name;\n"
         "--explain alone means --explain true.\n"
         "\n" +
         flags +
         "  --state LITERALS      initial_state: 'Door,!Locked' is {\"Door\": true, \"Locked\": false}\n"
         "  --assume CLAUSES      assume: '!Open|!Locked; Key' is [[\"!Open\", \"!Locked\"], [\"Key\"]];\n"
         "                        a FILE holds such clauses, one per line or separated by ';'\n"
         "  --format json|btcpp   the input's format: BehaviorTree.CPP XML (btcpp) for a FILE.xml by\n"
         "                        default, with its <include>s read relative to it\n"
         "\n"
         "exit codes: 0 solved, 1 internal error, 2 invalid input, 3 time budget ran out\n";
}

constexpr const char* kValidateUsage =
    "usage: cbtreq validate [--format json|btcpp] FILE|-\n"
    "\n"
    "Parses and model-checks a CBT document and prints {\"valid\": true, \"conditions\", \"actions\",\n"
    "\"horizon\", \"nodes\", \"semantics\", \"tree\"} (tree: the nodes as the playground draws them),\n"
    "or the problem document POST /requirements would give.\n"
    "\n"
    "exit codes: 0 valid, 1 internal error, 2 invalid input\n";

constexpr const char* kProbeUsage =
    "usage: cbtreq probe [URL]\n"
    "\n"
    "GETs URL/readyz (URL like http://127.0.0.1:8080; by default 127.0.0.1 at the port\n"
    "the file CBTREQ_PORT_FILE names holds, else at CBTREQ_PORT, else 8080) and exits 0\n"
    "when it answers 200, 1 otherwise.\n";

constexpr const char* kLintUsage =
    "usage: cbtreq lint [--json] [--assume FILE|CLAUSES] [--semantics execution|plans] [--timeout-ms N]\n"
    "                   [--format json|btcpp] FILE|-\n"
    "\n"
    "Reads a CBT document and prints one line per finding about the tree as it executes (the\n"
    "execution semantics, whatever the document says, unless --semantics plans asks about its\n"
    "plans; README.md, \"Diagnostics\"):\n"
    "  FILE: POINTER: CODE: REASON\n"
    "(FILE:LINE: CODE: REASON for a node of BehaviorTree.CPP XML, read for a FILE.xml or --format btcpp)\n"
    "with CODE one of unused-action, unused-condition, unreachable-child, dead-node,\n"
    "always-fails, always-succeeds (these three: execution only), goal-unreachable;\n"
    "--json prints {\"diagnostics\": [...]} instead.\n"
    "\n"
    "exit codes: 0 no findings, 1 findings, 2 invalid input or usage, 3 time budget ran out,\n"
    "4 internal error\n";

constexpr const char* kExportUsage =
    "usage: cbtreq export [--format btcpp] FILE|-\n"
    "\n"
    "Prints the tree of a CBT document (JSON, or BehaviorTree.CPP XML for FILE.xml) as\n"
    "BehaviorTree.CPP v4 XML: built-in nodes, explicit <Action>/<Condition> leaves, and a\n"
    "<TreeNodesModel> carrying the model (pre, post, literal; the declared conditions, goal and\n"
    "assumption on the main tree's <SubTree> entry), which cbtreq reads back to the same model.\n"
    "\n"
    "exit codes: 0 written, 1 internal error, 2 invalid input\n";

constexpr const char* kEncodeUsage =
    "usage: cbtreq encode [--format json|btcpp] FILE|-\n"
    "\n"
    "Prints the paper's encoding of the tree (formulas (1)-(4) and the plans of Algorithm 1)\n"
    "as an SMT-LIB2 script with named assertions, for re-checking with any solver.\n"
    "\n"
    "exit codes: 0 encoded, 1 internal error, 2 invalid input or too large to encode\n";

constexpr const char* kRenderUsage =
    "usage: cbtreq render [--format svg|dot] [--cube K | --state LITERALS] [--semantics plans|execution|compare]\n"
    "                     [--assume FILE|CLAUSES] [--timeout-ms N] [other options of solve] FILE|-\n"
    "\n"
    "Prints a picture of the tree (JSON, or BehaviorTree.CPP XML for FILE.xml) for reports and\n"
    "code review: SVG in the playground's look (the default) or Graphviz DOT (dot -Tpng), with\n"
    "the requirements R in a caption. --cube K highlights the first witness of R's K-th cube (a\n"
    "plan or a run, its steps numbered); --state checks that initial state and highlights its\n"
    "run, or the failing node and its false literal (README.md, \"A picture\").\n"
    "\n"
    "exit codes: 0 written, 1 internal error, 2 invalid input or usage (a cube R does not have),\n"
    "3 time budget ran out\n";

// One line: what is wrong and where the usage is (the whole text only with --help).
int usage_error(const std::string& message, const std::string& command) {
  std::cerr << "cbtreq: " << message << " (see cbtreq " << (command.empty() ? "" : command + " ") << "--help)\n";
  return 2;
}

// Reads FILE or standard input ("-"), at most `limit` bytes: a larger input gives the same 413
// problem the server would (as a reply), an unreadable one a message.
struct Input {
  std::string body;
  std::optional<Reply> refused;
  std::string error;
};

// Reads `path` ("-": standard input) up to `limit` bytes. A regular_only read (an included
// file, an --assume file) opens without blocking and refuses anything but a regular file: a
// FIFO or a device named by a document would otherwise block or never end.
Input read_input(const std::string& path, std::size_t limit, bool regular_only = false) {
  Input in;
  int fd = path == "-" ? 0 : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | (regular_only ? O_NONBLOCK : 0));
  if (fd < 0) {
    in.error = "cannot read " + path + ": " + std::strerror(errno);
    return in;
  }
  struct stat st {};
  const bool stated = ::fstat(fd, &st) == 0;
  if (stated && S_ISDIR(st.st_mode)) {
    in.error = "cannot read " + path + ": is a directory";
  } else if (regular_only && (!stated || !S_ISREG(st.st_mode))) {
    in.error = "cannot read " + path + ": not a regular file";
  } else {
    char buf[65536];
    for (;;) {
      ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        in.error = "cannot read " + path + ": " + std::strerror(errno);
        break;
      }
      if (n == 0) break;
      if (in.body.size() + static_cast<std::size_t>(n) > limit) {
        in.refused = problem_reply(
            api::payload_too_large("the input is larger than " + std::to_string(limit) + " bytes (the limit)"));
        break;
      }
      in.body.append(buf, static_cast<std::size_t>(n));
    }
  }
  if (fd != 0) ::close(fd);
  return in;
}

// Prints the body; a failed write (a full disk, a closed pipe) is an error, not a success.
int emit(const Reply& r) {
  std::cout << r.body << std::flush;
  if (!std::cout) {
    std::cerr << "cbtreq: cannot write the output: " << std::strerror(errno ? errno : EIO) << "\n";
    return 1;
  }
  if (!r.summary.empty()) std::cerr << "cbtreq: " << r.summary << "\n";
  return exit_code(r);
}

// cbtreq lint's output: the reply's findings one per line (or its JSON), or the problem as
// emit() gives it. Exit 0 without findings, 1 with some; a problem's code, 4 for an internal one.
int emit_findings(const Reply& r, const std::string& file, bool json) {
  if (r.status != 200) {
    const int code = emit(r);
    return code == 1 ? 4 : code;
  }
  if (json) {
    std::cout << r.body;
  } else {
    const nlohmann::json doc = nlohmann::json::parse(r.body);
    for (const auto& f : doc["diagnostics"])  // an XML node by its line, as compilers do
      std::cout << file << (f.contains("line") ? ":" + std::to_string(f["line"].get<int>()) : ": " + f["pointer"].get<std::string>())
                << ": " << f["code"].get<std::string>() << ": " << f["reason"].get<std::string>() << "\n";
  }
  std::cout << std::flush;
  if (!std::cout) {
    std::cerr << "cbtreq: cannot write the output: " << std::strerror(errno ? errno : EIO) << "\n";
    return 4;
  }
  return r.findings > 0 ? 1 : 0;
}

std::string version_text() {
  return "cbtreq " + std::string(api::version()) + " (commit " + std::string(api::git_commit()) + ", Z3 " +
         Z3_get_full_version() + ")\n";
}

// --state 'Door,!Locked' as "initial_state": {"Door": true, "Locked": false}; a condition
// named twice ('A,!A') is the 400 the JSON object with the name twice gets.
std::optional<api::Problem> state_of_flag(const std::string& text, nlohmann::ordered_json& out) {
  out = nlohmann::ordered_json::object();
  for (const std::string& l : api::pieces(text, ",")) {
    const std::string name = l[0] == '!' ? l.substr(1) : l;
    if (out.contains(name))
      return api::invalid_document(
          {{api::pointer_join("/initial_state", name), "'" + name + "' occurs more than once in this object"}});
    out[name] = l[0] != '!';
  }
  return std::nullopt;
}

// The document with the fields the flags give set (replacing the document's own); a body that
// is no JSON object is left as it is, for the parser to report.
std::string with_fields(const std::string& body, const std::vector<std::pair<std::string, nlohmann::ordered_json>>& fields) {
  if (fields.empty()) return body;
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(body, nullptr, false);
  if (!doc.is_object()) return body;
  for (const auto& [name, value] : fields) doc[name] = value;
  return doc.dump();
}

// Parses `[flags] FILE` for solve/validate/encode; flags it does not know are usage errors.
// A flag's value follows it or an '=' (--engine qe, --engine=qe), as for serve.
int run_document_command(const std::string& command, const std::vector<std::string>& args) {
  const bool render = command == "render";
  const bool solve = command == "solve" || command == "check" || render;  // render takes solve's flags
  const bool lint = command == "lint";
  const std::string usage = render                  ? kRenderUsage
                            : solve                 ? solve_usage(command)
                            : lint                  ? kLintUsage
                            : command == "validate" ? kValidateUsage
                            : command == "export"   ? kExportUsage
                                                    : kEncodeUsage;
  bool json = false;
  std::string format;  // "json", "btcpp", or by the file's extension
  Overrides o;
  std::vector<std::pair<std::string, nlohmann::ordered_json>> fields;
  std::string file;
  api::PictureRequest picture;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    }
    if (a.size() < 2 || a[0] != '-') {
      if (!file.empty()) return usage_error("only one FILE, please", command);
      file = a;
      continue;
    }
    if (lint && a == "--json") {
      json = true;
      continue;
    }
    if (a == "--format" || a.rfind("--format=", 0) == 0) {
      if (a == "--format" && i + 1 == args.size()) return usage_error("--format needs a value", command);
      format = a == "--format" ? args[++i] : a.substr(9);
      if (render) {  // the picture's format; the input's is by the file's extension
        if (format != "svg" && format != "dot") return usage_error("--format: svg or dot, not " + format, command);
        picture.format = format == "dot" ? api::PictureFormat::dot : api::PictureFormat::svg;
        format.clear();
        continue;
      }
      if (command == "export" && format != "btcpp") return usage_error("--format: btcpp, not " + format, command);
      if (format != "json" && format != "btcpp") return usage_error("--format: json or btcpp, not " + format, command);
      if (command == "export") format.clear();  // the output's: the input's is by extension
      continue;
    }
    const std::size_t eq = a.find('=');
    const std::string flag = a.substr(0, eq);
    const api::OptionSpec* spec = nullptr;
    for (const api::OptionSpec& s : api::option_specs())
      if ((solve || (lint && (s.name == "timeout_ms" || s.name == "semantics"))) && s.flag() == flag) spec = &s;
    const bool field = (solve && flag == "--state") || ((solve || lint) && flag == "--assume");
    if (render && flag == "--cube") {
      if (eq == std::string::npos && i + 1 == args.size()) return usage_error("--cube needs a value", command);
      const std::string value = eq == std::string::npos ? args[++i] : a.substr(eq + 1);
      const unsigned long k = value.find_first_not_of("0123456789") == std::string::npos && value.size() < 10 ? std::stoul(value) : 0;
      if (k == 0) return usage_error("--cube: a cube's number, 1 for the first, not " + value, command);
      picture.cube = k - 1;
      continue;
    }
    if (!spec && !field) return usage_error("unknown option " + flag, command);
    const bool bare = eq == std::string::npos && (i + 1 == args.size() || (args[i + 1] != "true" && args[i + 1] != "false"));
    if (spec && spec->kind == api::OptionSpec::Kind::flag && bare) {
      o.set(std::string(spec->name), "true");
      continue;
    }
    if (eq == std::string::npos && i + 1 == args.size()) return usage_error(flag + " needs a value", command);
    const std::string value = eq == std::string::npos ? args[++i] : a.substr(eq + 1);
    if (flag == "--state") {
      nlohmann::ordered_json state;
      if (std::optional<api::Problem> twice = state_of_flag(value, state)) return emit(problem_reply(*twice));
      fields.emplace_back("initial_state", std::move(state));
      continue;
    }
    if (flag == "--assume") {
      struct stat st {};
      std::string clauses = value;
      if (::stat(value.c_str(), &st) == 0) {
        Input in = read_input(value, api::Limits{}.max_body_bytes, true);
        if (!in.error.empty() || in.refused)
          return usage_error("--assume: " + (in.error.empty() ? value + " is too large" : in.error), command);
        clauses = in.body;
      }
      fields.emplace_back("assume", api::clauses_of_text(clauses));
      continue;
    }
    Options scratch;
    if (std::string error = api::set_option(*spec, scratch, value, api::Limits{}); !error.empty())
      return usage_error(flag + ": " + error, command);
    if (spec->kind == api::OptionSpec::Kind::positive && std::stoull(value) > scratch.*spec->number)
      std::cerr << "cbtreq: " << flag << " " << value << " is above its ceiling; " << scratch.*spec->number
                << " is used\n";
    o.set(std::string(spec->name), value);
  }
  if (file.empty()) return usage_error("missing FILE (or - for standard input)", command);
  if (render && picture.cube && std::any_of(fields.begin(), fields.end(), [](const auto& f) { return f.first == "initial_state"; }))
    return usage_error("--cube or --state, not both", command);
  picture.title = file == "-" ? "" : file;
  api::Limits limits;
  Input in = read_input(file, limits.max_body_bytes);
  if (!in.error.empty()) {
    std::cerr << "cbtreq: " << in.error << "\n";
    return 2;
  }
  if (in.refused) return emit(*in.refused);
  if (format == "btcpp" || (format.empty() && file.size() > 4 && file.compare(file.size() - 4, 4, ".xml") == 0)) {
    api::BtcppBody b = api::btcpp_body(in.body, file == "-" ? "./-" : file, [&](const std::string& path, std::string& error) {
      Input included = read_input(path, limits.max_body_bytes, true);
      error = included.refused ? "larger than the body limit" : included.error;
      return error.empty() ? std::optional<std::string>(std::move(included.body)) : std::nullopt;
    });
    if (b.problem) return emit(problem_reply(*b.problem));
    in.body = std::move(b.body);
  }
  if (command == "solve") return emit(handle_requirements(with_fields(in.body, fields), limits, o));
  if (command == "check") return emit(handle_check(with_fields(in.body, fields), limits, o));
  if (render) return emit(handle_render(with_fields(in.body, fields), limits, o, picture));
  if (lint) return emit_findings(handle_lint(with_fields(in.body, fields), limits, o), file, json);
  if (command == "export") return emit(handle_export(in.body, limits));
  return emit(command == "validate" ? handle_validate(in.body, limits) : handle_encode(in.body, limits));
}

int run_probe(const std::vector<std::string>& args) {
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h")) {
    std::cout << kProbeUsage;
    return 0;
  }
  if (args.size() > 1) return usage_error("probe takes one URL", "probe");
  std::string url = args.empty() ? "" : args[0];
  if (url.empty()) {  // the service of this container or host: its port file, else CBTREQ_PORT
    const char* file = std::getenv("CBTREQ_PORT_FILE");
    const char* port = std::getenv("CBTREQ_PORT");
    std::string port_text = port && *port ? port : "8080";
    if (file && *file) {
      std::string error;
      const std::optional<int> bound = read_port_file(file, error);
      if (!bound) {
        std::cerr << "cbtreq: probe: " << error << "\n";
        return 1;
      }
      port_text = std::to_string(*bound);
    }
    url = "http://127.0.0.1:" + port_text;
  }
  httplib::Client client(url);
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(5, 0);
  auto res = client.Get("/readyz");
  if (res && res->status == 200) return 0;
  std::cerr << "cbtreq: probe " << url
            << "/readyz: " << (res ? "status " + std::to_string(res->status) : httplib::to_string(res.error())) << "\n";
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
    return usage_error(message, "serve");
  }
  return serve(config);
}

}  // namespace

int run_cli(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) return usage_error("missing command", "");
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
    if (command == "solve" || command == "check" || command == "lint" || command == "validate" || command == "encode" ||
        command == "export" || command == "render")
      return run_document_command(command, std::move(args));
    if (command == "serve") return run_serve(args);
    if (command == "probe") return run_probe(args);
    if (command == "qe-child" && args.size() == 1) return qe_child_main(args[0]);
    return usage_error("unknown command " + command, "");
  } catch (const std::exception& e) {
    std::cerr << "cbtreq: internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace cbt::server

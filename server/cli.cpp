// The subcommands, on CLI11: one function per subcommand builds its flags and one runs it.
// solve, check, validate and encode print exactly the body the server returns for the same
// input. Exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran
// out (lint: docs/cli.md).
#include "server/cli.hpp"

#include <unistd.h>
#include <z3.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <httplib.h>
#include <CLI/CLI.hpp>

#include "api/btcpp_xml.hpp"
#include "api/lint_report.hpp"
#include "api/text.hpp"
#include "api/version.hpp"
#include "server/cli_io.hpp"
#include "server/config.hpp"
#include "server/http_server.hpp"
#include "server/port_file.hpp"
#include "server/progress_line.hpp"
#include "server/qe_child.hpp"

namespace cbt::server {
namespace {

constexpr const char* kExitCodes =
    "exit codes: 0 success, 1 internal error, 2 invalid input or usage, 3 time budget ran out";

// A validator whose description stays out of the help text (the type name says what it takes).
CLI::Validator checked(std::function<std::string(std::string&)> check) { return CLI::Validator(std::move(check), ""); }

CLI::Validator one_of(std::vector<std::string> allowed) {
  return checked([allowed = std::move(allowed)](std::string& v) {
    std::string list;
    for (const std::string& a : allowed) {
      if (a == v) return std::string();
      list += (list.empty() ? "" : " or ") + a;
    }
    return list + ", not " + v;
  });
}

CLI::App* document_command(CLI::App& app, const char* name, const char* what, DocumentFile& file) {
  CLI::App* c = app.add_subcommand(name, what);
  c->add_option("FILE", file.path, "the document (JSON, or BehaviorTree.CPP XML for a FILE.xml); - for standard input")
      ->required()
      ->type_name("");
  c->add_option("--main-tree", file.main_tree,
                "with an XML FILE: the <BehaviorTree> to read, as createTree(ID) picks it (over main_tree_to_execute)")
      ->type_name("ID");
  c->add_option("--model", file.model,
                "with an XML FILE: a model file (<TreeNodesModel>s) read beside it, as if FILE included it first")
      ->type_name("MODEL");
  return c;
}

void add_input_format(CLI::App& c, DocumentFile& file) {
  c.add_option("--format", file.format,
               "the input's format: BehaviorTree.CPP XML (btcpp) by default for a FILE.xml, with its <include>s "
               "read relative to it")
      ->type_name("json|btcpp")
      ->check(one_of({"json", "btcpp"}));
}

// The flags of the option table (api/option_table.hpp) a command takes, each overriding the
// document's option of that name.
class OptionFlags {
 public:
  OptionFlags(CLI::App& c, const std::function<bool(const api::OptionSpec&)>& takes) {
    const Options defaults;
    const api::Limits limits;
    for (const api::OptionSpec& o : api::option_specs()) {
      if (!takes(o)) continue;
      std::string type = o.kind == api::OptionSpec::Kind::positive ? "N"
                         : o.kind == api::OptionSpec::Kind::bound  ? "N|unbounded"
                                                                   : "";
      for (std::string_view choice : o.choices) type += (type.empty() ? "" : "|") + std::string(choice);
      const std::string help = "options." + std::string(o.name) + ": " + std::string(o.help) + " (default " +
                               o.show(defaults) + (o.ceiling ? ", at most " + std::to_string(limits.*o.ceiling) : "") +
                               ")";
      CLI::Option* flag =
          c.add_option(o.flag(), values_.emplace_back(), help)->type_name(type)->check(checked([&o](std::string& v) {
            Options scratch;
            return api::set_option(o, scratch, v, api::Limits{});
          }));
      given_.emplace_back(&o, flag);
    }
  }

  // The overrides given, in the table's order; a value above its ceiling is lowered to it,
  // with a line on standard error saying so.
  Overrides overrides() const {
    Overrides out;
    for (std::size_t i = 0; i < given_.size(); ++i) {
      const auto& [spec, flag] = given_[i];
      if (flag->count() == 0) continue;
      Options scratch;
      api::set_option(*spec, scratch, values_[i], api::Limits{});
      if (spec->kind == api::OptionSpec::Kind::positive && std::stoull(values_[i]) > scratch.*spec->number)
        std::cerr << "cbtreq: " << spec->flag() << " " << values_[i] << " is above its ceiling; "
                  << scratch.*spec->number << " is used\n";
      out.set(std::string(spec->name), values_[i]);
    }
    return out;
  }

  // `--explain` alone means `--explain true`: the value is written in when no true or false
  // follows, so that `--flag value` is the one syntax of every flag.
  static std::vector<std::string> with_flag_values(std::vector<std::string> args) {
    for (std::size_t i = 0; i < args.size(); ++i)
      for (const api::OptionSpec& o : api::option_specs())
        if (o.kind == api::OptionSpec::Kind::flag && args[i] == o.flag() &&
            (i + 1 == args.size() || (args[i + 1] != "true" && args[i + 1] != "false")))
          args[i] += "=true";
    return args;
  }

 private:
  std::deque<std::string> values_;  // stable: CLI11 writes through references
  std::vector<std::pair<const api::OptionSpec*, CLI::Option*>> given_;
};

// --state and --assume: the document fields they set.
struct FieldFlags {
  std::string state, assume;
  CLI::Option* state_flag = nullptr;
  CLI::Option* assume_flag = nullptr;

  void add_state(CLI::App& c) {
    state_flag = c.add_option("--state", state, "initial_state: 'Door,!Locked' is {\"Door\": true, \"Locked\": false}")
                     ->type_name("LITERALS");
  }
  void add_assume(CLI::App& c) {
    assume_flag = c.add_option("--assume", assume,
                               "assume: '!Open|!Locked; Key' is [[\"!Open\", \"!Locked\"], [\"Key\"]]; a FILE holds "
                               "such clauses, one per line or separated by ';'")
                      ->type_name("FILE|CLAUSES");
  }

  // Sets the fields given in `o` (in place of the document's); false, with the exit code
  // after the message was written, when --assume names a file that cannot be read.
  bool apply(const std::string& command, Overrides& o, int& exit) const {
    if (state_flag && state_flag->count() > 0) o.initial_state = api::pieces(state, ",");
    if (assume_flag && assume_flag->count() > 0) {
      std::string error;
      const std::optional<std::string> clauses = assume_text(assume, error);
      if (!clauses) {
        exit = usage_error("--assume: " + error, command);
        return false;
      }
      o.assume = api::clauses_of_text(*clauses);
    }
    return true;
  }
};

// What a subcommand does once its flags are parsed: the exit code.
using Action = std::function<int()>;
struct Command {
  CLI::App* app;
  Action run;
};

// solve and check: the requirements document, or the check of initial_state alone.
Command solve_command(CLI::App& app, const char* name) {
  const bool checking = std::string(name) == "check";
  auto file = std::make_shared<DocumentFile>();
  CLI::App* c = document_command(app, name,
                                 checking ? "check the document's initial_state alone: what POST /check returns"
                                          : "print the requirements document (JSON) of a CBT document",
                                 *file);
  auto options = std::make_shared<OptionFlags>(*c, [](const api::OptionSpec&) { return true; });
  auto fields = std::make_shared<FieldFlags>();
  fields->add_state(*c);
  fields->add_assume(*c);
  add_input_format(*c, *file);
  auto quiet = std::make_shared<bool>(false);
  c->add_flag("--quiet", *quiet,
              "no progress line on standard error (one is shown while the solve works, when standard error is a "
              "terminal)");
  c->footer(std::string("Reads a CBT document (docs/input-format.md) and prints ") +
            (checking ? "the check of its initial_state (docs/http.md, \"POST /check\"), decided from\n"
                        "the runs of the tick from that state where they are few, without R,"
                      : "the requirements document") +
            " on standard output,\nor a problem document (RFC 9457) with one readable line on standard error. A "
            "flag\noverrides the document's option of that name; --explain alone means --explain true.\n\n"
            "exit codes: 0 solved, 1 internal error, 2 invalid input, 3 time budget ran out");
  return {c, [=, name = std::string(name)] {
            int exit = 0;
            const api::Limits limits;
            Overrides o = options->overrides();
            if (!fields->apply(name, o, exit)) return exit;
            const std::optional<std::string> body = load_document(*file, limits, exit);
            if (!body) return exit;
            Prepared p = checking ? prepare_check(*body, limits, o) : prepare_requirements(*body, limits, o);
            if (p.answer) return emit(*p.answer);
            Workspace workspace;
            std::optional<ProgressLine> line;
            if (progress_wanted(*quiet))  // a check's solves are allsat's (server/handlers.hpp)
              line.emplace(workspace.progress(), checking ? "allsat" : std::string(to_string(p.request.options.engine)),
                           STDERR_FILENO);
            Reply r = checking ? check(p, workspace) : solve_requirements(p, limits, workspace);
            line.reset();
            return emit(r);
          }};
}

Command render_command(CLI::App& app) {
  auto file = std::make_shared<DocumentFile>();
  auto picture = std::make_shared<api::PictureRequest>();
  auto picture_format = std::make_shared<std::string>("svg");
  auto cube = std::make_shared<std::size_t>(0);
  CLI::App* c = document_command(app, "render",
                                 "the tree as SVG or Graphviz DOT, with R, a cube's witness or a state's check", *file);
  auto options = std::make_shared<OptionFlags>(*c, [](const api::OptionSpec&) { return true; });
  auto fields = std::make_shared<FieldFlags>();
  fields->add_state(*c);
  fields->add_assume(*c);
  c->add_option("--format", *picture_format, "the picture's format (the input's is by the file's extension)")
      ->type_name("svg|dot")
      ->check(one_of({"svg", "dot"}));
  c->add_option("--cube", *cube, "highlight the first witness of R's K-th cube (1 for the first)")
      ->type_name("K")
      ->check(checked([](std::string& v) {
        const bool number = !v.empty() && v.size() < 10 && v.find_first_not_of("0123456789") == std::string::npos;
        return number && std::stoul(v) > 0 ? std::string() : "a cube's number, 1 for the first, not " + v;
      }))
      ->excludes(fields->state_flag);
  c->footer(
      "Prints a picture of the tree for reports and code review: SVG in the playground's look (the\n"
      "default) or Graphviz DOT (dot -Tpng), with the requirements R in a caption. --cube K highlights\n"
      "the first witness of R's K-th cube (a plan or a run, its steps numbered); --state checks that\n"
      "initial state and highlights its run, or the failing node and its false literal\n"
      "(docs/playground.md, \"A picture\").\n\n"
      "exit codes: 0 written, 1 internal error, 2 invalid input or usage (a cube R does not have),\n"
      "3 time budget ran out");
  return {c, [=] {
            int exit = 0;
            const api::Limits limits;
            Overrides o = options->overrides();
            if (!fields->apply("render", o, exit)) return exit;
            const std::optional<std::string> body = load_document(*file, limits, exit, true);
            if (!body) return exit;
            api::PictureRequest asked = *picture;
            asked.format = *picture_format == "dot" ? api::PictureFormat::dot : api::PictureFormat::svg;
            if (*cube > 0) asked.cube = *cube - 1;
            asked.title = file->path == "-" ? "" : file->path;
            return emit_artifact(handle_render(*body, limits, o, asked));
          }};
}

Command lint_command(CLI::App& app) {
  auto file = std::make_shared<DocumentFile>();
  auto report = std::make_shared<LintReport>();
  auto ignore = std::make_shared<std::string>();
  CLI::App* c = document_command(app, "lint",
                                 "findings about the tree: dead and unreachable nodes, tests that test nothing", *file);
  c->add_flag_callback(
      "--json", [report] { report->format = "json"; }, "the same as --format json");
  c->add_option("--format", report->format,
                "the output's format: text (one line per finding), json ({\"diagnostics\": [...]}) or sarif (SARIF "
                "2.1.0, for code review tools); the input's is by the file's extension")
      ->type_name("text|json|sarif")
      ->check(one_of({"text", "json", "sarif"}));
  c->add_option("--ignore", *ignore, "leave out these findings (codes separated by commas)")
      ->type_name("CODE,...")
      ->check(checked([](std::string& v) {
        for (const std::string& code : api::pieces(v, ","))
          if (std::none_of(api::finding_rules().begin(), api::finding_rules().end(),
                           [&](const api::FindingRule& r) { return r.code == code; }))
            return "no finding is called " + code;
        return std::string();
      }));
  c->add_option("--fail-on", report->fail_on,
                "exit 1 when a finding is at least this severe (errors: goal-unreachable, never-returns)")
      ->type_name("error|warning|never")
      ->check(one_of({"error", "warning", "never"}));
  c->add_flag("--shared-model", report->shared_model,
              "also report the entries of a model in another file (an include, --model) that the tree does not use");
  auto options = std::make_shared<OptionFlags>(*c, [](const api::OptionSpec& o) {
    return o.name == "timeout_ms" || o.name == "semantics" || o.name == "outcomes" || o.name == "max_failures" ||
           o.name == "may_fail_all";
  });
  auto fields = std::make_shared<FieldFlags>();
  fields->add_assume(*c);
  c->footer(
      "Prints one line per finding about the tree as it executes (the execution semantics,\n"
      "whatever the document says, unless --semantics plans asks about its plans;\n"
      "docs/input-format.md, \"Diagnostics\"):\n"
      "  FILE: POINTER: CODE: REASON\n"
      "(FILE:LINE: CODE: REASON for BehaviorTree.CPP XML, FILE the included file where the line is\n"
      "in one) with CODE one of unused-action, unused-condition, unreachable-child, dead-node,\n"
      "always-fails, always-succeeds (these three: execution only), goal-unreachable, never-returns,\n"
      "round-robin-last-succeeds (execution); under --outcomes robust or possible, runs under every\n"
      "combination of outcomes, and recovery-never-helps, single-point-of-failure. Unused entries\n"
      "of a model in another file are left out unless --shared-model.\n\n"
      "exit codes: 0 no finding as severe as --fail-on (warning: any), 1 some, 2 invalid input or\n"
      "usage, 3 time budget ran out, 4 internal error");
  return {c, [=] {
            int exit = 0;
            const api::Limits limits;
            Overrides o = options->overrides();
            if (!fields->apply("lint", o, exit)) return exit;
            LintReport asked = *report;
            asked.ignore = api::pieces(*ignore, ",");
            const std::optional<std::string> body = load_document(*file, limits, exit);
            return body ? emit_findings(handle_lint(*body, limits, o), file->path, asked) : exit;
          }};
}

// validate and encode: a document in, one answer out, no options.
Command plain_command(CLI::App& app, const char* name, const char* what, const char* footer,
                      std::function<Reply(const std::string&, const api::Limits&)> handle) {
  auto file = std::make_shared<DocumentFile>();
  CLI::App* c = document_command(app, name, what, *file);
  add_input_format(*c, *file);
  c->footer(footer);
  return {c, [=] {
            int exit = 0;
            const api::Limits limits;
            const bool artifact = std::string(name) != "validate";
            std::optional<std::string> body = load_document(*file, limits, exit, artifact);
            if (!body) return exit;
            return artifact ? emit_artifact(handle(*body, limits)) : emit(handle(*body, limits));
          }};
}

Command export_command(CLI::App& app) {
  auto file = std::make_shared<DocumentFile>();
  auto format = std::make_shared<std::string>("btcpp");  // the output's; the input's is by the extension
  CLI::App* c =
      document_command(app, "export", "print a CBT as BehaviorTree.CPP v4 XML or as its JSON document", *file);
  c->add_option("--format", *format, "the output's format: BehaviorTree.CPP v4 XML (btcpp) or the JSON document (json)")
      ->type_name("btcpp|json")
      ->check(one_of({"btcpp", "json"}));
  c->footer(
      "Prints the tree as BehaviorTree.CPP v4 XML: built-in nodes, explicit <Action>/<Condition>\n"
      "leaves, and a <TreeNodesModel> carrying the model (pre, post, literal; the declared\n"
      "conditions, goal and assumption on the main tree's <SubTree> entry), which cbtreq reads\n"
      "back to the same model. An XML FILE comes back as it is (its IDs, names, ports, custom\n"
      "nodes, subtrees and includes), with the model that lived beside it (--model, the JSON\n"
      "fields) written into its last <TreeNodesModel>.\n\n"
      "With --format json, the JSON document the FILE stands for (an XML FILE's subtrees expanded\n"
      "in place, its lines and ports left behind), which reads back to the same model, options\n"
      "and initial_state.\n\n"
      "exit codes: 0 written, 1 internal error, 2 invalid input");
  return {c, [=] {
            int exit = 0;
            const api::Limits limits;
            std::optional<std::string> body = load_document(*file, limits, exit, true);
            if (!body) return exit;
            return emit_artifact(handle_export(*body, limits, *export_format(*format)));
          }};
}

Command model_command(CLI::App& app) {
  auto file = std::make_shared<DocumentFile>();
  CLI::App* c = app.add_subcommand("model", "the <TreeNodesModel> skeleton of a BehaviorTree.CPP file, to fill in");
  c->add_option("FILE", file->path,
                "the BehaviorTree.CPP XML file (its <include>s read relative to it); - for standard input")
      ->required()
      ->type_name("");
  c->add_option("MODEL", file->model, "a model file to extend: kept as it is, the missing entries added at its end")
      ->type_name("");
  c->footer(
      "Prints a model file with an entry for every node ID the file's trees use that has no model\n"
      "yet: each action with pre=\"\" post=\"\", each condition with literal=\"<ID>\", each custom control\n"
      "or decorator with kind=\"\" (Nav2's RecoveryNode, PipelineSequence and RoundRobin with their\n"
      "kinds), with its ports and a comment saying where it is used; with MODEL, that file with\n"
      "the entries added. Fill them in and include the file, or give it to solve beside the tree\n"
      "(docs/btcpp.md, \"From your tree to an answer\").\n\n"
      "exit codes: 0 written, 1 internal error, 2 invalid input");
  return {c, [=] {
            int exit = 0;
            const api::Limits limits;
            DocumentFile input = *file;
            input.format = "btcpp";
            std::optional<std::string> body = load_document(input, limits, exit, true);
            if (!body) return exit;
            return emit_artifact(handle_model(*body, limits));
          }};
}

Command serve_command(CLI::App& app) {
  auto config = std::make_shared<ServeConfig>();
  CLI::App* c = app.add_subcommand("serve", "run the HTTP service (serve --help lists its flags)");
  add_serve_flags(*c, *config);
  return {c, [=] {
            finish_serve_config(*config);
            return serve(*config);
          }};
}

int probe(std::string url) {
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

Command probe_command(CLI::App& app) {
  auto url = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("probe", "exit 0 when URL/readyz answers 200 (container health checks)");
  c->add_option("URL", *url, "like http://127.0.0.1:8080");
  c->footer(
      "GETs URL/readyz (by default 127.0.0.1 at the port the file CBTREQ_PORT_FILE names holds,\n"
      "else at CBTREQ_PORT, else 8080).\n\n"
      "exit codes: 0 it answered 200, 1 otherwise, 2 usage");
  return {c, [=] { return probe(*url); }};
}

std::string version_text() {
  return "cbtreq " + std::string(api::version()) + " (commit " + std::string(api::git_commit()) + ", Z3 " +
         Z3_get_full_version() + ")";
}

// Hidden: `cbtreq qe-child PATH`, the process the server spawns for a qe solve; `help` and
// `version` as words.
void internal_commands(CLI::App& app, std::vector<Command>& commands) {
  auto path = std::make_shared<std::string>();
  CLI::App* child = app.add_subcommand("qe-child")->group("");
  child->add_option("PATH", *path)->required();
  commands.push_back({child, [=] { return qe_child_main(*path); }});
  commands.push_back({app.add_subcommand("version")->group(""), [] {
                        std::cout << version_text() << "\n";
                        return 0;
                      }});
  commands.push_back({app.add_subcommand("help")->group(""), [&app] {
                        app.clear();  // or help() would describe the chosen subcommand, help
                        std::cout << app.help();
                        return 0;
                      }});
}

}  // namespace

int run_cli(int argc, char** argv) try {
  CLI::App app(
      "Computes the initial requirements of a conditioned behavior tree: the exact condition on\n"
      "the initial state under which some plan of the tree can be carried out.",
      "cbtreq");
  app.set_version_flag("--version", version_text(), "version, git commit and Z3 version");
  app.require_subcommand(1);
  app.footer(kExitCodes);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.get_formatter()->column_width(28);
  std::vector<Command> commands;
  auto add = [&](Command c) { commands.push_back(std::move(c)); };
  add(solve_command(app, "solve"));
  add(solve_command(app, "check"));
  add(plain_command(app, "validate", "parse and model-check only; print what POST /validate returns",
                    "Prints {\"valid\": true, \"conditions\", \"actions\", \"horizon\", \"nodes\", \"semantics\", "
                    "\"tree\"}\n(tree: the nodes as the playground draws them), or the problem document POST "
                    "/requirements\nwould give.\n\nexit codes: 0 valid, 1 internal error, 2 invalid input",
                    [](const std::string& b, const api::Limits& l) { return handle_validate(b, l); }));
  add(plain_command(app, "encode", "print the paper's encoding of a CBT as SMT-LIB2",
                    "Prints the paper's encoding of the tree (formulas (1)-(4) and the plans of Algorithm 1) as\n"
                    "an SMT-LIB2 script with named assertions, for re-checking with any solver.\n\n"
                    "exit codes: 0 encoded, 1 internal error, 2 invalid input or too large to encode",
                    [](const std::string& b, const api::Limits& l) { return handle_encode(b, l); }));
  add(export_command(app));
  add(lint_command(app));
  add(render_command(app));
  add(model_command(app));
  add(serve_command(app));
  add(probe_command(app));
  internal_commands(app, commands);
  std::vector<std::string> args = OptionFlags::with_flag_values(std::vector<std::string>(argv + 1, argv + argc));
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << version_text() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    const std::vector<CLI::App*> chosen = app.get_subcommands();
    return usage_error(e.what(), chosen.empty() ? "" : chosen.front()->get_name());
  }
  for (const Command& c : commands)
    if (c.app->parsed()) return c.run();
  return usage_error("missing command", "");
} catch (const std::exception& e) {
  std::cerr << "cbtreq: internal error: " << e.what() << "\n";
  return 1;
}

}  // namespace cbt::server

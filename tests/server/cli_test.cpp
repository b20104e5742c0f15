// The cbtreq binary as a user runs it: examples/*.json against their *.expected.json, the exit
// codes, and the SMT-LIB encoding re-checked by the z3 command-line tool.
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>

#include <thread>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/document_writer.hpp"
#include "api/option_table.hpp"
#include "api/version.hpp"
#include "tests/run_support.hpp"
#include "tests/support.hpp"

namespace cbt::test {
namespace {

namespace fs = std::filesystem;

const std::string kBin = CBTREQ_BIN;
const fs::path kExamples = fs::path(CBTREQ_SOURCE_DIR) / "examples";

TEST(Cli, ExamplesGiveTheirExpectedAnswer) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kExamples)) {
    const fs::path p = entry.path();
    if (p.extension() != ".json" || p.stem().extension() == ".expected") continue;
    fs::path expected = p;
    expected.replace_extension(".expected.json");
    ASSERT_TRUE(fs::exists(expected)) << "example without expected answer: " << p;
    auto want = nlohmann::json::parse(slurp(expected));
    for (const char* engine : {"allsat", "qe"}) {
      Outcome r = run(kBin + " solve --engine " + engine + " " + p.string());
      ASSERT_EQ(r.exit_code, 0) << p << "\n" << r.out << r.err;
      auto got = nlohmann::json::parse(r.out);
      for (const auto& [key, value] : want.items()) EXPECT_EQ(got[key], value) << p << " " << key << " " << engine;
      EXPECT_EQ(got["engine"], engine);
    }
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// Every examples/NAME.xml of an examples/NAME.json is what `cbtreq export` writes for it (so
// they stay up to date) and gives NAME.expected.json under the JSON's semantics, both engines;
// an XML example without a JSON twin has an expected answer of its own.
TEST(Cli, XmlExamplesAreTheExportOfTheJsonOnesAndGiveTheirExpectedAnswer) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kExamples)) {
    const fs::path xml = entry.path();
    if (xml.extension() != ".xml") continue;
    fs::path twin = xml, expected = xml;
    twin.replace_extension(".json");
    expected.replace_extension(".expected.json");
    ASSERT_TRUE(fs::exists(expected)) << "XML example without expected answer: " << xml;
    std::string semantics = "execution", outcomes;  // outcomes: the JSON's, as flags (XML holds no options)
    if (fs::exists(twin)) {
      Outcome exported = run(kBin + " export " + twin.string());
      ASSERT_EQ(exported.exit_code, 0) << twin << exported.err;
      EXPECT_EQ(exported.out, slurp(xml)) << xml << " is not what `cbtreq export " << twin << "` writes";
      const nlohmann::json options = nlohmann::json::parse(slurp(twin)).value("options", nlohmann::json::object());
      semantics = options.value("semantics", "plans");
      if (semantics == "compare") continue;  // its answer has no one requirements document
      for (const char* o : {"outcomes", "max_failures", "may_fail_all"})
        if (options.contains(o)) {
          std::string flag = std::string(" --") + o + " ";
          std::replace(flag.begin(), flag.end(), '_', '-');
          outcomes += flag + (options[o].is_string() ? options[o].get<std::string>() : options[o].dump());
        }
    }
    const nlohmann::json want = nlohmann::json::parse(slurp(expected));
    for (const char* engine : {"allsat", "qe"}) {
      Outcome r = run(kBin + " solve --engine " + engine + " --semantics " + semantics + outcomes + " " + xml.string());
      ASSERT_EQ(r.exit_code, 0) << xml << "\n" << r.out << r.err;
      const nlohmann::json got = nlohmann::json::parse(r.out);
      EXPECT_EQ(got["requirements"], want["requirements"]) << xml << " " << engine;
    }
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

// --failure-profile on the Nav2-style navigator (examples/README.md): all 16 states survive no
// failure, the 8 unblocked ones one, none two, which is the unbounded answer.
TEST(Cli, TheFailureProfileOfTheNavigator) {
  Outcome r = run(kBin + " solve --failure-profile true " + (kExamples / "exec_outcomes_nav2.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json p = nlohmann::json::parse(r.out)["k_profile"];
  ASSERT_EQ(p["steps"].size(), 3u) << p;
  const int states[] = {16, 8, 0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(p["steps"][k]["max_failures"], k);
    EXPECT_EQ(p["steps"][k]["states"], states[k]) << p;
  }
  EXPECT_EQ(p["steps"][1]["fraction"], 0.5);
  EXPECT_EQ(p["unbounded"]["states"], 0);
  EXPECT_EQ(p["settled"], true);
}

TEST(Cli, XmlFilesAreReadByExtensionOrFlagWithTheirIncludes) {
  const std::string paper = (kExamples / "paper.xml").string();
  Outcome r = run(kBin + " solve " + paper);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["semantics"], "execution");
  r = run(kBin + " solve --format btcpp - < " + paper);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_EQ(run(kBin + " solve --format json - < " + paper).exit_code, 2);  // not JSON
  // export --format json: the JSON document the XML stands for, which solves the same
  r = run(kBin + " export --format json " + paper);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path exported = fs::temp_directory_path() / ("cbtreq-export-" + std::to_string(::getpid()) + ".json");
  std::ofstream(exported) << r.out;
  r = run(kBin + " solve " + exported.string());
  fs::remove(exported);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_EQ(run(kBin + " export --format yaml " + paper).exit_code, 2);
  // includes, relative to the including file, nested
  const fs::path dir = fs::temp_directory_path() / ("cbtreq-include-" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "main.xml") << R"(<root main_tree_to_execute="Main"><include path="sub/trees.xml"/>
<BehaviorTree ID="Main"><Sequence><SubTree ID="Fetch"/><Use/></Sequence></BehaviorTree></root>)";
  std::ofstream(dir / "sub" / "trees.xml") << R"(<root><include path="models.xml"/>
<BehaviorTree ID="Fetch"><Fallback><Near/><Pass/></Fallback></BehaviorTree></root>)";
  std::ofstream(dir / "sub" / "models.xml") << R"(<root><TreeNodesModel>
<Condition ID="Near" literal="ObjectNear"/><Action ID="Pass" pre="!ObjectNear" post="ObjectNear"/>
<Action ID="Use" pre="ObjectNear ObjectFunctioning" post=""/></TreeNodesModel></root>)";
  r = run(kBin + " solve " + (dir / "main.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "ObjectFunctioning");
  // --main-tree picks another of the trees (an included one here), over main_tree_to_execute
  r = run(kBin + " solve --main-tree Fetch " + (dir / "main.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "true");
  r = run(kBin + " validate --main-tree Nope " + (dir / "main.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("main_tree names \\\"Nope\\\", but no <BehaviorTree> has that ID (the trees: Fetch, Main)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(run(kBin + " solve --main-tree Main " + (kExamples / "paper.json").string()).exit_code, 2);
  // from a tree to an answer: the model's skeleton, filled in, given beside the tree
  std::ofstream(dir / "door.xml") << R"(<root BTCPP_format="4"><BehaviorTree ID="Main">
<Sequence><Fallback><IsOpen/><Open/></Fallback><Enter/></Sequence></BehaviorTree></root>)";
  r = run(kBin + " model " + (dir / "door.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 entries to fill in"), std::string::npos) << r.err;
  std::string skeleton = r.out;
  for (auto [from, to] :
       {std::pair<std::string, std::string>{R"(ID="IsOpen" pre="" post="")", R"(ID="IsOpen" pre="Open" post="")"},
        {R"(ID="Open" pre="" post="")", R"(ID="Open" pre="!Locked" post="Open")"},
        {R"(ID="Enter" pre="" post="")", R"(ID="Enter" pre="Open" post="Inside")"}}) {
    ASSERT_NE(skeleton.find(from), std::string::npos) << skeleton;
    skeleton.replace(skeleton.find(from), from.size(), to);
  }
  std::ofstream(dir / "door_model.xml") << skeleton;
  r = run(kBin + " solve --model " + (dir / "door_model.xml").string() + " " + (dir / "door.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "Open | !Locked");
  // a model file that includes another (relative to it) is read with it
  std::ofstream(dir / "sub" / "outer_model.xml") << R"(<root><include path="../door_model.xml"/></root>)";
  r = run(kBin + " solve --model " + (dir / "sub" / "outer_model.xml").string() + " " + (dir / "door.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "Open | !Locked");
  // run again with the model: nothing left to fill in, the file comes back as it was
  r = run(kBin + " model " + (dir / "door.xml").string() + " " + (dir / "door_model.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, skeleton);
  EXPECT_NE(r.err.find("every node ID the trees use has a model"), std::string::npos) << r.err;
  EXPECT_EQ(
      run(kBin + " solve --model " + (dir / "nowhere.xml").string() + " " + (dir / "door.xml").string()).exit_code, 2);
  fs::remove(dir / "sub" / "models.xml");
  r = run(kBin + " solve " + (dir / "main.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot include \"models.xml\""), std::string::npos) << r.err;
  // an include, or an --assume file, that is a FIFO (or any file but a regular one) is refused
  // at once instead of blocking for a writer that never comes
  ASSERT_EQ(::mkfifo((dir / "sub" / "models.xml").c_str(), 0600), 0);
  r = run("timeout 10 " + kBin + " solve " + (dir / "main.xml").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  r = run("timeout 10 " + kBin + " solve --assume " + (dir / "sub" / "models.xml").string() + " " + paper);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  fs::remove_all(dir);
  r = run(kBin + " lint " + (kExamples / "nav2_navigate.xml").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("nav2_navigate.xml:"), std::string::npos) << r.out;  // FILE:LINE: CODE: REASON
  EXPECT_EQ(r.out.find(": /tree"), std::string::npos) << r.out;
}

TEST(Cli, PaperExampleFromStandardInput) {
  Outcome r = run(kBin + " solve - < " + (kExamples / "paper.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["requirements"]["formula"], "ObjectFunctioning");
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, InvalidInputExitsTwoWithProblemOnStdoutAndOneLineOnStderr) {
  Outcome r = run("echo '{\"tree\": {\"type\": \"action\", \"action\": \"Pas\"}}' | " + kBin + " solve -");
  EXPECT_EQ(r.exit_code, 2);
  auto problem = nlohmann::json::parse(r.out);
  EXPECT_EQ(problem["status"], 422);
  EXPECT_EQ(problem["errors"][0]["pointer"], "/tree/action");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("unknown action 'Pas'"), std::string::npos) << r.err;

  r = run("echo '{' | " + kBin + " solve -");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], 400);
}

// render, encode and export write a file: on a problem standard output stays empty, and the
// problem document goes to standard error (`> tree.svg` never holds JSON); an XML include that
// cannot be read is such a problem too.
TEST(Cli, RenderEncodeAndExportWriteNothingOnAProblem) {
  const std::string bad = "echo '{\"tree\": {\"type\": \"action\", \"action\": \"Pas\"}}' | ";
  for (const char* command : {"render", "encode", "export"}) {
    Outcome r = run(bad + kBin + " " + command + " -");
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_TRUE(r.out.empty()) << command << ": " << r.out;
    EXPECT_NE(r.err.find("\"status\": 422"), std::string::npos) << command << ": " << r.err;
    EXPECT_NE(r.err.find("cbtreq: "), std::string::npos) << command << ": " << r.err;
  }
  const fs::path dir = fs::temp_directory_path() / ("cbtreq-artifact-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "main.xml") << R"(<root><include path="missing.xml"/><BehaviorTree><A/></BehaviorTree></root>)";
  Outcome r = run(kBin + " render " + (dir / "main.xml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("missing.xml"), std::string::npos) << r.err;
  fs::remove_all(dir);
  EXPECT_EQ(run(bad + kBin + " validate -").out.empty(), false);  // validate's answer is the problem
}

TEST(Cli, TimeBudgetExitsThree) {
  fs::path f = fs::temp_directory_path() / "cbtreq-cli-chain.json";
  std::ofstream(f) << fallback_chain_document(14);
  Outcome r = run(kBin + " solve --timeout-ms 1 " + f.string());
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  auto problem = nlohmann::json::parse(r.out);
  EXPECT_EQ(problem["status"], 504);
  EXPECT_EQ(problem["type"], "urn:cbtreq:problem:timeout");
  fs::remove(f);
}

// Runs a shell command line with its standard error on a pseudo-terminal (its standard output
// is the command line's business): the exit code and what the terminal received.
Outcome run_on_terminal(const std::string& command_line) {
  int master = -1;
  const pid_t child = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (child == 0) {
    ::execl("/bin/sh", "sh", "-c", command_line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  EXPECT_GT(child, 0);
  std::string terminal;
  char buf[4096];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) terminal.append(buf, static_cast<std::size_t>(n));
  ::close(master);  // read() ends with EIO once the child and its children have closed the terminal
  int status = 0;
  ::waitpid(child, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", terminal};
}

// A solve of random 1000/64 seed 16 under the execution semantics (thousands of primes: seconds
// of work) stopped by a budget of 700 ms: the progress line is written while it works, in
// place, and erased before the problem's line; --quiet and a standard error that is no
// terminal get none.
TEST(Cli, SolveShowsItsProgressOnATerminal) {
  api::Request req;
  req.model = bench::random_tree(16, bench::load_params(1000, 64));
  req.options.semantics = Semantics::execution;
  req.options.timeout_ms = 700;
  const fs::path f = fs::temp_directory_path() / ("cbtreq-cli-progress-" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << api::to_document(req).dump();
  const std::string solve = kBin + " solve " + f.string() + " >/dev/null";
  const Outcome shown = run_on_terminal(solve);
  EXPECT_EQ(shown.exit_code, 3) << shown.err;
  EXPECT_NE(shown.err.find("\rcbtreq: allsat, "), std::string::npos) << shown.err;
  EXPECT_NE(shown.err.find(" s\x1b[K"), std::string::npos) << shown.err;
  const std::size_t problem = shown.err.find("cbtreq: Time budget exceeded");
  ASSERT_NE(problem, std::string::npos) << shown.err;
  EXPECT_EQ(shown.err.substr(0, problem).substr(problem - 4), "\r\x1b[K") << shown.err;  // erased first
  EXPECT_EQ(shown.err.find("\x1b", problem), std::string::npos);                         // nothing after it

  const Outcome quiet = run_on_terminal(kBin + " solve --quiet " + f.string() + " >/dev/null");
  EXPECT_EQ(quiet.exit_code, 3);
  EXPECT_EQ(quiet.err.find("\x1b"), std::string::npos) << quiet.err;
  const Outcome piped = run(kBin + " solve " + f.string());
  EXPECT_EQ(piped.exit_code, 3);
  EXPECT_EQ(piped.err, "cbtreq: Time budget exceeded: no answer within the time budget of 700 ms\n");
  fs::remove(f);
}

// qe's tactics ignore their interrupt for long stretches on larger formulas (a 3 s budget once
// ended after 18 s), so the qe engine runs in a child process that is killed on time.
TEST(Cli, QeEngineKeepsItsTimeBudget) {
  std::string doc = R"({"actions": {)";
  for (int i = 0; i < 400; ++i)
    doc += std::string(i ? "," : "") + "\"A" + std::to_string(i) + R"(": {"pre": ["x)" + std::to_string(i % 60) +
           R"("], "post": ["x)" + std::to_string((i + 1) % 60) + "\"]}";
  doc += R"(}, "tree": {"type": "fallback", "children": [)";
  for (int i = 0; i < 400; ++i)
    doc += std::string(i ? "," : "") + R"({"type": "sequence", "children": [{"type": "condition", "condition": "g)" +
           std::to_string(i % 8) + R"("}, {"type": "action", "action": "A)" + std::to_string(i) +
           R"("}, {"type": "action", "action": "A)" + std::to_string((i + 1) % 400) + "\"}]}";
  doc += "]}}";
  fs::path f = fs::temp_directory_path() / "cbtreq-cli-qe-budget.json";
  std::ofstream(f) << doc;
  auto started = std::chrono::steady_clock::now();
  Outcome r = run(kBin + " solve --engine qe --timeout-ms 1000 " + f.string());
  auto took = std::chrono::steady_clock::now() - started;
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["type"], "urn:cbtreq:problem:timeout");
  EXPECT_LT(took, std::chrono::seconds(4));  // budget + 1 s grace + start-up, not 18 s
  fs::remove(f);
}

TEST(Cli, MaxCubesIsItsOwnError) {
  std::string doc = fallback_chain_document(6, R"({"max_cubes": 10})");
  fs::path f = fs::temp_directory_path() / "cbtreq-cli-max-cubes.json";
  std::ofstream(f) << doc;
  Outcome r = run(kBin + " solve " + f.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  auto problem = nlohmann::json::parse(r.out);
  EXPECT_EQ(problem["status"], 422);
  EXPECT_EQ(problem["type"], "urn:cbtreq:problem:result-too-large");
  fs::remove(f);
}

TEST(Cli, ValidatePrintsWhatPostValidateReturns) {
  Outcome ok = run(kBin + " validate " + (kExamples / "paper.json").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["horizon"], 2);
  EXPECT_EQ(j["nodes"], 5);
  Outcome bad = run("echo '{\"tree\": {\"type\": \"parallel\", \"children\": []}}' | " + kBin + " validate -");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(bad.out)["errors"][0]["pointer"], "/tree/children");
}

TEST(Cli, ProbeFailsWhenNothingAnswers) {
  Outcome r = run(kBin + " probe http://127.0.0.1:1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/readyz"), std::string::npos) << r.err;
  EXPECT_EQ(run(kBin + " probe http://a http://b").exit_code, 2);
  Outcome by_port = run("CBTREQ_PORT=1 " + kBin + " probe");  // no URL: 127.0.0.1 at CBTREQ_PORT
  EXPECT_EQ(by_port.exit_code, 1);
  EXPECT_NE(by_port.err.find("http://127.0.0.1:1/readyz"), std::string::npos) << by_port.err;
  EXPECT_EQ(run(kBin + " serve --port nope").exit_code, 2);
  Outcome help = run(kBin + " serve --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("CBTREQ_PORT"), std::string::npos);
}

TEST(Cli, UsageHelpAndVersion) {
  EXPECT_EQ(run(kBin).exit_code, 2);
  EXPECT_EQ(run(kBin + " frobnicate").exit_code, 2);
  EXPECT_EQ(run(kBin + " solve").exit_code, 2);
  EXPECT_EQ(run(kBin + " solve --engine bdd x.json").exit_code, 2);
  EXPECT_EQ(run(kBin + " solve --timeout-ms -3 x.json").exit_code, 2);
  EXPECT_EQ(run(kBin + " solve /nonexistent/file.json").exit_code, 2);
  Outcome help = run(kBin + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(run(kBin + " help").out, help.out);
  EXPECT_EQ(help.out.find("qe-child"), std::string::npos) << "internal";
  Outcome solve_help = run(kBin + " solve --help");
  EXPECT_EQ(solve_help.exit_code, 0);
  EXPECT_NE(solve_help.out.find("--timeout-ms"), std::string::npos);
  // every command has its --help: its flags, what it prints and its exit codes
  for (const char* command : {"solve", "check", "validate", "encode", "export", "lint", "render", "serve", "probe"}) {
    EXPECT_NE(help.out.find(std::string("\n  ") + command + " "), std::string::npos) << command;
    Outcome h = run(kBin + " " + command + " --help");
    EXPECT_EQ(h.exit_code, 0) << command;
    EXPECT_EQ(h.out.rfind("Usage: cbtreq " + std::string(command), h.out.find("Usage:")), h.out.find("Usage:"))
        << h.out;
    EXPECT_NE(h.out.find("exit codes: 0"), std::string::npos) << h.out;
  }
  // a usage error is one line naming the command's --help
  Outcome twice = run(kBin + " solve a.json b.json");
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_EQ(std::count(twice.err.begin(), twice.err.end(), '\n'), 1) << twice.err;
  EXPECT_NE(twice.err.find("(see cbtreq solve --help)"), std::string::npos) << twice.err;
  EXPECT_EQ(run(kBin + " render --cube 1 --state A x.json").exit_code, 2);  // one or the other
  EXPECT_EQ(run(kBin + " render --cube 0 x.json").exit_code, 2);
  EXPECT_EQ(run(kBin + " export --format json x.json").exit_code, 2);
  Outcome version = run(kBin + " --version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("Z3 4."), std::string::npos) << version.out;
}

// The version is written once: project() in CMakeLists.txt, which CHANGELOG.md's first entry
// must name; --version and /version print it with the commit read at build time.
TEST(Cli, TheVersionComesFromOnePlace) {
  const std::string changelog = slurp(fs::path(CBTREQ_SOURCE_DIR) / "CHANGELOG.md");
  const std::size_t entry = changelog.find("\n## ");
  ASSERT_NE(entry, std::string::npos);
  EXPECT_EQ(changelog.substr(entry + 4, api::version().size() + 1), std::string(api::version()) + " ");
  Outcome v = run(kBin + " --version");
  EXPECT_EQ(v.out.rfind("cbtreq " + std::string(api::version()) + " (commit " + std::string(api::git_commit()), 0), 0u)
      << v.out;
  EXPECT_NE(api::git_commit(), "");
}

// Inputs that are not documents: too large, a directory, an unwritable output, a bad flag.
TEST(Cli, HostileInputsAndOutputs) {
  Outcome zero = run("head -c 2000000 /dev/zero | " + kBin + " solve -");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(zero.out)["type"], "urn:cbtreq:problem:payload-too-large");
  Outcome dir = run(kBin + " solve " + kExamples.string());
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_NE(dir.err.find("is a directory"), std::string::npos) << dir.err;
  Outcome full = run(kBin + " solve " + (kExamples / "paper.json").string() + " > /dev/full");
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("cannot write the output"), std::string::npos) << full.err;
  Outcome bad = run(kBin + " solve --frobnicate x.json");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;  // one line, not the usage
  EXPECT_NE(bad.err.find("--frobnicate"), std::string::npos);
  Outcome utf = run("printf '{\"tree\": \"\\377\"}' | " + kBin + " solve -");
  EXPECT_EQ(utf.exit_code, 2) << utf.err;
  EXPECT_EQ(nlohmann::json::parse(utf.out)["type"], "urn:cbtreq:problem:malformed-json");
  Outcome eq = run(kBin + " solve --engine=qe --timeout-ms=5000 " + (kExamples / "paper.json").string());
  EXPECT_EQ(eq.exit_code, 0) << eq.err;
  EXPECT_EQ(nlohmann::json::parse(eq.out)["engine"], "qe");
}

// solve has one flag per option of the table, each overriding the document's option; the qe
// child gets them all, not only the engine and the budget.
TEST(Cli, EveryOptionOfTheTableIsAFlagOfSolve) {
  Outcome help = run(kBin + " solve --help");
  for (const api::OptionSpec& s : api::option_specs())
    EXPECT_NE(help.out.find(s.flag()), std::string::npos) << s.flag();
  const fs::path f = fs::temp_directory_path() / ("cbtreq-cli-chain-" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << fallback_chain_document(3);  // 8 cubes
  for (const char* engine : {"allsat", "qe"}) {
    Outcome few = run(kBin + " solve --engine " + engine + " --max-cubes=2 " + f.string());
    EXPECT_NE(few.exit_code, 0) << engine;
    EXPECT_EQ(nlohmann::json::parse(few.out)["type"], "urn:cbtreq:problem:result-too-large") << engine << few.out;
  }
  Outcome plans = run(kBin + " solve --semantics plans " + f.string());
  EXPECT_EQ(plans.exit_code, 0) << plans.err;
  EXPECT_EQ(nlohmann::json::parse(plans.out)["requirements"]["dnf"].size(), 8u);
  Outcome bad = run(kBin + " solve --semantics ticks " + f.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(R"(semantics must be "plans")"), std::string::npos) << bad.err;
  EXPECT_EQ(run(kBin + " solve --max-cubes").exit_code, 2);
  Outcome capped = run(kBin + " solve --timeout-ms 180000 " + f.string());
  EXPECT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.err.find("--timeout-ms 180000 is above its ceiling; 60000 is used"), std::string::npos)
      << capped.err;
  EXPECT_TRUE(run(kBin + " solve --timeout-ms 60000 " + f.string()).err.empty());
  Outcome serve = run(kBin + " serve --help");
  EXPECT_NE(serve.out.find("--host ADDR"), std::string::npos) << serve.out;
  EXPECT_NE(serve.out.find("--log-format text|json"), std::string::npos) << serve.out;
  fs::remove(f);
}

TEST(Cli, StateAssumeAndExplainFlagsSetTheDocumentsFields) {
  const std::string door = (kExamples / "door.json").string();
  Outcome r = run(
      kBin + " solve --semantics execution --state 'Inside, !DoorOpen' --assume '!DoorOpen | !DoorLocked; HasKey' " +
      door);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  nlohmann::json got = nlohmann::json::parse(r.out);
  EXPECT_EQ(got["check"]["state"], nlohmann::json::parse(R"({"Inside": true, "DoorOpen": false})"));
  EXPECT_EQ(got["assume"], nlohmann::json::parse(R"([["!DoorOpen", "!DoorLocked"], ["HasKey"]])"));
  EXPECT_FALSE(got.contains("witnesses"));

  const fs::path clauses = fs::temp_directory_path() / ("cbtreq-cli-assume-" + std::to_string(::getpid()));
  std::ofstream(clauses) << "!DoorOpen | !DoorLocked\nHasKey\n";
  r = run(kBin + " solve --assume " + clauses.string() + " --explain --semantics=execution " + door);
  fs::remove(clauses);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  got = nlohmann::json::parse(r.out);
  EXPECT_EQ(got["assume"], nlohmann::json::parse(R"([["!DoorOpen", "!DoorLocked"], ["HasKey"]])"));
  EXPECT_EQ(got["requirements"]["formula"], "true");
  EXPECT_EQ(got["witnesses"].size(), 1u);

  // a condition named twice is the 400 of the JSON object that names it twice, not the last
  for (const char* twice : {"'Inside,!Inside'", "'Inside,Inside'", "'!Inside,Inside'"}) {
    const Outcome t = run(kBin + " solve --semantics execution --state " + twice + " " + door);
    EXPECT_EQ(t.exit_code, 2) << twice << t.out;
    EXPECT_NE(t.out.find("\"/initial_state/Inside\""), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("occurs more than once"), std::string::npos) << t.out;
  }
  r = run(kBin + " solve --semantics execution --state 'Nowhere' " + door);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["errors"][0]["pointer"], "/initial_state/Nowhere") << r.out;
  r = run(kBin + " solve --assume 'HasKey; !HasKey' " + door);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["type"], "urn:cbtreq:problem:unsatisfiable-assumption") << r.out;
  EXPECT_EQ(run(kBin + " validate --state Inside " + door).exit_code, 2);  // solve's and check's flags only

  r = run(kBin + " check --semantics execution --state 'DoorLocked' --assume 'HasKey' " + door);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  got = nlohmann::json::parse(r.out);
  EXPECT_EQ(got["check"]["holds"], true) << r.out;
  EXPECT_FALSE(got.contains("requirements"));
  r = run(kBin + " check --semantics execution --state 'DoorLocked' " + door);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["check"]["counterexample"]["HasKey"], false) << r.out;
  EXPECT_EQ(run(kBin + " check " + door).exit_code, 2);  // no state to check
}

TEST(Cli, LintPrintsOneLinePerFindingAndExitsOneWithFindings) {
  const std::string door = (kExamples / "door.json").string();
  Outcome r = run(kBin + " lint " + door);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.out, door + ": /actions/SmashDoor: unused-action: action 'SmashDoor' is defined but no node uses it\n");
  r = run(kBin + " lint --json - < " + door);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["diagnostics"][0]["code"], "unused-action") << r.out;
  r = run(kBin + " lint " + (kExamples / "paper.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  r = run(kBin + " lint --assume 'HasKey; !HasKey' " + door);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("Unsatisfiable assumption"), std::string::npos) << r.err;
  EXPECT_EQ(run(kBin + " lint --engine qe " + door).exit_code, 2);           // not a flag of lint
  const std::string dead = (kExamples / "plans_dead_branch.json").string();  // README's lines
  r = run(kBin + " lint " + dead);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.out, dead +
                       ": /tree/children/0/children/1: always-fails: the precondition of 'NeedX' is false in "
                       "every allowed state that ticks it\n");
  r = run(kBin + " lint --semantics plans " + dead);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.out, dead +
                       ": /tree/children/0: dead-node: no plan that runs and reaches the goal is made with it "
                       "(nor with anything below it)\n");
  const std::string nav = (kExamples / "exec_outcomes_nav2.json").string();  // docs/input-format.md's line
  r = run(kBin + " lint " + nav);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_EQ(r.out, nav +
                       ": /tree/children/0/children/1/children/1: recovery-never-helps: removing it leaves robust R "
                       "unchanged for max_failures 0 to 1: it turns no failure into a success\n");
  EXPECT_EQ(run(kBin + " lint --outcomes nominal " + nav).out, "");
  for (const char* typo : {"typo.json", "typo.xml"}) {  // the document's warnings, first, as findings
    const std::string f = (kExamples / typo).string();
    r = run(kBin + " lint " + f);
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_EQ(r.out,
              f + (std::string(typo) == "typo.xml" ? ":13" : ": /actions/PassObject/pre/0") +
                  ": undeclared-condition: condition 'ObjectNeer' is not declared in \"conditions\" (did you mean "
                  "'ObjectNear'?)\n");
    EXPECT_EQ(run(kBin + " lint --ignore undeclared-condition " + f).exit_code, 0);
  }
  r = run(kBin + " solve --strict true " + (kExamples / "typo.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("(options.strict)"), std::string::npos) << r.err;
  r = run(kBin + " lint --semantics compare " + dead);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;  // a 501: asks for what is not built
  EXPECT_NE(r.err.find("not under \"compare\""), std::string::npos) << r.err;
  EXPECT_NE(run(kBin + " lint --help").out.find("exit codes: 0 no finding as severe as --fail-on"), std::string::npos);
}

// lint in CI: --ignore, --fail-on, SARIF, and unused entries of a shared model left out
TEST(Cli, LintForContinuousIntegration) {
  const std::string door = (kExamples / "door.json").string();
  Outcome r = run(kBin + " lint --ignore unused-action " + door);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  r = run(kBin + " lint --fail-on error " + door);  // a warning is printed but does not fail
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("unused-action"), std::string::npos);
  EXPECT_EQ(run(kBin + " lint --fail-on never " + door).exit_code, 0);
  EXPECT_EQ(run(kBin + " lint --ignore no-such-code " + door).exit_code, 2);
  EXPECT_EQ(run(kBin + " lint --format yaml " + door).exit_code, 2);
  r = run(kBin + " lint --format sarif " + door);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json sarif = nlohmann::json::parse(r.out);
  EXPECT_EQ(sarif["version"], "2.1.0");
  const nlohmann::json& run0 = sarif["runs"][0];
  EXPECT_EQ(run0["tool"]["driver"]["name"], "cbtreq");
  EXPECT_EQ(run0["tool"]["driver"]["rules"].size(), 13u);
  ASSERT_EQ(run0["results"].size(), 1u);
  const nlohmann::json& result = run0["results"][0];
  EXPECT_EQ(result["ruleId"], "unused-action");
  EXPECT_EQ(run0["tool"]["driver"]["rules"][result["ruleIndex"].get<int>()]["id"], "unused-action");
  EXPECT_EQ(result["level"], "warning");
  EXPECT_EQ(result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"], door);
  EXPECT_EQ(result["properties"]["pointer"], "/actions/SmashDoor");
  // XML: a node's finding at its line in its file, an unused entry of a model file beside the
  // tree left out unless --shared-model, the body's own unused entry reported at its line
  const fs::path dir = fs::temp_directory_path() / ("cbtreq-lint-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "tree.xml") << R"(<root BTCPP_format="4"><BehaviorTree ID="Main">
<Fallback><Go/><Go/></Fallback></BehaviorTree>
<TreeNodesModel>
<Action ID="Local" pre="" post="x"/></TreeNodesModel></root>)";
  std::ofstream(dir / "model.xml") << R"(<root><TreeNodesModel>
<Action ID="Go" pre="" post="At"/>
<Action ID="Spare" pre="" post="y"/>
</TreeNodesModel></root>)";
  const std::string files = " --model " + (dir / "model.xml").string() + " " + (dir / "tree.xml").string();
  r = run(kBin + " lint" + files);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string tree = (dir / "tree.xml").string();
  EXPECT_EQ(r.out, tree + ":4: unused-action: action 'Local' is defined but no node uses it\n" + tree +
                       ":4: unused-condition: condition 'x' is mentioned by no node, no action a node uses, the goal "
                       "nor the assumption\n" +
                       tree +
                       ":2: unreachable-child: never ticked: an earlier child of the fallback succeeds from every "
                       "state that ticks it\n")
      << r.out;
  // a subtree used twice: a finding of every copy once, one of some copies with which
  std::ofstream(dir / "twice.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main">
<BehaviorTree ID="Main"><Sequence><SubTree ID="Step"/><SubTree ID="Step"/></Sequence></BehaviorTree>
<BehaviorTree ID="Step"><Fallback><IsX/>
<MakeX/><Never/>
</Fallback></BehaviorTree>
<TreeNodesModel><Condition ID="IsX" literal="x"/><Action ID="MakeX" pre="" post="x"/>
<Action ID="Never" pre="" post=""/></TreeNodesModel></root>)";
  const std::string twice = (dir / "twice.xml").string();
  r = run(kBin + " lint " + twice);
  // in preorder: Never (unreachable in both copies), then the second copy's IsX and MakeX
  EXPECT_EQ(r.out, twice +
                       ":4: unreachable-child: never ticked: an earlier child of the fallback succeeds from every "
                       "state that ticks it (all 2 copies of a subtree)\n" +
                       twice +
                       ":3: always-succeeds: 'x' holds in every allowed state that ticks it: the test tests "
                       "nothing (copy 2 of 2 of a subtree)\n" +
                       twice +
                       ":4: unreachable-child: never ticked: an earlier child of the fallback succeeds from every "
                       "state that ticks it (copy 2 of 2 of a subtree)\n")
      << r.out;
  r = run(kBin + " lint --shared-model" + files);
  EXPECT_NE(r.out.find((dir / "model.xml").string() + ":3: unused-action: action 'Spare'"), std::string::npos) << r.out;
  r = run(kBin + " lint --format sarif --shared-model" + files);
  const nlohmann::json xml_sarif = nlohmann::json::parse(r.out);
  bool located = false;
  for (const auto& res : xml_sarif["runs"][0]["results"])
    located = located ||
              (res["locations"][0]["physicalLocation"]["artifactLocation"]["uri"] == (dir / "model.xml").string() &&
               res["locations"][0]["physicalLocation"]["region"]["startLine"] == 3);
  EXPECT_TRUE(located) << r.out;
  fs::remove_all(dir);
}

// A flag's semantics is the one the model checks see: decorators under --semantics plans are
// refused (they used to pass the checks of the document's execution semantics and reach the
// plans engines).
TEST(Cli, TheSemanticsFlagIsCheckedLikeTheDocumentsOwn) {
  Outcome r = run(kBin + " solve --semantics plans " + (kExamples / "exec_repeat.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["type"], "urn:cbtreq:problem:model-check-failed") << r.out;
}

// The qe child dies with its parent: SIGKILL of `cbtreq solve --engine qe` leaves no qe-child
// running (PR_SET_PDEATHSIG), where a forked child used to go on at 100% CPU with ppid 1.
TEST(Cli, TheQeChildDiesWithItsParent) {
  std::string doc = fallback_chain_document(14, R"({"engine": "qe", "timeout_ms": 60000, "max_cubes": 100000})");
  fs::path file = fs::temp_directory_path() / ("cbtreq-qe-" + std::to_string(::getpid()) + ".json");
  std::ofstream(file) << doc;
  FILE* p = ::popen((kBin + " solve " + file.string() + " >/dev/null 2>&1 & echo $!").c_str(), "r");
  ASSERT_NE(p, nullptr);
  int parent = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &parent), 1);
  ::pclose(p);
  // A process may end between the listing of /proc and the read of its cmdline (the read then
  // fails with ESRCH, which an istreambuf_iterator throws): slurp() reads what it can.
  auto child_of = [](int pid) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/proc", ec))
      if (slurp(entry.path() / "cmdline") == std::string("cbtreq\0qe-child\0", 16) + std::to_string(pid) + '\0')
        return std::atoi(entry.path().filename().c_str());
    return 0;
  };
  int child = 0;
  for (int i = 0; i < 200 && !child; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    child = child_of(parent);
  }
  ASSERT_GT(child, 0) << "no qe child appeared";
  ::kill(parent, SIGKILL);
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    gone = ::kill(child, 0) != 0 ||
           slurp(fs::path("/proc") / std::to_string(child) / "stat").find(" Z ") != std::string::npos;
  }
  EXPECT_TRUE(gone) << "the qe child outlived its parent";
  fs::remove(file);
}

// The encoding, handed to another solver, has exactly R as its projection on time 0: for the
// paper's example, R = ObjectFunctioning, so the script is satisfiable with it and not without.
TEST(Cli, EncodingRecheckedByZ3CommandLine) {
  Outcome enc = run(kBin + " encode " + (kExamples / "paper.json").string());
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  EXPECT_NE(enc.out.find(":named |plans:plans|"), std::string::npos);
  EXPECT_NE(enc.out.find(":named |frame_add:ObjectNear@0|"), std::string::npos);
  fs::path f = fs::temp_directory_path() / "cbtreq-cli-paper.smt2";
  std::ofstream(f) << enc.out << "(push 1)\n(assert |c:ObjectFunctioning@0|)\n(check-sat)\n(pop 1)\n"
                   << "(assert (not |c:ObjectFunctioning@0|))\n(check-sat)\n(get-unsat-core)\n";
  Outcome z3 = run("z3 -smt2 " + f.string());
  ASSERT_EQ(z3.exit_code, 0) << "is the z3 package installed?\n" << z3.out << z3.err;
  EXPECT_EQ(z3.out.substr(0, 14), "sat\nsat\nunsat\n") << z3.out;
  EXPECT_NE(z3.out.find("plans:plans"), std::string::npos) << z3.out;
  fs::remove(f);
}

}  // namespace
}  // namespace cbt::test

namespace cbt::test {
namespace {

// Starts `cbtreq serve` on a free port (or as `flags` say) with `environment` (a prefix of its
// command line), logging JSON to `log`; its pid, or 0.
int start_serve(const std::string& environment, const fs::path& log, const std::string& flags = "--port 0") {
  const std::string cmd =
      environment + " " + kBin + " serve " + flags + " --log-format json > " + log.string() + " 2>&1 & echo $!";
  FILE* p = ::popen(cmd.c_str(), "r");
  int pid = 0;
  if (!p || std::fscanf(p, "%d", &pid) != 1) pid = 0;
  if (p) ::pclose(p);
  return pid;
}

// The first line of a JSON log (the start-up line), once it is there (null after 5 s).
nlohmann::json first_log_line(const fs::path& log) {
  for (int i = 0; i < 100; ++i) {
    std::ifstream in(log);
    std::string first;
    if (std::getline(in, first) && nlohmann::json::accept(first)) return nlohmann::json::parse(first);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return nullptr;
}

// The server runs with glibc's larger per-thread malloc cache (server/malloc_tuning.cpp), added
// to the tunables it was given, and says so in its start-up line; an operator's own
// tcache_count is left as it is.
TEST(CliServe, RunsWithALargerMallocCacheUnlessTheOperatorSetsOne) {
  struct Case {
    std::string environment, expected;
  };
  const fs::path log = fs::temp_directory_path() / ("cbtreq-tunables-" + std::to_string(::getpid()) + ".log");
  for (const Case& c :
       {Case{"env -u GLIBC_TUNABLES", "glibc.malloc.tcache_count=1000"},
        Case{"GLIBC_TUNABLES=glibc.malloc.arena_max=4", "glibc.malloc.arena_max=4:glibc.malloc.tcache_count=1000"},
        Case{"GLIBC_TUNABLES=glibc.malloc.tcache_count=7", "glibc.malloc.tcache_count=7"}}) {
    fs::remove(log);
    const int pid = start_serve(c.environment, log);
    ASSERT_GT(pid, 0);
    const nlohmann::json started = first_log_line(log);
    ::kill(pid, SIGTERM);
    ASSERT_TRUE(started.is_object()) << slurp(log);
    EXPECT_EQ(started.value("glibc_tunables", "?"), c.expected) << c.environment;
  }
  fs::remove(log);
}

// The lines of a JSON log, each parsed, once the process `pid` has exited (5 s at most).
std::vector<nlohmann::json> log_after_exit(int pid, const fs::path& log) {
  const Outcome waited = run("for i in $(seq 1 50); do kill -0 " + std::to_string(pid) +
                             " 2>/dev/null || exit 0; sleep 0.1; done; exit 1");
  EXPECT_EQ(waited.exit_code, 0) << "cbtreq serve did not stop";
  std::vector<nlohmann::json> out;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;
    if (nlohmann::json::accept(line)) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

// SIGHUP drains the server as SIGTERM does: the log says so, in-flight work finishes, it stops.
TEST(CliServe, SighupDrainsAndStops) {
  const fs::path log = fs::temp_directory_path() / ("cbtreq-sighup-" + std::to_string(::getpid()) + ".log");
  fs::remove(log);
  const int pid = start_serve("", log);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(first_log_line(log).is_object()) << slurp(log);
  ::kill(pid, SIGHUP);
  bool draining = false, stopped = false;
  for (nlohmann::json j : log_after_exit(pid, log)) {  // a copy: [] on a missing key makes it null
    draining = draining || (j["msg"] == "draining" && j.value("signal", 0) == SIGHUP);
    stopped = stopped || j["msg"] == "stopped";
  }
  EXPECT_TRUE(draining) << slurp(log);
  EXPECT_TRUE(stopped) << slurp(log);
  fs::remove(log);
}

// The port file holds the port bound (for `cbtreq probe` where the port is not known
// beforehand) and is removed at a stop; a port taken by another cbtreq is no port to share
// (httplib's default SO_REUSEPORT let a second process bind it and take half the connections);
// --port-tries binds the next free one (replicas on one host's network).
TEST(CliServe, PortFileProbeAndPortTries) {
  const std::string tag = std::to_string(::getpid());
  const fs::path log = fs::temp_directory_path() / ("cbtreq-port-" + tag + ".log");
  const fs::path file = fs::temp_directory_path() / ("cbtreq-port-" + tag + ".port");
  const fs::path log2 = fs::temp_directory_path() / ("cbtreq-port2-" + tag + ".log");
  const fs::path file2 = fs::temp_directory_path() / ("cbtreq-port2-" + tag + ".port");
  const int pid = start_serve("CBTREQ_PORT_FILE=" + file.string(), log);
  ASSERT_GT(pid, 0);
  const nlohmann::json started = first_log_line(log);
  ASSERT_TRUE(started.is_object()) << slurp(log);
  const std::string address = started.value("address", "");
  const std::string port = address.substr(address.rfind(':') + 1);
  EXPECT_EQ(slurp(file), port + "\n");
  Outcome probe = run("CBTREQ_PORT=1 CBTREQ_PORT_FILE=" + file.string() + " " + kBin + " probe");
  EXPECT_EQ(probe.exit_code, 0) << probe.err;
  Outcome taken = run("timeout 10 " + kBin + " serve --port " + port + " --log-format json");
  EXPECT_EQ(taken.exit_code, 1) << taken.out << taken.err;
  EXPECT_NE((taken.out + taken.err).find("cannot bind"), std::string::npos) << taken.out << taken.err;
  const int next = start_serve("", log2, "--port " + port + " --port-tries 2 --port-file " + file2.string());
  ASSERT_GT(next, 0);
  const nlohmann::json started2 = first_log_line(log2);
  ASSERT_TRUE(started2.is_object()) << slurp(log2);
  EXPECT_EQ(slurp(file2), std::to_string(std::stoi(port) + 1) + "\n");
  ::kill(next, SIGTERM);
  log_after_exit(next, log2);
  ::kill(pid, SIGTERM);
  log_after_exit(pid, log);
  EXPECT_FALSE(fs::exists(file)) << "the port file outlived the service";
  EXPECT_FALSE(fs::exists(file2));
  Outcome gone = run("CBTREQ_PORT_FILE=" + file.string() + " " + kBin + " probe");
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_NE(gone.err.find(file.string()), std::string::npos) << gone.err;
  for (const fs::path& p : {log, log2}) fs::remove(p);
}

// `cbtreq serve --log-format json`: every line one JSON object; the start-up line names the
// bound address, and the access line carries id, method, path, status, sizes, duration, engine
// and cubes, but not the body. SIGTERM ends it with exit 0.
TEST(CliServe, JsonLogsAndSigterm) {
  fs::path log = fs::temp_directory_path() / ("cbtreq-serve-" + std::to_string(::getpid()) + ".log");
  const int pid = start_serve("", log);
  ASSERT_GT(pid, 0);
  const nlohmann::json started = first_log_line(log);
  const std::string address = started.is_object() ? started.value("address", "") : "";
  ASSERT_FALSE(address.empty()) << slurp(log);
  httplib::Client c("http://" + address);
  auto r = c.Post("/requirements", {{"X-Request-Id", "log-test"}}, slurp(kExamples / "paper.json"), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  ::kill(pid, SIGTERM);
  bool access = false, stopped = false;
  for (nlohmann::json j : log_after_exit(pid, log)) {  // a copy: [] on a missing key makes it null
    const std::string line = j.dump();
    EXPECT_TRUE(j.contains("time") && j.contains("level") && j.contains("msg")) << line;
    if (j["msg"] == "access" && j["id"] == "log-test") {
      access = true;
      EXPECT_EQ(j["method"], "POST");
      EXPECT_EQ(j["path"], "/requirements");
      EXPECT_EQ(j["status"], 200);
      EXPECT_GT(j["bytes_in"].get<int>(), 100);
      EXPECT_GT(j["bytes_out"].get<int>(), 100);
      EXPECT_TRUE(j.contains("duration_ms"));
      EXPECT_EQ(j["engine"], "allsat");
      EXPECT_EQ(j["cubes"], 1);
      EXPECT_EQ(line.find("PassObject"), std::string::npos) << "a body reached the log";
    }
    stopped = stopped || j["msg"] == "stopped";
  }
  EXPECT_TRUE(access) << slurp(log);
  EXPECT_TRUE(stopped) << slurp(log);
  fs::remove(log);
}

}  // namespace
}  // namespace cbt::test

// The documents' samples are what the binary really prints. A sample is a fenced block right
// after a line `<!-- sample: NAME -->`, in README.md or docs/*.md; every JSON block there is
// one, and each name below has its test: the input sample, solved by `cbtreq solve`, gives the
// output sample (all but the measured times); the README's curl call against the service gives
// it too; the execution example is examples/exec_fallback_effects.json, and under
// `--semantics compare` it gives the comparison sample; examples/exec_state_check.json gives
// the check sample, examples/paper_explain.json the plans sample; the XML document answers
// what docs/btcpp.md says. Every shell block is a sample too, and runs as written
// (EveryShellSampleRunsAsWritten).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "tests/server_support.hpp"

namespace cbt::test {
namespace {

namespace fs = std::filesystem;

struct Sample {
  std::string file;  // relative to the source directory
  std::string lang;  // the fence's
  std::string text;
};

const std::set<std::string> kTested = {"input", "output",       "curl",        "execution",  "comparison", "check",
                                       "plans", "xml-document", "btcpp-calls", "http-calls", "compose"};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> documents() {
  std::vector<std::string> out = {"README.md"};
  for (const auto& e : fs::directory_iterator(fs::path(CBTREQ_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") out.push_back("docs/" + e.path().filename().string());
  std::sort(out.begin() + 1, out.end());
  return out;
}

// Every fenced block of every document; the marked ones by name, the unmarked JSON and shell
// ones listed in `unmarked` as FILE:LINE.
std::map<std::string, Sample> samples(std::vector<std::string>* unmarked = nullptr) {
  std::map<std::string, Sample> out;
  const std::regex marker(R"(^<!-- sample: ([a-z-]+) -->$)");
  for (const std::string& file : documents()) {
    std::istringstream in(read(fs::path(CBTREQ_SOURCE_DIR) / file));
    std::string line, previous, name;
    for (int number = 1; std::getline(in, line); ++number, previous = line) {
      if (!line.starts_with("```") || line == "```") continue;
      std::smatch m;
      const bool marked = std::regex_match(previous, m, marker);
      Sample s{file, line.substr(3), {}};
      const int opened = number;
      while (std::getline(in, line) && line != "```") {
        ++number;
        s.text += line + "\n";
      }
      ++number;
      if (marked) {
        EXPECT_TRUE(out.emplace(m[1], s).second) << "sample " << m[1] << " twice, again in " << file;
      } else if ((s.lang == "json" || s.lang == "sh") && unmarked) {
        unmarked->push_back(file + ":" + std::to_string(opened));
      }
    }
  }
  return out;
}

const Sample& sample(const std::string& name) {
  static const std::map<std::string, Sample> all = samples();
  static const Sample none;
  const auto it = all.find(name);
  EXPECT_NE(it, all.end()) << "no sample named " << name << " in README.md or docs/";
  return it == all.end() ? none : it->second;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  for (std::size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  if (p) ::pclose(p);
  return out;
}

nlohmann::json without_times(nlohmann::json doc) {
  doc["stats"].erase("time_ms");
  return doc;
}

fs::path written(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("cbtreq-readme-" + name + "-" + std::to_string(::getpid()) + ".json");
  std::ofstream(p) << text;
  return p;
}

TEST(Readme, EveryJsonBlockIsAMarkedSampleAndEveryMarkIsTested) {
  std::vector<std::string> unmarked;
  const std::map<std::string, Sample> all = samples(&unmarked);
  EXPECT_TRUE(unmarked.empty()) << "a JSON or shell block without <!-- sample: NAME --> before it: "
                                << unmarked.front();
  for (const auto& [name, s] : all) EXPECT_TRUE(kTested.count(name)) << name << " (" << s.file << ") has no test";
  for (const std::string& name : kTested) EXPECT_TRUE(all.count(name)) << "the sample " << name << " is gone";
}

TEST(Readme, TheOutputSampleIsWhatTheInputSampleGives) {
  const fs::path input = written("input", sample("input").text);
  const auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + input.string()));
  fs::remove(input);
  EXPECT_EQ(without_times(got), without_times(nlohmann::json::parse(sample("output").text))) << got.dump(2);
}

TEST(Readme, TheCurlCallGetsTheOutputSample) {
  Running server;
  std::string call = sample("curl").text;
  const std::string url = "http://127.0.0.1:8080/";
  ASSERT_NE(call.find(url), std::string::npos) << call;
  call.replace(call.find(url), url.size(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  const std::string body = run("cd " + std::string(CBTREQ_SOURCE_DIR) + " && " + call);
  ASSERT_TRUE(nlohmann::json::accept(body)) << call << "\n" << body;
  EXPECT_EQ(without_times(nlohmann::json::parse(body)), without_times(nlohmann::json::parse(sample("output").text)));
}

// The execution example is the one in examples/, whose expected answer the CLI tests check.
TEST(Readme, TheExecutionExampleIsTheOneInExamples) {
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/exec_fallback_effects.json");
  EXPECT_EQ(nlohmann::json::parse(sample("execution").text), nlohmann::json::parse(in));
}

TEST(Readme, TheComparisonSampleIsWhatTheExecutionExampleGives) {
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve --semantics compare " + CBTREQ_SOURCE_DIR +
                                       "/examples/exec_fallback_effects.json"));
  auto want = nlohmann::json::parse(sample("comparison").text);
  for (auto* doc : {&got, &want}) {
    (*doc)["stats"].erase("time_ms");
    (*doc)["stats"]["plans"].erase("time_ms");
    (*doc)["stats"]["execution"].erase("time_ms");
  }
  EXPECT_EQ(got, want) << got.dump(2);
}

TEST(Readme, TheCheckSampleIsWhatTheStateCheckExampleGives) {
  auto got = nlohmann::json::parse(
      run(std::string(CBTREQ_BIN) + " solve " + CBTREQ_SOURCE_DIR + "/examples/exec_state_check.json"));
  EXPECT_EQ(got["check"], nlohmann::json::parse(sample("check").text)["check"]) << got["check"].dump(2);
}

TEST(Readme, ThePlansSampleIsWhatThePaperExplainExampleGives) {
  auto got = nlohmann::json::parse(
      run(std::string(CBTREQ_BIN) + " solve " + CBTREQ_SOURCE_DIR + "/examples/paper_explain.json"));
  EXPECT_EQ(got["witnesses"], nlohmann::json::parse(sample("plans").text)["witnesses"]) << got["witnesses"].dump(2);
}

// The commands of a shell sample: its lines, one ending in a backslash joined with the next,
// comments dropped.
std::vector<std::string> commands(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string command;
  for (std::string line; std::getline(in, line);) {
    if (const std::size_t hash = line.find("  #"); hash != std::string::npos) line.erase(hash);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    const bool continued = !line.empty() && line.back() == '\\';
    command += continued ? line.substr(0, line.size() - 1) : line;
    if (!continued && !command.empty()) out.push_back(std::exchange(command, ""));
  }
  return out;
}

// Every command of the shell samples runs as written, in a scratch directory holding the
// examples, with `cbtreq` the built binary and http://127.0.0.1:8080 a service started here:
// each exits 0 (cbtreq lint 1, as it does with findings), and a curl call gets R. The compose
// sample needs a Docker engine of its own: tools/container-test brings that compose file up
// (its services moved onto loopback) and posts the examples; here its curl call runs as the
// others do, and its command is the one Debian 12's docker-compose takes.
TEST(Readme, EveryShellSampleRunsAsWritten) {
  Running server;
  const fs::path dir = fs::temp_directory_path() / ("cbtreq-readme-sh-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(CBTREQ_SOURCE_DIR) / "examples", dir / "examples");
  const std::string url = "http://127.0.0.1:8080";
  for (const char* name : {"curl", "btcpp-calls", "http-calls", "compose"}) {
    for (std::string command : commands(sample(name).text)) {
      if (command.starts_with("docker-compose ")) {
        EXPECT_EQ(command, "docker-compose -f docker/docker-compose.yml up -d") << name;
        EXPECT_TRUE(fs::exists(fs::path(CBTREQ_SOURCE_DIR) / "docker/docker-compose.yml"));
        continue;
      }
      const bool lint = command.starts_with("cbtreq lint ");
      if (command.starts_with("cbtreq ")) command.replace(0, 6, CBTREQ_BIN);
      for (std::size_t at; (at = command.find(url)) != std::string::npos;)
        command.replace(at, url.size(), "http://127.0.0.1:" + std::to_string(server.port()));
      const std::string full = "cd " + dir.string() + " && " + command;
      std::string out;
      FILE* p = ::popen(full.c_str(), "r");
      ASSERT_NE(p, nullptr);
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
      const int status = ::pclose(p);
      ASSERT_TRUE(WIFEXITED(status)) << command;
      EXPECT_EQ(WEXITSTATUS(status), lint ? 1 : 0) << name << ": " << command << "\n" << out;
      if (command.starts_with("curl ")) {
        ASSERT_TRUE(nlohmann::json::accept(out)) << command << "\n" << out;
        EXPECT_TRUE(nlohmann::json::parse(out).contains("requirements")) << command << "\n" << out;
      }
    }
  }
  fs::remove_all(dir);
}

TEST(Readme, TheXmlDocumentSampleAnswersWhatTheDocumentSays) {
  const fs::path input = written("xml", sample("xml-document").text);
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + input.string()));
  fs::remove(input);
  EXPECT_EQ(got["requirements"]["formula"], "!Locked") << got.dump(2);
}

}  // namespace
}  // namespace cbt::test

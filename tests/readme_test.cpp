// The documents' samples are what the binary really prints. A sample is a fenced block right
// after a line `<!-- sample: NAME -->`, in README.md or docs/*.md; every JSON block there is
// one, and each name below has its test: the input sample, solved by `cbtreq solve`, gives the
// output sample (all but the measured times); the README's curl call against the service gives
// it too; the execution example is examples/exec_fallback_effects.json, and under
// `--semantics compare` it gives the comparison sample; examples/exec_state_check.json gives
// the check sample, examples/paper_explain.json the plans sample; the XML document answers
// what docs/btcpp.md says.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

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

const std::set<std::string> kTested = {"input",      "output", "curl",  "execution",
                                       "comparison", "check",  "plans", "xml-document"};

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

// Every fenced block of every document; the marked ones by name, the unmarked JSON ones listed
// in `unmarked` as FILE:LINE.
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
      } else if (s.lang == "json" && unmarked) {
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
  EXPECT_TRUE(unmarked.empty()) << "a JSON block without <!-- sample: NAME --> before it: " << unmarked.front();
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

TEST(Readme, TheXmlDocumentSampleAnswersWhatTheDocumentSays) {
  const fs::path input = written("xml", sample("xml-document").text);
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + input.string()));
  fs::remove(input);
  EXPECT_EQ(got["requirements"]["formula"], "!Locked") << got.dump(2);
}

}  // namespace
}  // namespace cbt::test

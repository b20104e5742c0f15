// README.md's samples are what the binary really prints: the input sample, solved by
// `cbtreq solve`, gives the output sample, the execution example under `--semantics compare`
// the comparison sample (all but the measured times), and examples/exec_state_check.json the
// check sample.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace cbt::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> json_samples() {
  std::ifstream in(fs::path(CBTREQ_SOURCE_DIR) / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::vector<std::string> out;
  for (std::size_t at = s.find("```json\n"); at != std::string::npos; at = s.find("```json\n", at)) {
    at += 8;
    out.push_back(s.substr(at, s.find("```", at) - at));
  }
  return out;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  for (std::size_t n; p && (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  if (p) ::pclose(p);
  return out;
}

// The samples, in order: the input, the execution-semantics example, the comparison, the check
// of a state, the plans that explain the paper's example, a document carrying BT.CPP XML, the
// output.
constexpr std::size_t kSamples = 7;

TEST(Readme, TheOutputSampleIsWhatTheInputSampleGives) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples)
      << "README.md has an input sample, the execution example, a comparison, a check, plans, an XML document and an "
         "output sample";
  const fs::path input = fs::temp_directory_path() / ("cbtreq-readme-" + std::to_string(::getpid()) + ".json");
  std::ofstream(input) << samples[0];
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + input.string()));
  auto want = nlohmann::json::parse(samples[6]);
  fs::remove(input);
  got["stats"].erase("time_ms");
  want["stats"].erase("time_ms");
  EXPECT_EQ(got, want) << got.dump(2);
}

// The execution example is the one in examples/, whose expected answer the CLI tests check.
TEST(Readme, TheExecutionExampleIsTheOneInExamples) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples);
  std::ifstream in(std::string(CBTREQ_SOURCE_DIR) + "/examples/exec_fallback_effects.json");
  EXPECT_EQ(nlohmann::json::parse(samples[1]), nlohmann::json::parse(in));
}

TEST(Readme, TheComparisonSampleIsWhatTheExecutionExampleGives) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples);
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve --semantics compare " + CBTREQ_SOURCE_DIR +
                                       "/examples/exec_fallback_effects.json"));
  auto want = nlohmann::json::parse(samples[2]);
  for (auto* doc : {&got, &want}) {
    (*doc)["stats"].erase("time_ms");
    (*doc)["stats"]["plans"].erase("time_ms");
    (*doc)["stats"]["execution"].erase("time_ms");
  }
  EXPECT_EQ(got, want) << got.dump(2);
}

TEST(Readme, TheCheckSampleIsWhatTheStateCheckExampleGives) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples);
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + CBTREQ_SOURCE_DIR +
                                       "/examples/exec_state_check.json"));
  EXPECT_EQ(got["check"], nlohmann::json::parse(samples[3])["check"]) << got["check"].dump(2);
}

TEST(Readme, ThePlansSampleIsWhatThePaperExplainExampleGives) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples);
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + CBTREQ_SOURCE_DIR +
                                       "/examples/paper_explain.json"));
  EXPECT_EQ(got["witnesses"], nlohmann::json::parse(samples[4])["witnesses"]) << got["witnesses"].dump(2);
}

TEST(Readme, TheXmlDocumentSampleAnswersWhatTheReadmeSays) {
  const std::vector<std::string> samples = json_samples();
  ASSERT_EQ(samples.size(), kSamples);
  const fs::path input = fs::temp_directory_path() / ("cbtreq-readme-xml-" + std::to_string(::getpid()) + ".json");
  std::ofstream(input) << samples[5];
  auto got = nlohmann::json::parse(run(std::string(CBTREQ_BIN) + " solve " + input.string()));
  fs::remove(input);
  EXPECT_EQ(got["requirements"]["formula"], "!Locked") << got.dump(2);
}

}  // namespace
}  // namespace cbt::test

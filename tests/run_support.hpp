// Running a command line as a user does, for the tests of the binary (cli_test.cpp,
// render_test.cpp): its exit code, standard output and standard error.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace cbt::test {

struct Outcome {
  int exit_code;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs a shell command line, capturing stdout and stderr.
inline Outcome run(const std::string& command_line) {
  static int counter = 0;
  const std::filesystem::path err = std::filesystem::temp_directory_path() /
                                    ("cbtreq-cli-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".err");
  const std::string full = command_line + " 2>" + err.string();
  FILE* pipe = ::popen(full.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  Outcome r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, slurp(err)};
  std::filesystem::remove(err);
  return r;
}

}  // namespace cbt::test

// Subprocess: the spawned child of the qe engine and of cbtreq_bench.
#include "server/subprocess.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <string>

namespace cbt::server {
namespace {

using namespace std::chrono_literals;

auto soon(std::chrono::milliseconds d) { return Subprocess::Clock::now() + d; }

TEST(Subprocess, WhatIsSentIsReadByTheChildAndItsAnswerComesBack) {
  Subprocess wc = Subprocess::spawn("/usr/bin/wc", {"wc", "-c"});
  ASSERT_TRUE(wc.send_and_close(std::string(200'000, 'x')));  // more than a pipe holds
  std::string out;
  EXPECT_TRUE(wc.read_until(soon(10s), out));
  EXPECT_EQ(out, "200000\n");
  Subprocess::Exit e = wc.finish(false);
  EXPECT_TRUE(e.exited_zero());
  EXPECT_GT(e.peak_kib, 0);
}

TEST(Subprocess, AChildPastItsDeadlineIsKilled) {
  Subprocess sleeper = Subprocess::spawn("/bin/sleep", {"sleep", "30"});
  std::string out;
  auto started = Subprocess::Clock::now();
  EXPECT_FALSE(sleeper.read_until(soon(200ms), out));
  EXPECT_LT(Subprocess::Clock::now() - started, 5s);
  Subprocess::Exit e = sleeper.finish(true);
  EXPECT_FALSE(e.exited_zero());
  EXPECT_TRUE(WIFSIGNALED(e.status));
}

TEST(Subprocess, KillAllEndsEveryLiveChild) {
  Subprocess a = Subprocess::spawn("/bin/sleep", {"sleep", "30"});
  Subprocess b = Subprocess::spawn("/bin/sleep", {"sleep", "30"});
  Subprocess::kill_all();
  std::string out;
  EXPECT_TRUE(a.read_until(soon(10s), out));  // its output closes as it dies
  EXPECT_TRUE(WIFSIGNALED(a.finish(false).status));
  EXPECT_TRUE(WIFSIGNALED(b.finish(false).status));
}

TEST(Subprocess, TheChildInheritsOnlyItsStandardInputAndOutput) {
  Subprocess ls = Subprocess::spawn("/bin/ls", {"ls", "/proc/self/fd"});
  std::string out;
  ASSERT_TRUE(ls.read_until(soon(10s), out));
  // 0 and 1 are the pipes, 2 the parent's standard error, 3 the directory ls reads: nothing of
  // the parent beyond.
  EXPECT_EQ(out, "0\n1\n2\n3\n");
  EXPECT_TRUE(ls.finish(false).exited_zero());
}

TEST(Subprocess, AMissingExecutableIsAnErrorNamingIt) {
  try {
    Subprocess::spawn("/nonexistent/cbtreq", {"cbtreq"});
    FAIL() << "spawned a missing executable";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cbtreq"), std::string::npos) << e.what();
  }
}

TEST(Subprocess, AChildLeftUnfinishedIsReapedWhenItGoesOutOfScope) {
  pid_t pid = 0;
  {
    Subprocess sleeper = Subprocess::spawn("/bin/sleep", {"sleep", "30"});
    pid = sleeper.pid();
  }
  EXPECT_EQ(::kill(pid, 0), -1);  // neither running nor a zombie: reaped
}

}  // namespace
}  // namespace cbt::server

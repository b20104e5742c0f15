// The progress line of `cbtreq solve` (server/progress_line.hpp): its text, and what it writes
// to a descriptor while a solve's Progress changes. Its terminal test is in cli_test.cpp.
#include "server/progress_line.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>

namespace cbt::server {
namespace {

TEST(ProgressLine, SaysEnginePathCubesAndTime) {
  EXPECT_EQ(progress_text("allsat", Path::enumeration, 1234567, 2.345),
            "cbtreq: allsat, enumeration: 1,234,567 primes, 2.3 s");
  EXPECT_EQ(progress_text("allsat", Path::enumeration, 0, 0.1), "cbtreq: allsat, enumeration: 0 primes, 0.1 s");
  EXPECT_EQ(progress_text("allsat", Path::summaries, 218, 0.75), "cbtreq: allsat, summaries: 218 cubes, 0.8 s");
  EXPECT_EQ(progress_text("allsat", Path::summaries, 0, 12), "cbtreq: allsat, summaries: 12.0 s");
  EXPECT_EQ(progress_text("qe", Path::none, 0, 1.04), "cbtreq: qe: 1.0 s");
  EXPECT_EQ(progress_text("allsat", Path::runs, 999, 3), "cbtreq: allsat, runs: 999 cubes, 3.0 s");
}

// What the line wrote to a pipe, once it is destroyed.
std::string drained(int fd) {
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  return out;
}

TEST(ProgressLine, RewritesItsLineInPlaceAndErasesIt) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  Progress progress;
  {
    ProgressLine line(progress, "allsat", fds[1]);
    progress.path = Path::enumeration;
    for (std::uint64_t n = 1; n <= 40; ++n) {
      progress.cubes = n;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ::close(fds[1]);
  const std::string out = drained(fds[0]);
  ::close(fds[0]);
  // 400 ms or more of work: at least one line, each "\r...\x1b[K", at most one per 100 ms
  // (a loaded machine writes fewer, never more), the last one erased.
  std::size_t lines = 0;
  for (std::size_t at = out.find("\rcbtreq: allsat, enumeration: "); at != std::string::npos;
       at = out.find("\rcbtreq: ", at + 1))
    ++lines;
  EXPECT_GE(lines, 1u) << out;
  EXPECT_LE(lines, 5u) << out;
  EXPECT_NE(out.find(" primes, 0."), std::string::npos) << out;
  ASSERT_GE(out.size(), 4u);
  EXPECT_EQ(out.substr(out.size() - 4), "\r\x1b[K");
}

TEST(ProgressLine, WritesNothingForAShortSolve) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  Progress progress;
  { ProgressLine line(progress, "allsat", fds[1]); }
  ::close(fds[1]);
  EXPECT_EQ(drained(fds[0]), "");
  ::close(fds[0]);
}

}  // namespace
}  // namespace cbt::server

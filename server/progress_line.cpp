#include "server/progress_line.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "server/subprocess.hpp"

namespace cbt::server {
namespace {

constexpr std::chrono::milliseconds kInterval{100};  // at most 10 lines a second

// 1234567 as "1,234,567".
std::string grouped(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

}  // namespace

bool progress_wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

std::string progress_text(const std::string& engine, Path path, std::uint64_t cubes, double elapsed_s) {
  std::string out = "cbtreq: " + engine;
  if (path != Path::none) out += ", " + std::string(to_string(path));
  out += ": ";
  if (path == Path::enumeration || cubes > 0)
    out += grouped(cubes) + (path == Path::enumeration ? " primes, " : " cubes, ");
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f s", elapsed_s);
  return out + seconds;
}

ProgressLine::ProgressLine(const Progress& progress, std::string engine, int fd)
    : progress_(progress), engine_(std::move(engine)), fd_(fd), thread_([this] { run(); }) {}

ProgressLine::~ProgressLine() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  stop_.notify_all();
  thread_.join();
}

void ProgressLine::run() {
  const auto start = std::chrono::steady_clock::now();
  bool written = false;
  std::unique_lock lock(mu_);
  while (!stop_.wait_for(lock, kInterval, [this] { return stopping_; })) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // \r and "erase to the end of the line" (ECMA-48 EL): the line is rewritten in place
    write_all(fd_, "\r" +
                       progress_text(engine_, progress_.path.load(std::memory_order_relaxed),
                                     progress_.cubes.load(std::memory_order_relaxed), elapsed) +
                       "\x1b[K");
    written = true;
  }
  if (written) write_all(fd_, "\r\x1b[K");
}

}  // namespace cbt::server
